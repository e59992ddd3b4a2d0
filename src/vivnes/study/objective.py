"""The costs of the NES design (m_r, r_r) a particle swarm minimises, paper Sec. 4.3, and of
any two (or one) design fields at a fixed m_r (the absorber study, docs/model.md §17).

Three criteria (docs/model.md §11.1), each turned into a cost to minimise:

- ``total_energy``: the mean total energy E over tau >= tau_permanent;
- ``S``: minus the suppression S = 1 - mean A_NES / mean A_LO;
- ``nes_share``: minus the mean NES share of the energy, 100 E_NES / E [%].

A candidate is judged at the flow speeds of a :class:`Flow`: by default a band
of Omega around the candidate's own resonance (the U at which
Omega = omega_f / omega takes each value depends on m_r), quantities
averaged over the band; or the single point Omega = 1; or fixed flow speeds.

:class:`Objective` evaluates a whole swarm (or a grid, :func:`landscape`) in one
batched call of the integrator, with the locked baselines only where the
criterion needs them (S).  Nothing is integrated twice: a design's trajectories
depend on its free fields only and a baseline's on (m_r, U) only, and both are cached
(a swarm revisits designs: particles held at a bound by ``bh_strategy: nearest``
sit on the same point iteration after iteration).  The swarm itself is
:mod:`vivnes.study.swarm`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from vivnes.analysis.efficiency import CRITERIA, suppression
from vivnes.model.absorbers import LOG10
from vivnes.model.params import Parameters, U_at_Omega
from vivnes.numerics.integrate import simulate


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


def field_name(name: str) -> str:
    """The :class:`~vivnes.model.params.Parameters` field a free design field sets."""
    return name[len(LOG10):] if name.startswith(LOG10) else name


def design_fields(names, values) -> dict[str, float]:
    """The :class:`~vivnes.model.params.Parameters` fields of one candidate: ``values`` of the
    free design fields ``names`` (``log10_<field>`` gives ``<field> = 10 ** value``)."""
    return {field_name(name): 10.0 ** float(v) if name.startswith(LOG10) else float(v)
            for name, v in zip(names, values)}


@dataclass
class Objective:
    """Costs of designs judged over ``flow``: by default the paper's (m_r, r_r) at fixed
    zeta_theta; ``names`` are any free design fields (``log10_`` prefix: searched in
    log10) and ``fixed`` the other design fields held (the absorber, m_r, ...).

    Only the criteria that need them (``S``) integrate locked baselines: a swarm
    for ``total_energy`` or ``nes_share`` integrates the designs alone.  Each
    distinct design is integrated once per :class:`Objective`, at every
    flow point, and each distinct baseline (m_r, U) once; both are cached, and since
    a trajectory's numbers do not depend on the batch it runs in, a cached cost is
    the one a new integration would give, bit for bit.  ``n_integrated`` counts
    every trajectory integrated (designs and baselines).
    """

    base: Parameters
    zeta_theta: float
    flow: Flow
    sim_options: dict = field(default_factory=dict)
    names: tuple[str, ...] = ("m_r", "r_r")
    fixed: dict = field(default_factory=dict)
    # design values -> per flow point, and (m_r, U) -> (A, blew_up); valid for the fields
    # above, so never passed on (dataclasses.replace makes a new, empty cache)
    _nes_cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    _lo_cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)
    n_integrated: int = field(default=0, init=False, compare=False)

    def __post_init__(self):
        self.names = tuple(self.names)
        clash = {field_name(n) for n in self.names} & set(self.fixed)
        if clash:
            raise ValueError(f"Objective: {sorted(clash)} both free and fixed")

    def evaluate(self, m_r, r_r, criteria=CRITERIA) -> pd.DataFrame:
        """:meth:`evaluate_points` of two free fields given as two arrays (the paper's m_r, r_r)."""
        return self.evaluate_points(np.column_stack([np.atleast_1d(np.asarray(m_r, float)),
                                                     np.atleast_1d(np.asarray(r_r, float))]), criteria)

    def evaluate_points(self, X, criteria=CRITERIA) -> pd.DataFrame:
        """Band quantities and the costs of ``criteria`` for each design, one integrator call.

        ``X`` is (n, len(names)): one row of free-field values per design.  Columns: the
        free fields (``names``), A, A_LO (band means), S, E, nes_share (band means),
        blew_up, and cost_<criterion> for each of ``criteria`` (inf if any point
        blew up: a design's, or for S also a baseline's).  Without S among
        ``criteria`` no baseline is integrated and A_LO, S are NaN.
        """
        criteria = tuple(criteria)
        unknown = [c for c in criteria if c not in CRITERIA]
        if unknown:
            raise ValueError(f"criteria {unknown}: expected some of {CRITERIA}")
        with_lo = any(c in NEEDS_BASELINE for c in criteria)
        X = np.asarray(X, float).reshape(-1, len(self.names))
        designs = [tuple(float(v) for v in row) for row in X]
        lo_keys = self._integrate(designs, with_lo)
        return self._tabulate(X, designs, lo_keys if with_lo else None, criteria)

    def _requests(self, designs: list[tuple[float, ...]], with_lo: bool):
        """What :meth:`_integrate` must integrate: the designs not in the cache and their runs
        at every flow point, the baselines' keys (m_r, U) of every design and flow point, and
        (``with_lo``) the keys not in the cache and their runs."""
        fields = {d: {"zeta_theta": self.zeta_theta, **self.fixed, **design_fields(self.names, d)}
                  for d in dict.fromkeys(designs)}
        mass = {d: f.get("m_r", self.base.m_r) for d, f in fields.items()}
        speeds = {m: self.flow.speeds(self.base, m) for m in dict.fromkeys(mass.values())}
        new = list(dict.fromkeys(d for d in designs if d not in self._nes_cache))
        nes = [self.base.replace(**fields[d], U=float(u)) for d in new for u in speeds[mass[d]]]
        lo_keys = [(mass[d], float(u)) for d in designs for u in speeds[mass[d]]]
        missing = list(dict.fromkeys(k for k in lo_keys if k not in self._lo_cache)) if with_lo else []
        return new, nes, lo_keys, missing, [self.base.replace(m_r=m, U=u) for m, u in missing]

    def _integrate(self, designs: list[tuple[float, ...]], with_lo: bool) -> list[tuple[float, float]]:
        """Integrate, in one call, every design of ``designs`` not in the cache at every flow
        point, and (``with_lo``) every locked baseline (m_r, U) they need that is not in it;
        returns the baselines' keys, design by design and flow point by flow point."""
        nf = self.flow.n_flow
        new, nes, lo_keys, missing, lo = self._requests(designs, with_lo)
        if not (nes or lo):
            return lo_keys
        res = simulate(nes + lo, locked=[False] * len(nes) + [True] * len(lo), **self.sim_options)
        self.n_integrated += len(nes) + len(lo)
        for i, key in enumerate(new):
            rows = slice(i * nf, (i + 1) * nf)
            self._nes_cache[key] = (res.A[rows].copy(), res.E[rows].copy(), res.nes_share[rows].copy(),
                                    bool(res.blew_up[rows].any()))
        for j, key in enumerate(missing):
            self._lo_cache[key] = (res.A[len(nes) + j], res.blew_up[len(nes) + j])
        return lo_keys

    def _tabulate(self, X: np.ndarray, designs: list, lo_keys: list | None, criteria: tuple) -> pd.DataFrame:
        """The table of :meth:`evaluate_points` from the caches (``lo_keys`` None: no
        baselines, A_LO and S NaN)."""
        n, nf = len(designs), self.flow.n_flow
        cached = [self._nes_cache[d] for d in designs]
        A, E, share = (np.array([c[k] for c in cached]).reshape(n, nf) for k in range(3))
        blew_nes = np.array([c[3] for c in cached], dtype=bool)
        if lo_keys is None:
            A_LO, blew_lo = np.full((n, nf), np.nan), np.zeros(n, bool)
        else:
            A_LO = np.array([self._lo_cache[k][0] for k in lo_keys]).reshape(n, nf)
            blew_lo = np.array([self._lo_cache[k][1] for k in lo_keys]).reshape(n, nf).any(axis=1)
        costs = {"total_energy": cost_total_energy(E), "S": cost_S(A, A_LO),
                 "nes_share": cost_nes_share(share)}
        df = pd.DataFrame({**{name: X[:, k] for k, name in enumerate(self.names)},
                           "A": A.mean(1), "A_LO": A_LO.mean(1),
                           "S": -costs["S"], "E": E.mean(1), "nes_share": share.mean(1),
                           "blew_up": blew_nes | blew_lo})
        for c in criteria:
            blew = blew_nes | blew_lo if c in NEEDS_BASELINE else blew_nes
            df[f"cost_{c}"] = np.where(blew, np.inf, costs[c])
        return df

    def cost(self, criterion: str, X: np.ndarray) -> np.ndarray:
        """pyswarms objective: X is (n_particles, len(names)), one column per free field;
        returns the (n_particles,) costs of ``criterion`` (only what it needs is integrated)."""
        if criterion not in CRITERIA:
            raise ValueError(f"criterion {criterion!r}: expected one of {CRITERIA}")
        return self.evaluate_points(X, (criterion,))[f"cost_{criterion}"].to_numpy()


def landscape(objective: Objective, *axes: np.ndarray) -> pd.DataFrame:
    """Every cost on the grid of ``axes`` (one per free field of ``objective``, the
    paper's m_r x r_r), in one batched call (rows: the first axis major)."""
    if len(axes) != len(objective.names):
        raise ValueError(f"landscape: {len(axes)} axes for the free fields {objective.names}")
    grids = np.meshgrid(*(np.asarray(a, float) for a in axes), indexing="ij")
    return objective.evaluate_points(np.column_stack([g.ravel() for g in grids]))
