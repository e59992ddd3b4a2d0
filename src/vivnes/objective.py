"""The costs of the NES design (m_r, r_r) a particle swarm minimises, paper Sec. 4.3.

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
depend on (m_r, r_r) only and a baseline's on (m_r, U) only, and both are cached
(a swarm revisits designs: particles held at a bound by ``bh_strategy: nearest``
sit on the same point iteration after iteration).  The swarm itself is
:mod:`vivnes.swarm`.
"""
from __future__ import annotations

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


def landscape(objective: Objective, m_r: np.ndarray, r_r: np.ndarray) -> pd.DataFrame:
    """Every cost on the grid m_r x r_r, in one batched call (rows: m_r-major)."""
    M, R = np.meshgrid(np.asarray(m_r, float), np.asarray(r_r, float), indexing="ij")
    return objective.evaluate(M.ravel(), R.ravel())
