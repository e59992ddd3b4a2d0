"""Particle-swarm optimisation of the NES design (m_r, r_r), paper Sec. 4.3, and the
optima table.

:func:`run_pso` minimises a cost of :class:`vivnes.study.objective.Objective` with pyswarms'
GlobalBestPSO (pyswarms kept from writing its log file into the working directory);
:func:`optima_table` evaluates the optima afresh (their check against the grid landscape is
:func:`vivnes.analysis.swarm_check.swarm_check`), and :func:`optimum_design` reads an optimum
back from the table.
"""
from __future__ import annotations

import contextlib
import json
import os
import tempfile
from dataclasses import dataclass

import numpy as np
import pandas as pd

from vivnes.io.logs import JobError
from vivnes.study.cases import run_with_baseline
from vivnes.study.objective import Flow, Objective
from vivnes.model.params import Parameters, U_at_Omega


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
    best: dict[str, float]  # the optimum's free fields, by name (the paper's m_r, r_r)
    best_cost: float
    history: pd.DataFrame  # iteration, particle, <field>..., cost, best_cost, best_<field>...

    @property
    def best_m_r(self) -> float:
        return self.best["m_r"]

    @property
    def best_r_r(self) -> float:
        return self.best["r_r"]


class SwarmBlewUp(JobError, ValueError):
    """Every particle of a swarm's first iteration blew up: one line, no traceback."""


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
    called after every iteration if given.  ``bounds`` names the objective's free fields
    (``objective.names``, in its order: the paper's m_r, r_r), one dimension each.
    A first iteration whose every particle costs +inf (every design or baseline blew up)
    stops the swarm with one line (:class:`SwarmBlewUp`): the swarm has no best to follow.
    """
    names = tuple(bounds)
    if names != objective.names:
        raise ValueError(f"bounds {names} are not the objective's free fields {objective.names}")
    lo = np.array([bounds[n][0] for n in names], float)
    hi = np.array([bounds[n][1] for n in names], float)
    if not np.all(lo < hi):
        raise ValueError(f"bounds must be ordered (low < high): {bounds}")
    rows = []
    state = np.random.get_state()
    np.random.seed(seed)
    try:
        def f(X):
            c = objective.cost(criterion, X)
            if not rows and not np.isfinite(c).any():
                raise SwarmBlewUp(f"criterion {criterion}: every one of the {len(c)} particles of the "
                                  "swarm's first iteration blew up (cost +inf), so the swarm has no best "
                                  "to follow; no design inside the bounds runs with these settings "
                                  "(run.dt, run.blowup_bound, physics)")
            rows.append((X.copy(), c.copy()))
            if progress is not None:
                progress(len(rows), float(np.min([r[1].min() for r in rows])))
            return c

        with _quiet_pyswarms():  # pyswarms writes report.log on import, unless told not to
            import pyswarms

            opt = pyswarms.single.GlobalBestPSO(n_particles=n_particles, dimensions=len(names),
                                                options={"c1": c1, "c2": c2, "w": w},
                                                bounds=(lo, hi), bh_strategy=bh_strategy)
        best_cost, best_pos = opt.optimize(f, iters=iterations, verbose=False)
    finally:
        np.random.set_state(state)
    frames = []
    running, run_pos = np.inf, (np.nan,) * len(names)
    for it, (X, c) in enumerate(rows):
        k = int(np.argmin(c))
        if c[k] < running:
            running, run_pos = float(c[k]), tuple(float(x) for x in X[k])
        frames.append(pd.DataFrame({"iteration": it, "particle": np.arange(len(c)),
                                    **{n: X[:, j] for j, n in enumerate(names)}, "cost": c,
                                    "best_cost": running,
                                    **{f"best_{n}": run_pos[j] for j, n in enumerate(names)}}))
    history = pd.concat(frames, ignore_index=True)
    best = {n: float(best_pos[j]) for j, n in enumerate(names)}
    return SwarmResult(criterion, best, float(best_cost), history)


def design_at_omega1(base: Parameters, m_r: float, r_r: float, zeta_theta: float) -> Parameters:
    """The design (m_r, r_r, zeta_theta) at its own resonance, Omega = 1."""
    m_r = float(m_r)
    return base.replace(m_r=m_r, r_r=float(r_r), zeta_theta=float(zeta_theta),
                        U=U_at_Omega(1.0, base, m_r=m_r))


def optimum_design(optima_csv, criterion: str, base: Parameters, zeta_theta: float,
                   flow: str = "band") -> Parameters:
    """The optimum of ``criterion`` under ``flow`` from the optima table (CSV), at Omega = 1."""
    from vivnes.io import read_csv

    opt = read_csv(optima_csv).set_index(["criterion", "flow"]).loc[(criterion, flow)]
    return design_at_omega1(base, opt.m_r, opt.r_r, zeta_theta)


OPTIMA_COLUMNS = ("criterion", "flow", "Omega_lo", "Omega_hi", "n_flow", "m_r", "r_r", "cost",
                  "A", "A_LO", "S", "nes_share", "dissipated_share", "regime", "U")


def optima_table(runs: list[dict], base: Parameters, zeta_theta: float, flows: dict[str, Flow],
                 thresholds=None, sim_options: dict | None = None) -> pd.DataFrame:
    """The optima table.

    ``runs`` are the metadata of :func:`run_pso` outputs (criterion, flow,
    best_m_r, best_r_r, best_cost).  Each optimum is evaluated afresh (its ``cost`` column) and
    classified at Omega = 1, where its ``dissipated_share`` is also taken: the share [%]
    of the fluid force's work on the cylinder that the NES damper dissipates over the
    permanent regime (docs/model.md §16.4), from the same run.
    """
    sim_options = sim_options or {}
    rows = []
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
                     "nes_share": float(ev.nes_share),
                     "dissipated_share": float(at1.nes.dissipated_share[i]), "regime": str(at1.regime[i]),
                     "U": designs[i].U})
    return pd.DataFrame(rows, columns=list(OPTIMA_COLUMNS))
