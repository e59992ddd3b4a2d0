"""The design chart (issue 35, item 2; docs/model.md §20.7): which absorber, for which cylinder,
at which added mass.  No second copy of the absorber study: each cell of the (m*, zeta) grid runs
today's study (:func:`vivnes.study.absorbers.optimise`, :func:`~vivnes.study.absorbers.evaluation_cases`,
:func:`~vivnes.study.absorbers.evaluate`: one integrator, one swarm, one absorber table) on its own
cylinder, with the band S judged over that cylinder's own lock-in
(:func:`vivnes.study.griffin.lockin_flow`) instead of the paper's Omega band."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from vivnes.analysis.design_chart import (
    BAND,
    LOCKIN,
    PAPER,
    band_max,
    m_star_value,
    max_theta_rate,
    seed_spread,
    stroke_over_D,
)
from vivnes.analysis.absorber_verdicts import integrator_dependent
from vivnes.analysis.griffin import fluid_of, mass_damping
from vivnes.model.absorbers import DESIGN_FIELDS, OPTIMISED, ROWS
from vivnes.model.params import Parameters
from vivnes.numerics.integrate import simulate
from vivnes.study.absorbers import (
    band_runs,
    case_parameters,
    dop853_band,
    evaluate_runs,
    evaluation_cases,
    nominal_design,
    objective,
    optimise,
)
from vivnes.study.griffin import lockin_flow, sweep
from vivnes.study.objective import Flow


def chart_cells(
    base: Parameters, m_stars, zetas, C_A: float, fluids: dict, water_below_m_star: float
) -> pd.DataFrame:
    """The chart's cylinders, one per (m*, zeta): cell name, fluid (water below
    ``water_below_m_star``, else air), m_star, zeta, alpha = (m* + C_A) zeta, rho, m = m* rho pi D^2 / 4,
    D, nu, and ``paper`` (whether it is the paper's own cylinder); in the order m* then zeta.

    An entry :data:`~vivnes.analysis.design_chart.PAPER` of ``m_stars`` is ``base``'s own cylinder
    (its m and rho as they are, so m* = m / (rho pi D^2 / 4)); at ``base``'s zeta it is the paper's
    cylinder exactly (``paper`` True), the cell where the chart also optimises for the paper's band."""
    rows = []
    for entry in m_stars:
        ms = m_star_value(entry, base.m, base.rho, base.D)
        fluid = fluid_of(ms, water_below_m_star)
        rho = base.rho if entry == PAPER else float(fluids[fluid]["rho"])
        for z in zetas:
            rows.append(
                {
                    "cell": f"m*={ms:{'.3g' if entry == PAPER else 'g'}} zeta={float(z):g}",
                    "fluid": fluid,
                    "m_star": ms,
                    "zeta": float(z),
                    "alpha": float(mass_damping(ms, z, C_A)),
                    "rho": rho,
                    "m": base.m if entry == PAPER else ms * rho * math.pi * base.D**2 / 4.0,
                    "D": base.D,
                    "nu": float(fluids[fluid]["nu"]),
                    "paper": entry == PAPER and float(z) == base.zeta,
                }
            )
    return pd.DataFrame(rows)


def cell_base(base: Parameters, cell) -> Parameters:
    """``base`` with the cylinder of ``cell`` (a row of :func:`vivnes.study.griffin.cells`)."""
    return base.replace(m=float(cell.m), rho=float(cell.rho), zeta=float(cell.zeta))


def band_strokes(designs: pd.DataFrame, base: Parameters, flow: Flow, sim_options: dict | None = None):
    """The stroke [D] and the largest rotation rate [rad per unit tau] of every design over the
    speeds of ``flow`` (those its band S is judged at), in one integrator call: per design, the
    largest over the band of :func:`vivnes.analysis.design_chart.stroke_over_D` and of
    :func:`~vivnes.analysis.design_chart.max_theta_rate` of each run's permanent regime (its
    summary's range of the absorber coordinate and largest |x'|; NaN if a point blew up).

    ``designs``: rows with ``kind`` (``Parameters.absorber``), ``m_r`` and the design fields
    (:func:`vivnes.study.absorbers.case_parameters`).  Returns two arrays, one entry per row."""
    runs = [
        case_parameters(c, base, u) for c in designs.itertuples() for u in flow.speeds(base, float(c.m_r))
    ]
    if not runs:
        return np.empty(0), np.empty(0)
    return runs_strokes(designs, simulate(runs, **dict(sim_options or {})), flow.n_flow)


def runs_strokes(designs: pd.DataFrame, res, n_flow: int):
    """:func:`band_strokes` of ``designs`` from runs already made: ``res``'s first
    ``len(designs) * n_flow`` runs are each design's runs over the band's ``n_flow`` speeds,
    design-major (as :func:`band_strokes` and :func:`vivnes.study.absorbers.band_runs` make them)."""
    n = len(designs) * int(n_flow)
    kind = np.repeat(designs.kind.to_numpy(), n_flow)
    r_r = np.repeat(designs.r_r.to_numpy(float), n_flow)
    stroke = stroke_over_D(kind, r_r, res.theta_min[:n], res.theta_max[:n])
    return band_max(stroke, n_flow), band_max(max_theta_rate(kind, res.theta_dot_abs_max[:n]), n_flow)


def _design_row(row: str, m_r: float, zeta_theta: float, free: dict, **extra) -> dict:
    """One design of the chart's designs table: the row, kind, m_r, the design fields (NaN
    where the absorber has none) from the free fields ``free``, and ``extra``."""
    fields = nominal_design(row, m_r, zeta_theta, free)
    return {
        "absorber": row,
        "kind": ROWS[row].absorber,
        "m_r": float(m_r),
        **{f: fields.get(f, math.nan) for f in DESIGN_FIELDS},
        **extra,
    }


def optimise_seeds(
    row: str,
    m_r: float,
    base: Parameters,
    flow: Flow,
    zeta_theta: float,
    swarm: dict,
    seeds,
    bounds: dict,
    n_grid: int,
    sim_options: dict | None = None,
    score: str = "S_lockin",
):
    """:func:`vivnes.study.absorbers.optimise` of ``row`` at ``m_r`` once per swarm seed of
    ``seeds`` (one objective: the landscape integrated once).  The optimum kept is the best over
    the seeds (the first of equals); ``S_seed_spread`` = max - min of the seeds' best S.

    Returns (meta, designs): the kept optimum's meta (with ``seed``, ``S_seed_spread``, ``bounds``)
    and the designs it found: each seed's optimum (``source`` "seed", ``kept``) and every landscape
    point (``source`` "landscape"), with their band S over ``flow`` (column ``score``) and ``blew_up``."""
    shared = objective(row, m_r, base, flow, zeta_theta, sim_options)
    metas, grid = [], None
    for s in seeds:
        _, grid, meta = optimise(
            row,
            m_r,
            base,
            flow,
            zeta_theta,
            {**swarm, "seed": int(s)},
            bounds,
            n_grid,
            sim_options,
            shared=shared,
        )
        metas.append({**meta, "seed": int(s)})
    k = int(np.argmax([m["S"] for m in metas]))
    kept = {**metas[k], "S_seed_spread": seed_spread([m["S"] for m in metas]), "bounds": bounds[row]}
    designs = [
        _design_row(
            row,
            m_r,
            zeta_theta,
            m["best"],
            source="seed",
            seed=m["seed"],
            kept=j == k,
            **{score: m["S"]},
            blew_up=not np.isfinite(m["S"]),
        )
        for j, m in enumerate(metas)
    ]
    names = list(bounds[row])
    for g in grid.itertuples(index=False):
        free = {n: float(getattr(g, n)) for n in names}
        designs.append(
            _design_row(
                row,
                m_r,
                zeta_theta,
                free,
                source="landscape",
                seed=-1,
                kept=False,
                **{score: float(g.S)},
                blew_up=bool(g.blew_up),
            )
        )
    return kept, designs


def _optimised_rows(
    objective: str,
    flows: dict,
    cb: Parameters,
    cell_name: str,
    masses,
    detunes,
    zeta_theta: float,
    swarm: dict,
    seeds,
    bounds: dict,
    n_grid: int,
    wide: Flow,
    thresholds,
    lockin_A_LO_min: float,
    opts: dict,
    reference: dict | None,
    log,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The rows of one cell optimised for the band S over ``flows[objective]`` (``objective``:
    :data:`~vivnes.analysis.design_chart.LOCKIN` or :data:`~vivnes.analysis.design_chart.BAND`):
    every optimised row at every m_r of ``masses`` by :func:`optimise_seeds`, every design (nominal
    and ``detunes``) evaluated over that band (``S_<objective>``, ``A_<objective>``,
    ``A_LO_<objective>``, S_wide, the dissipated share, the regime at Omega = 1) and over each other
    band of ``flows`` (``S_<name>``, ``A_<name>``, ``A_LO_<name>``); with ``reference``, DOP853's
    band S over the objective's band; the stroke and rotation rate over its speeds.

    Returns (table, designs), both with ``objective``."""
    flow, score = flows[objective], f"S_{objective}"
    optima, found = [], []
    for m_r in masses:
        for row in OPTIMISED:
            meta, designs = optimise_seeds(
                row, float(m_r), cb, flow, zeta_theta, swarm, seeds, bounds, n_grid, opts, score
            )
            optima.append(meta)
            found += designs
            if log:
                log.info(
                    "%s m_r %g %s: %s %.4g (%s, seed %d; spread over %d seeds %.3g)",
                    cell_name,
                    m_r,
                    row,
                    score,
                    meta["S"],
                    meta["optimum_from"],
                    meta["seed"],
                    len(seeds),
                    meta["S_seed_spread"],
                )
    cases = evaluation_cases(optima, masses, detunes, zeta_theta)
    out, band = evaluate_runs(cases, cb, flow, wide, thresholds, lockin_A_LO_min, opts)
    out = out.rename(columns={"S": score, "A": f"A_{objective}", "A_LO": f"A_LO_{objective}"})
    for name, other in flows.items():
        if name != objective:  # the same designs over the other band
            A, A_LO, out[f"S_{name}"] = band_runs(cases, cb, other, opts)[:3]
            out[f"A_{name}"], out[f"A_LO_{name}"] = A.mean(1), A_LO.mean(1)
    out["objective"] = objective
    if reference is not None:
        ref = dop853_band(cases, cb, flow, reference["rtol"], reference["atol"], opts)
        out["S_dop853"] = ref["S_dop853"].to_numpy()
        out["integrator_dependent"] = integrator_dependent(out[score], out.S_dop853, reference["S_tol"])
    found = pd.DataFrame(found)
    found["objective"] = objective
    # the cases' strokes from the band's runs evaluate_runs made; the found designs' run now
    out["stroke_over_D"], out["max_theta_rate"] = runs_strokes(cases, band, flow.n_flow)
    found["stroke_over_D"], found["max_theta_rate"] = band_strokes(found, cb, flow, opts)
    spread = {(o["row"], float(o["m_r"])): o["S_seed_spread"] for o in optima}
    out["S_seed_spread"] = [spread.get((a, float(m)), math.nan) for a, m in zip(out.absorber, out.m_r)]
    return out, found


def band_seeds(study_seed: int, seeds) -> list[int]:
    """The swarm seeds of the paper's band rows: the absorber study's own (``pso.seed``) first, so
    that its optimum is among them, then the chart's others (``cylinders.seeds``)."""
    return [int(study_seed), *(int(s) for s in seeds if int(s) != int(study_seed))]


def design_cell(
    cell,
    base: Parameters,
    U_r,
    U_per_U_r: float,
    lockin_fraction: float,
    band_n: int,
    masses,
    detunes,
    zeta_theta: float,
    swarm: dict,
    bounds: dict,
    n_grid: int,
    paper_band: Flow,
    wide: Flow,
    thresholds=None,
    lockin_A_LO_min: float = 0.05,
    sim_options: dict | None = None,
    log=None,
    seeds=(1,),
    reference: dict | None = None,
    paper_study: dict | None = None,
) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """One cylinder of the chart: its bare response over ``U_r`` (the run's settings), the band
    over its lock-in (A_LO >= ``lockin_fraction`` x its peak, ``band_n`` Omega), each optimised
    row of the absorber study at each m_r of ``masses`` for S over that band, and every design
    (nominal and ``detunes``) evaluated over it (``S_lockin``, S_wide over ``wide``, the
    dissipated share, the regime at Omega = 1) and over ``paper_band`` (``S_band``): the rows of
    ``objective`` "lockin" (:func:`_optimised_rows`).

    Each optimised row is optimised once per swarm seed of ``seeds`` (:func:`optimise_seeds`: the
    best kept, ``S_seed_spread`` the seeds' max - min, NaN for Den Hartog's row); every design's
    ``stroke_over_D`` and ``max_theta_rate`` are over its objective's band's speeds (:func:`band_strokes`).
    With ``reference`` (``rtol``, ``atol``, ``S_tol``: ``review.accuracy``), every design's band S
    over the objective's band again by the DOP853 reference (``S_dop853``,
    :func:`vivnes.study.absorbers.dop853_band`) and ``integrator_dependent`` (|S_dop853 - S| > S_tol,
    or DOP853 failed), as the absorber study's table.

    ``paper_study`` (the paper's cell only, ``cell.paper``: the absorber study's ``swarm`` with its
    ``seed``, and its landscape ``n_grid``): the same rows again optimised as the absorber study
    optimises them, for the band S over ``paper_band`` with the study's swarm, landscape and
    bounds, and the seeds of :func:`band_seeds` (rows of ``objective`` "band"), which
    :func:`vivnes.analysis.design_chart.reproduction` holds against the study's own rows.

    Returns (table, designs, meta): one row per objective, absorber row, m_r and detune with the
    cell's columns; every design the optimisations found (each seed's optimum, every landscape
    point: :func:`optimise_seeds`) with its band S, stroke and rotation rate; meta holds the bare
    cylinder's lock-in band and the band's Omega."""
    opts = dict(sim_options or {})
    cb = cell_base(base, cell)
    bare, _ = sweep(
        pd.DataFrame([cell._asdict()]).drop(columns="Index", errors="ignore"),
        cb,
        U_r,
        U_per_U_r,
        "paper",
        cb.lam,
        cb.A0,
        lockin_fraction,
        **opts,
    )
    U_r = np.asarray(U_r, float)
    flow = lockin_flow(bare.iloc[0], cb.St, band_n, min_width_U_r=2.0 * float(U_r[1] - U_r[0]))
    flows = {LOCKIN: flow, BAND: paper_band}
    common = dict(
        cb=cb,
        cell_name=cell.cell,
        masses=masses,
        detunes=detunes,
        zeta_theta=zeta_theta,
        bounds=bounds,
        wide=wide,
        thresholds=thresholds,
        lockin_A_LO_min=lockin_A_LO_min,
        opts=opts,
        reference=reference,
        log=log,
    )
    parts = [_optimised_rows(LOCKIN, flows, swarm=swarm, seeds=seeds, n_grid=n_grid, **common)]
    if paper_study is not None and bool(getattr(cell, "paper", False)):
        study_swarm = paper_study["swarm"]
        parts.append(
            _optimised_rows(
                BAND,
                flows,
                swarm=study_swarm,
                seeds=band_seeds(study_swarm["seed"], seeds),
                n_grid=paper_study["n_grid"],
                **common,
            )
        )
    out = pd.concat([p[0] for p in parts], ignore_index=True)
    found = pd.concat([p[1] for p in parts], ignore_index=True)
    for k in ("cell", "fluid", "m_star", "zeta", "alpha", "rho", "m"):
        out.insert(0, k, getattr(cell, k))
        found.insert(0, k, getattr(cell, k))
    b = bare.iloc[0]
    meta = {
        "cell": cell.cell,
        "lockin_lo_U_r": float(b.lockin_lo_U_r),
        "lockin_hi_U_r": float(b.lockin_hi_U_r),
        "peak_A_LO": float(b.peak_A_over_D),
        "Omega_lo": flow.Omega_lo,
        "Omega_hi": flow.Omega_hi,
        "band_n": flow.n,
    }
    out["lockin_lo_U_r"], out["lockin_hi_U_r"] = meta["lockin_lo_U_r"], meta["lockin_hi_U_r"]
    out["Omega_lo"], out["Omega_hi"] = flow.Omega_lo, flow.Omega_hi
    return out, found, meta
