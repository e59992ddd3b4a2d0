"""Particle-swarm optimisation of the NES design (m_r, r_r), paper Sec. 4.3.

Three criteria (docs/model.md §11.1), each turned into a cost to minimise:

- ``total_energy``: the mean total energy E over tau >= tau_permanent;
- ``S``: minus the suppression S = 1 - mean A_NES / mean A_LO;
- ``nes_share``: minus the mean NES share of the energy, 100 E_NES / E [%].

A candidate is judged at the flow speeds of a :class:`Flow`: by default a band
of Omega around the candidate's own resonance (the U at which
Omega = omega_f / omega takes each value depends on m_r), quantities
averaged over the band; or the single point Omega = 1; or fixed flow speeds.

:class:`Objective` evaluates a whole swarm (or a grid) in one batched call of
the integrator, with the locked baselines only where the criterion needs them
(S).  Nothing is integrated twice: a design's trajectories depend on (m_r, r_r)
only and a baseline's on (m_r, U) only, and both are cached (a swarm revisits
designs: particles held at a bound by ``bh_strategy: nearest`` sit on the same
point iteration after iteration).
"""
from __future__ import annotations

import contextlib
import json
import os
import tempfile
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .integrate import simulate
from .metrics import suppression
from .params import Parameters, U_at_Omega

CRITERIA = ("total_energy", "S", "nes_share")


def cost_total_energy(E_band: np.ndarray) -> np.ndarray:
    """Mean total energy over the band (rows: candidates, columns: flow points)."""
    return np.mean(E_band, axis=-1)


def cost_S(A_band: np.ndarray, A_LO_band: np.ndarray) -> np.ndarray:
    """Minus the band suppression, -(1 - mean A_NES / mean A_LO)."""
    return -suppression(np.mean(A_band, axis=-1), np.mean(A_LO_band, axis=-1))


def cost_nes_share(share_band: np.ndarray) -> np.ndarray:
    """Minus the band-mean NES energy share [%]."""
    return -np.mean(share_band, axis=-1)


@dataclass(frozen=True)
class Flow:
    """Where a candidate is judged (``Flow(**spec)`` for an entry of ``pso.flows``).

    ``mode``: ``band`` (n evenly spaced Omega in [Omega_lo, Omega_hi], both ends
    included), ``omega1`` (Omega = 1 only) or ``fixed_U`` (the speeds ``U`` [m/s]
    for every candidate).
    """

    mode: str = "band"
    Omega_lo: float = 0.85
    Omega_hi: float = 1.3
    n: int = 10
    U: tuple[float, ...] = ()

    def __post_init__(self):
        object.__setattr__(self, "U", tuple(float(u) for u in self.U))  # a YAML list is fine
        if self.mode not in ("band", "omega1", "fixed_U"):
            raise ValueError(f"flow mode {self.mode!r}: expected band, omega1 or fixed_U")
        if self.mode == "band" and not (0 < self.Omega_lo < self.Omega_hi and self.n >= 2):
            raise ValueError("band flow: need 0 < Omega_lo < Omega_hi and n >= 2")
        if self.mode == "fixed_U" and (not self.U or min(self.U) <= 0):
            raise ValueError("fixed_U flow: need a non-empty list of positive U")

    @property
    def omegas(self) -> np.ndarray:
        if self.mode == "band":
            return np.linspace(self.Omega_lo, self.Omega_hi, self.n)
        return np.array([1.0])

    @property
    def n_flow(self) -> int:
        return len(self.U) if self.mode == "fixed_U" else len(self.omegas)

    def speeds(self, base: Parameters, m_r: float) -> np.ndarray:
        """Flow speeds U [m/s] at which a design of mass ratio m_r is judged."""
        if self.mode == "fixed_U":
            return np.asarray(self.U, float)
        return np.array([U_at_Omega(float(o), base, m_r=m_r) for o in self.omegas])

    def describe(self) -> dict:
        if self.mode == "fixed_U":
            return {"mode": self.mode, "U": list(self.U), "n_flow": self.n_flow}
        om = self.omegas
        return {"mode": self.mode, "Omega_lo": float(om[0]), "Omega_hi": float(om[-1]),
                "n_flow": self.n_flow}


#: the criteria whose cost needs the locked baselines
NEEDS_BASELINE = frozenset({"S"})


@dataclass
class Objective:
    """Costs of designs (m_r, r_r) at fixed zeta_theta, judged over ``flow``.

    Only the criteria that need them (``S``) integrate locked baselines: a swarm
    for ``total_energy`` or ``nes_share`` integrates the designs alone.  Each
    distinct design (m_r, r_r) is integrated once per :class:`Objective`, at every
    flow point, and each distinct baseline (m_r, U) once; both are cached, and since
    a trajectory's numbers do not depend on the batch it runs in, a cached cost is
    the one a new integration would give, bit for bit.  ``n_integrated`` counts
    every trajectory integrated (designs and baselines).
    """

    base: Parameters
    zeta_theta: float
    flow: Flow
    sim_options: dict = field(default_factory=dict)
    # (m_r, r_r) -> per flow point, and (m_r, U) -> (A, blew_up); valid for the fields
    # above, so never passed on (dataclasses.replace makes a new, empty cache)
    _nes_cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    _lo_cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    n_integrated: int = field(default=0, init=False, compare=False)

    def evaluate(self, m_r, r_r, criteria=CRITERIA) -> pd.DataFrame:
        """Band quantities and the costs of ``criteria`` for each design, one integrator call.

        Columns: m_r, r_r, A, A_LO (band means), S, E, nes_share (band means),
        blew_up, and cost_<criterion> for each of ``criteria`` (inf if any point
        blew up: a design's, or for S also a baseline's).  Without S among
        ``criteria`` no baseline is integrated and A_LO, S are NaN.
        """
        criteria = tuple(criteria)
        unknown = [c for c in criteria if c not in CRITERIA]
        if unknown:
            raise ValueError(f"criteria {unknown}: expected some of {CRITERIA}")
        with_lo = any(c in NEEDS_BASELINE for c in criteria)
        m_r = np.atleast_1d(np.asarray(m_r, float))
        r_r = np.atleast_1d(np.asarray(r_r, float))
        n, nf = len(m_r), self.flow.n_flow
        speeds = {m: self.flow.speeds(self.base, m) for m in dict.fromkeys(map(float, m_r))}
        designs = [(float(m), float(r)) for m, r in zip(m_r, r_r)]
        new = list(dict.fromkeys(d for d in designs if d not in self._nes_cache))
        nes = [self.base.replace(m_r=m, r_r=r, zeta_theta=self.zeta_theta, U=float(u))
               for m, r in new for u in speeds[m]]
        lo_keys = [(m, float(u)) for m, _ in designs for u in speeds[m]]
        missing = list(dict.fromkeys(k for k in lo_keys if k not in self._lo_cache)) if with_lo else []
        lo = [self.base.replace(m_r=m, U=u) for m, u in missing]
        if nes or lo:
            res = simulate(nes + lo, locked=[False] * len(nes) + [True] * len(lo), **self.sim_options)
            self.n_integrated += len(nes) + len(lo)
            for i, key in enumerate(new):
                rows = slice(i * nf, (i + 1) * nf)
                self._nes_cache[key] = (res.A[rows].copy(), res.E[rows].copy(), res.nes_share[rows].copy(),
                                        bool(res.blew_up[rows].any()))
            for j, key in enumerate(missing):
                self._lo_cache[key] = (res.A[len(nes) + j], res.blew_up[len(nes) + j])
        cached = [self._nes_cache[d] for d in designs]
        A = np.array([c[0] for c in cached]).reshape(n, nf)
        E = np.array([c[1] for c in cached]).reshape(n, nf)
        share = np.array([c[2] for c in cached]).reshape(n, nf)
        blew_nes = np.array([c[3] for c in cached], dtype=bool)
        if with_lo:
            A_LO = np.array([self._lo_cache[k][0] for k in lo_keys]).reshape(n, nf)
            blew_lo = np.array([self._lo_cache[k][1] for k in lo_keys]).reshape(n, nf).any(axis=1)
        else:
            A_LO = np.full((n, nf), np.nan)
            blew_lo = np.zeros(n, bool)
        costs = {"total_energy": cost_total_energy(E), "S": cost_S(A, A_LO),
                 "nes_share": cost_nes_share(share)}
        df = pd.DataFrame({"m_r": m_r, "r_r": r_r, "A": A.mean(1), "A_LO": A_LO.mean(1),
                           "S": -costs["S"], "E": E.mean(1), "nes_share": share.mean(1),
                           "blew_up": blew_nes | blew_lo})
        for c in criteria:
            blew = blew_nes | blew_lo if c in NEEDS_BASELINE else blew_nes
            df[f"cost_{c}"] = np.where(blew, np.inf, costs[c])
        return df

    def cost(self, criterion: str, X: np.ndarray) -> np.ndarray:
        """pyswarms objective: X is (n_particles, 2) with columns (m_r, r_r); returns
        the (n_particles,) costs of ``criterion`` (only what it needs is integrated)."""
        if criterion not in CRITERIA:
            raise ValueError(f"criterion {criterion!r}: expected one of {CRITERIA}")
        return self.evaluate(X[:, 0], X[:, 1], (criterion,))[f"cost_{criterion}"].to_numpy()


@contextlib.contextmanager
def _quiet_pyswarms():
    """pyswarms' Reporter writes report.log into the working directory unless the
    LOG_CFG variable names a logging config; give it one that adds no handler."""
    with tempfile.TemporaryDirectory() as d:
        cfg = os.path.join(d, "log.yaml")
        with open(cfg, "w") as f:
            json.dump({"version": 1, "incremental": True}, f)  # JSON is YAML; touches no handler
        old = os.environ.get("LOG_CFG")
        os.environ["LOG_CFG"] = cfg
        try:
            yield
        finally:
            if old is None:
                os.environ.pop("LOG_CFG", None)
            else:
                os.environ["LOG_CFG"] = old


@dataclass
class SwarmResult:
    """The optimum and the full history (every particle, every iteration)."""

    criterion: str
    best_m_r: float
    best_r_r: float
    best_cost: float
    history: pd.DataFrame  # iteration, particle, m_r, r_r, cost, best_cost, best_m_r, best_r_r


def run_pso(objective: Objective, criterion: str, *, n_particles: int, iterations: int,
            c1: float, c2: float, w: float, seed: int,
            bounds: dict[str, tuple[float, float]], bh_strategy: str = "nearest",
            progress=None) -> SwarmResult:
    """Minimise ``criterion``'s cost with pyswarms' GlobalBestPSO.

    The same arguments give the same result bit for bit: numpy's global
    generator, which pyswarms draws from, is seeded here (and restored after).
    ``bh_strategy`` is pyswarms' boundary handling; "nearest" (clip) lets particles
    sit on a bound, where the paper's optima are (r_r = 0.05), which pyswarms'
    default "periodic" (wrap around) does not.  ``progress(i, best_cost)`` is
    called after every iteration if given.
    """
    lo = np.array([bounds["m_r"][0], bounds["r_r"][0]], float)
    hi = np.array([bounds["m_r"][1], bounds["r_r"][1]], float)
    if not np.all(lo < hi):
        raise ValueError(f"bounds must be ordered (low < high): {bounds}")
    rows = []
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        def f(X):
            c = objective.cost(criterion, X)
            rows.append((X.copy(), c.copy()))
            if progress is not None:
                progress(len(rows), float(np.min([r[1].min() for r in rows])))
            return c

        with _quiet_pyswarms():  # pyswarms writes report.log on import, unless told not to
            import pyswarms

            opt = pyswarms.single.GlobalBestPSO(n_particles=n_particles, dimensions=2,
                                                options={"c1": c1, "c2": c2, "w": w},
                                                bounds=(lo, hi), bh_strategy=bh_strategy)
        best_cost, best_pos = opt.optimize(f, iters=iterations, verbose=False)
    finally:
        np.random.set_state(state)
    frames = []
    running, run_pos = np.inf, (np.nan, np.nan)
    for it, (X, c) in enumerate(rows):
        k = int(np.argmin(c))
        if c[k] < running:
            running, run_pos = float(c[k]), (float(X[k, 0]), float(X[k, 1]))
        frames.append(pd.DataFrame({"iteration": it, "particle": np.arange(len(c)),
                                    "m_r": X[:, 0], "r_r": X[:, 1], "cost": c,
                                    "best_cost": running, "best_m_r": run_pos[0],
                                    "best_r_r": run_pos[1]}))
    history = pd.concat(frames, ignore_index=True)
    return SwarmResult(criterion, float(best_pos[0]), float(best_pos[1]), float(best_cost), history)


def landscape(objective: Objective, m_r: np.ndarray, r_r: np.ndarray) -> pd.DataFrame:
    """Every cost on the grid m_r x r_r, in one batched call (rows: m_r-major)."""
    M, R = np.meshgrid(np.asarray(m_r, float), np.asarray(r_r, float), indexing="ij")
    return objective.evaluate(M.ravel(), R.ravel())


def design_at_omega1(base: Parameters, m_r: float, r_r: float, zeta_theta: float) -> Parameters:
    """The design (m_r, r_r, zeta_theta) at its own resonance, Omega = 1."""
    m_r = float(m_r)
    return base.replace(m_r=m_r, r_r=float(r_r), zeta_theta=float(zeta_theta),
                        U=U_at_Omega(1.0, base, m_r=m_r))


def optimum_design(optima_csv, criterion: str, base: Parameters, zeta_theta: float,
                   flow: str = "band") -> Parameters:
    """The optimum of ``criterion`` under ``flow`` from the optima table (CSV), at Omega = 1."""
    opt = pd.read_csv(optima_csv).set_index(["criterion", "flow"]).loc[(criterion, flow)]
    return design_at_omega1(base, opt.m_r, opt.r_r, zeta_theta)


OPTIMA_COLUMNS = ("criterion", "flow", "Omega_lo", "Omega_hi", "n_flow", "m_r", "r_r", "cost",
                  "A", "A_LO", "S", "nes_share", "regime", "U")


def optima_table(runs: list[dict], landscapes: dict[str, pd.DataFrame], base: Parameters,
                 zeta_theta: float, flows: dict[str, Flow], thresholds=None,
                 sim_options: dict | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The optima table and the swarm-versus-grid check.

    ``runs`` are the metadata of :func:`run_pso` outputs (criterion, flow,
    best_m_r, best_r_r, best_cost); ``landscapes`` the :func:`landscape` tables
    by flow name.  Each optimum is evaluated afresh (its ``cost`` column) and
    classified at Omega = 1.
    """
    from .cases import run_with_baseline

    sim_options = sim_options or {}
    rows, checks = [], []
    designs = [design_at_omega1(base, r["best_m_r"], r["best_r_r"], zeta_theta) for r in runs]
    at1 = run_with_baseline(designs, thresholds=thresholds, **sim_options)
    for i, r in enumerate(runs):
        flow = flows[r["flow"]]
        ev = Objective(base, zeta_theta, flow, sim_options).evaluate(r["best_m_r"], r["best_r_r"]).iloc[0]
        om = flow.omegas if flow.mode != "fixed_U" else np.array([np.nan])
        rows.append({"criterion": r["criterion"], "flow": r["flow"], "Omega_lo": float(om[0]),
                     "Omega_hi": float(om[-1]), "n_flow": flow.n_flow, "m_r": r["best_m_r"],
                     "r_r": r["best_r_r"], "cost": float(ev[f"cost_{r['criterion']}"]),
                     "A": float(ev.A), "A_LO": float(ev.A_LO), "S": float(ev.S),
                     "nes_share": float(ev.nes_share), "regime": str(at1.regime[i]),
                     "U": designs[i].U})
        land = landscapes[r["flow"]]
        k = int(np.argmin(land[f"cost_{r['criterion']}"].to_numpy()))
        gm, gr = np.unique(land.m_r), np.unique(land.r_r)
        checks.append({"criterion": r["criterion"], "flow": r["flow"], "pso_cost": r["best_cost"],
                       "grid_cost": float(land[f"cost_{r['criterion']}"].iloc[k]),
                       "pso_m_r": r["best_m_r"], "pso_r_r": r["best_r_r"],
                       "grid_m_r": float(land.m_r.iloc[k]), "grid_r_r": float(land.r_r.iloc[k]),
                       "dm_r": float(gm[1] - gm[0]), "dr_r": float(gr[1] - gr[0]),
                       "pso_at_least_as_good": r["best_cost"]
                       <= float(land[f"cost_{r['criterion']}"].iloc[k])})
    table = pd.DataFrame(rows, columns=list(OPTIMA_COLUMNS))
    return table, pd.DataFrame(checks)
