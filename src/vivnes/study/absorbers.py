"""The absorber comparison (docs/model.md §17): for the same added mass m_r m, which
absorber suppresses VIV best, whether by dissipation or by moving the lock-in, and does the
ranking survive a mistuned structure?

Five rows (:data:`ROWS`), each an absorber with its own free design fields, optimised at
each mass ratio for the band suppression S (the criterion ``S`` of
:mod:`vivnes.study.objective`, judged over the ``band`` reading of ``pso.flows``) by the paper's
swarm (:func:`optimise`), with a landscape grid as the check:

- ``rotational_nes``: the paper's NES, r_r and zeta_theta both free;
- ``rotational_nes_paper``: r_r free, zeta_theta held (the paper's PSO);
- ``tmd``: a linear tuned mass damper, f and zeta_a free;
- ``tmd_den_hartog``: the TMD at Den Hartog's classical tuning (:func:`den_hartog`), no optimiser;
- ``cubic_nes``: a cubic translational NES, kappa (searched in log10) and zeta_a free.

Every design is then judged again (:func:`evaluation_cases`, :func:`evaluate`) at its
nominal structure and on a structure whose natural frequency is off by ``detune``
(:func:`mistuned`: the absorber's physical parameters kept, its dimensionless ones scaled
by :data:`MISTUNING`), over the band (S), over a wide Omega range (S_wide), at Omega = 1
(regime, peak energy share) and by DOP853 (:func:`dop853_band`, S_dop853).
:func:`study_table` joins them.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from vivnes.model.absorbers import DESIGN_FIELDS, LOG10, NESTED, ROWS, USES, den_hartog, mistuned
from vivnes.study.objective import Flow, Objective, design_fields, landscape
from vivnes.model.params import Parameters, U_at_Omega
from vivnes.analysis.survival import band_suppression
from vivnes.study.swarm import run_pso
from vivnes.study.cases import run_with_baseline
from vivnes.numerics.dop853 import simulate_dop853
from vivnes.numerics.integrate import BatchResult, simulate


def row_bounds(row: str, bounds: dict) -> dict[str, tuple[float, float]]:
    """The swarm's bounds of ``row``'s free fields (``absorbers.bounds.<row>``), in its order."""
    return {name: tuple(float(x) for x in bounds[row][name]) for name in ROWS[row].free}


def at_bound(best: dict[str, float], bounds: dict[str, tuple[float, float]], rel: float = 1e-6) -> str:
    """The free fields of an optimum that sit on a bound of the search, as "f = 1.5 (upper)"
    (joined by "; "; empty if none): there the optimum may lie beyond the bounds."""
    out = []
    for name, (lo, hi) in bounds.items():
        x, tol = best[name], rel * (hi - lo)
        if abs(x - lo) <= tol or abs(x - hi) <= tol:
            out.append(f"{name} = {x:g} ({'lower' if abs(x - lo) <= tol else 'upper'})")
    return "; ".join(out)


def objective(row: str, m_r: float, base: Parameters, flow: Flow, zeta_theta: float,
              sim_options: dict | None = None) -> Objective:
    """The band-S objective of ``row`` at mass ratio ``m_r``: its free fields searched, its
    absorber and m_r held (``zeta_theta`` held where it is not free: the paper's row)."""
    return Objective(base, float(zeta_theta), flow, dict(sim_options or {}), names=ROWS[row].free,
                     fixed={"absorber": ROWS[row].absorber, "m_r": float(m_r)})


def optimise(row: str, m_r: float, base: Parameters, flow: Flow, zeta_theta: float, swarm: dict,
             bounds: dict, n_grid: int, sim_options: dict | None = None,
             progress=None, shared: Objective | None = None) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """The swarm and its landscape check for ``row`` at ``m_r``, criterion S.

    ``swarm``: the keyword arguments of :func:`vivnes.study.swarm.run_pso` but ``bounds``
    (n_particles, iterations, c1, c2, w, seed, bh_strategy); ``bounds``: ``absorbers.bounds``;
    ``n_grid``: landscape points per free field (evenly spaced, both bounds included).
    Both share one :class:`~vivnes.study.objective.Objective` (a design the swarm visited is not
    integrated again).  The optimum is the better of the swarm's and the grid's best
    (``optimum_from``: "swarm" when the swarm is at least as good).  ``shared``: that objective,
    given (:func:`objective` of the same row, m_r, base, flow, zeta_theta and options), so that
    several swarm seeds share its cache: the same numbers, the grid integrated once.

    Returns ``(history, grid, meta)``: the swarm's history, the landscape table, and the
    optimum: its free fields by name, ``S`` (= -cost), ``at_bound`` (:func:`at_bound`),
    ``optimum_from``, the swarm's and the grid's best cost, and the trajectories integrated.
    """
    b = row_bounds(row, bounds)
    obj = shared if shared is not None else objective(row, m_r, base, flow, zeta_theta, sim_options)
    res = run_pso(obj, "S", **swarm, bounds=b, progress=progress)
    grid = landscape(obj, *(np.linspace(lo, hi, int(n_grid)) for lo, hi in b.values()))
    k = int(np.argmin(grid.cost_S.to_numpy()))
    grid_cost = float(grid.cost_S.iloc[k])
    from_swarm = res.best_cost <= grid_cost
    best = res.best if from_swarm else {n: float(grid[n].iloc[k]) for n in b}
    cost = res.best_cost if from_swarm else grid_cost
    meta = {"row": row, "absorber": ROWS[row].absorber, "m_r": float(m_r), "best": best,
            "S": -cost, "at_bound": at_bound(best, b), "optimum_from": "swarm" if from_swarm else "grid",
            "swarm_cost": res.best_cost, "grid_cost": grid_cost, "n_integrated": obj.n_integrated}
    return res.history, grid, meta


def nominal_design(row: str, m_r: float, zeta_theta: float, best: dict | None = None) -> dict[str, float]:
    """The design fields of ``row`` at ``m_r`` (``DESIGN_FIELDS`` it uses): from the optimum's
    free fields ``best`` (:func:`optimise`'s meta), Den Hartog's formula, and ``zeta_theta``
    where the paper's row holds it."""
    r = ROWS[row]
    if row == "tmd_den_hartog":
        fields = den_hartog(m_r)
    else:
        fields = design_fields(tuple(best), tuple(best.values()))
        missing = [f for f in USES[r.absorber] if f not in fields]
        if missing != (["zeta_theta"] if row == "rotational_nes_paper" else []):
            raise ValueError(f"{row}: the optimum lacks {missing}")
        if missing:
            fields["zeta_theta"] = float(zeta_theta)
    return {f: float(fields[f]) for f in DESIGN_FIELDS if f in fields}


CASE_COLUMNS = ("absorber", "m_r", "detune", "kind", *DESIGN_FIELDS, "at_bound", "optimum_from")


def _inside(fields: dict, bounds: dict) -> bool:
    """Whether the design ``fields`` lies inside a row's search ``bounds`` (``log10_`` names)."""
    for name, (lo, hi) in bounds.items():
        x = fields[name[len(LOG10):]] if name.startswith(LOG10) else fields[name]
        x = math.log10(x) if name.startswith(LOG10) else x
        if not lo <= x <= hi:
            return False
    return True


def evaluation_cases(optima: list[dict], masses, detunes, zeta_theta: float) -> pd.DataFrame:
    """One row per (absorber row, m_r, detune): the dimensionless design fields integrated.

    ``optima``: :func:`optimise`'s meta of every optimised row and m_r (with its row's
    ``bounds``); ``masses`` the study's m_r; ``detunes`` the mistunings (0.0, the nominal
    structure, is added first).  Rows in :data:`ROWS` order, then m_r, then detune; a field
    a row's absorber does not use is NaN.  ``kind`` is ``Parameters.absorber``; ``at_bound``
    the optimum's free fields on a bound of the search (:func:`at_bound`; empty if none, and
    for Den Hartog's row); ``optimum_from`` where the design comes from: ``swarm`` or
    ``grid`` (:func:`optimise`), ``den_hartog``, or the :data:`NESTED` row whose optimum,
    inside this row's bounds, has the larger band S (the swarm and its grid missed it).
    """
    meta = {(o["row"], float(o["m_r"])): o for o in optima}
    ds = [0.0, *(float(d) for d in detunes if float(d) != 0.0)]
    out = []
    for row, r in ROWS.items():
        for m in masses:
            m = float(m)
            if r.free and (row, m) not in meta:
                raise ValueError(f"no optimum of {row} at m_r = {m:g}")
            nominal, source, bound = _row_design(row, m, meta, zeta_theta)
            for d in ds:
                fields = mistuned(nominal, r.absorber, d)
                out.append({"absorber": row, "m_r": m, "detune": d, "kind": r.absorber,
                            **{f: fields.get(f, math.nan) for f in DESIGN_FIELDS},
                            "at_bound": bound, "optimum_from": source})
    return pd.DataFrame(out, columns=list(CASE_COLUMNS))


def _row_design(row: str, m: float, meta: dict, zeta_theta: float) -> tuple[dict, str, str]:
    """The nominal design of ``row`` at mass ratio ``m``, where it comes from and its fields
    on a bound (:func:`evaluation_cases`): the row's own optimum (or Den Hartog's tuning), or
    the :data:`NESTED` row's when that lies inside this row's bounds with a larger band S."""
    own = meta.get((row, m), {})
    nominal = nominal_design(row, m, zeta_theta, own.get("best"))
    source, bound = own.get("optimum_from", "den_hartog"), own.get("at_bound", "")
    other = meta.get((NESTED.get(row), m))
    if other is None or not other["S"] > own["S"]:
        return nominal, source, bound
    design = nominal_design(other["row"], m, zeta_theta, other["best"])
    if not _inside(design, own["bounds"]):
        return nominal, source, bound
    searched = {n: (math.log10(design[n[len(LOG10):]]) if n.startswith(LOG10) else design[n])
                for n in own["bounds"]}
    return design, other["row"], at_bound(searched, {n: tuple(b) for n, b in own["bounds"].items()})


def case_parameters(case, base: Parameters, U: float) -> Parameters:
    """The :class:`Parameters` of one :func:`evaluation_cases` row at flow speed ``U`` [m/s]."""
    fields = {f: float(getattr(case, f)) for f in USES[case.kind]}
    return base.replace(absorber=case.kind, m_r=float(case.m_r), U=float(U), **fields)


def _flow_rows(cases: pd.DataFrame, base: Parameters, flow: Flow) -> tuple[list, list, list]:
    """(designs, baselines, speeds) of every case at every speed of ``flow``: the designs
    case-major, the distinct locked baselines (m_r, U), and each case's speeds."""
    designs, speeds, lo = [], [], {}
    for c in cases.itertuples():
        U = flow.speeds(base, float(c.m_r))
        speeds.append(U)
        designs += [case_parameters(c, base, u) for u in U]
        for u in U:
            lo.setdefault((float(c.m_r), float(u)), base.replace(m_r=float(c.m_r), U=float(u)))
    return designs, lo, speeds


def band_runs(cases: pd.DataFrame, base: Parameters, flow: Flow, sim_options: dict | None = None):
    """Every case of ``cases`` and its locked baselines over ``flow``, by RK4 in one
    batched call: per case the designs' amplitudes ``A`` and their baselines' ``A_LO`` (arrays
    of case x flow point), the band suppression ``S``, whether any run blew up, and the
    :class:`~vivnes.numerics.integrate.BatchResult` (the designs' runs first, case-major)."""
    cases = cases.reset_index(drop=True)
    designs, lo, _ = _flow_rows(cases, base, flow)
    keys = list(lo)
    res = simulate(designs + list(lo.values()), locked=[False] * len(designs) + [True] * len(lo),
                   **dict(sim_options or {}))
    nf = flow.n_flow
    A = res.A[:len(designs)].reshape(len(cases), nf)
    where = {k: len(designs) + j for j, k in enumerate(keys)}
    idx = np.array([[where[(float(m), float(u))] for u in flow.speeds(base, float(m))] for m in cases.m_r])
    A_LO = res.A[idx]
    blew = res.blew_up[:len(designs)].reshape(len(cases), nf).any(1) | res.blew_up[idx].any(1)
    S = np.array([band_suppression(a, b) for a, b in zip(A, A_LO)])
    return A, A_LO, S, blew, res


def evaluate(cases: pd.DataFrame, base: Parameters, band: Flow, wide: Flow, thresholds=None,
             lockin_A_LO_min: float = 0.05, sim_options: dict | None = None) -> pd.DataFrame:
    """Every case by RK4 at the run's step: over the band, over the wide range, at Omega = 1
    (the table of :func:`evaluate_runs`)."""
    return evaluate_runs(cases, base, band, wide, thresholds, lockin_A_LO_min, sim_options)[0]


def evaluate_runs(cases: pd.DataFrame, base: Parameters, band: Flow, wide: Flow, thresholds=None,
                  lockin_A_LO_min: float = 0.05,
                  sim_options: dict | None = None) -> tuple[pd.DataFrame, BatchResult]:
    """Every case by RK4 at the run's step: over the band, over the wide range, at Omega = 1;
    and the band's :class:`~vivnes.numerics.integrate.BatchResult` (:func:`band_runs`: the
    designs' runs first, case-major), for a caller that reads more of those runs.

    Columns: ``cases``' and
    ``A``, ``A_LO`` (band means) [-], ``S`` (band suppression, the swarm's criterion) [-],
    ``S_wide`` (the same over ``wide``) [-], ``wide_holds_lockin`` (both ends of the wide
    range outside the lock-in of the design and of its baseline: A and A_LO below
    ``lockin_A_LO_min``), ``dissipated_share`` (100 x the absorber damper's dissipated
    energy / the fluid's work on the cylinder, each summed over the band's points,
    tau >= tau_permanent) [%], ``blew_up`` (any band or wide point of the design or a
    baseline), and at Omega = 1 ``regime`` and ``peak_share`` (the largest instantaneous
    absorber energy share over tau >= tau_permanent) [%].
    """
    opts = dict(sim_options or {})
    cases = cases.reset_index(drop=True)
    out = cases.copy()
    for name, flow in (("band", band), ("wide", wide)):
        A, A_LO, S, blew, res = band_runs(cases, base, flow, opts)
        nf = flow.n_flow
        n = len(cases) * nf  # the designs' runs come first
        if name == "band":
            band_res = res
            out["A"], out["A_LO"], out["S"] = A.mean(1), A_LO.mean(1), S
            dis = res.dissipated[:n].reshape(len(cases), nf).sum(1)
            work = res.fluid_work[:n].reshape(len(cases), nf).sum(1)
            with np.errstate(divide="ignore", invalid="ignore"):
                out["dissipated_share"] = 100.0 * dis / work
            out["blew_up"] = blew
        else:
            out["S_wide"] = S
            ends = np.maximum(A[:, [0, -1]], A_LO[:, [0, -1]]).max(1)
            out["wide_holds_lockin"] = ends < lockin_A_LO_min
            out["blew_up"] = out["blew_up"].to_numpy(bool) | blew
    at1 = run_with_baseline([case_parameters(c, base, U_at_Omega(1.0, base, m_r=float(c.m_r)))
                             for c in cases.itertuples()], thresholds=thresholds, **opts)
    out["regime"] = [str(r) for r in at1.regime]
    out["peak_share"] = at1.nes.nes_share_max
    return out, band_res


def dop853_band(cases: pd.DataFrame, base: Parameters, band: Flow, rtol: float = 1e-10,
                atol: float = 1e-12, sim_options: dict | None = None) -> pd.DataFrame:
    """Every case's band S by the DOP853 reference (designs and locked baselines, sampled
    on the run's Delta-tau grid): ``cases``' identifying columns and ``S_dop853`` [-] (NaN
    where DOP853 failed on a design or a baseline: blow-up, step-size underflow)."""
    opts = {k: v for k, v in (sim_options or {}).items() if k in ("max_peaks", "blowup_bound")}
    cases = cases.reset_index(drop=True)
    designs, lo, _ = _flow_rows(cases, base, band)
    keys = list(lo)
    des = simulate_dop853(designs, rtol=rtol, atol=atol, **opts)
    ref = simulate_dop853(list(lo.values()), locked=True, rtol=rtol, atol=atol, **opts)
    nf = band.n_flow
    A = des.A.reshape(len(cases), nf)
    where = {k: j for j, k in enumerate(keys)}
    idx = np.array([[where[(float(m), float(u))] for u in band.speeds(base, float(m))] for m in cases.m_r])
    failed = des.blew_up.reshape(len(cases), nf).any(1) | ref.blew_up[idx].any(1)
    S = np.array([band_suppression(a, b) for a, b in zip(A, ref.A[idx])])
    out = cases[["absorber", "m_r", "detune"]].copy()
    out["S_dop853"] = np.where(failed, np.nan, S)
    return out


#: The columns of ``results/tables/absorbers.csv``, in order.
