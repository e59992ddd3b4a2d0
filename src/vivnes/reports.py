"""Markdown reports: the accuracy table, the claims report and the PSO optima table.

Each function takes the tables the pipeline built and returns the whole document as
one string, so the wording lives in the library (and is tested), not in scripts.
"""
from __future__ import annotations

import pandas as pd

from .io import markdown_table

ACCURACY_COLUMNS = ("source", "m_r", "r_r", "zeta_theta", "U", "Omega", "in_lockin", "A_rk4",
                    "A_rk4_fine", "A_dop853", "dA_rk4", "dA_rk4_fine", "mean_max_rk4",
                    "mean_max_dop853", "dmax_rk4", "A_LO_dop853", "dA_LO_rk4", "lyapunov",
                    "integrator_dependent")

SURVIVAL_COLUMNS = ("criterion", "flow", "m_r", "r_r", "n_flow", "S_table", "S_rk4", "S_rk4_fine",
                    "S_dop853", "S_dop853_fine", "dS_rk4", "dS_rk4_fine", "n_dependent", "S_holds")


def _median(values) -> str:
    values = pd.Series(values, dtype=float).dropna()
    return f"{values.median():.2e}" if len(values) else "n/a"


def accuracy_markdown(table: pd.DataFrame, accuracy: dict, optima: pd.DataFrame | None = None,
                      lockin_A_LO_min: float | None = None) -> str:
    """``results/accuracy.md``: whether each optimum's band S holds, every re-integrated point,
    the flag, and summary lines.

    ``accuracy`` is the ``review.accuracy`` config section (dt_fine, rtol, atol, rel_tol,
    points_per_curve, points_in_lockin, S_tol); ``optima`` is
    :func:`vivnes.survival.optima_survival` (one row per optimum) and ``lockin_A_LO_min``
    the lock-in threshold ``review.lockin_A_LO_min``; without them those parts are left out.
    """
    dep = table.integrator_dependent.astype(bool)
    median = _median(table.dA_rk4[~dep]) if (~dep).any() else "n/a (every point is flagged)"
    band_rule = (f" (A_LO >= {lockin_A_LO_min:g})" if lockin_A_LO_min is not None else "")
    text = [
        "# Integrator accuracy", "",
        f"Each point integrated three ways: RK4 at the run's step, RK4 at dtau = {accuracy['dt_fine']:g}, "
        f"and the adaptive DOP853 reference (rtol {accuracy['rtol']:g}, atol {accuracy['atol']:g}).  "
        "`dA_*` and `dmax_*` are relative differences against DOP853 of A and of the mean eta "
        "maximum, each RK4 run against the reference sampled on its own grid (so that a difference "
        "is the integrator's error, not a sampling one).  `integrator_dependent` is true where an "
        "amplitude differs by more than "
        f"{accuracy['rel_tol']:g} or the Lyapunov exponent is positive (chaotic): read no precision "
        "into those points; the bifurcation figures draw them hollow.", "",
        "The sample: the five regime examples; for every Fig 7, 8 and 10 curve, "
        f"{accuracy.get('points_in_lockin', 0)} points spread over its lock-in band{band_rule} "
        f"(`in_lockin`) and {accuracy.get('points_per_curve', 0)} spread over its whole U grid; "
        "and every PSO optimum at each flow point at which it was judged, with its locked "
        "baseline (`A_LO_dop853`, `dA_LO_rk4`).", "",
        f"{int(dep.sum())} of {len(table)} points depend on the integrator; "
        f"median dA_rk4 over the others: {median}."]
    if "in_lockin" in table:
        inside = table.in_lockin.fillna(False).astype(bool)
        d_in = dep[inside]
        text += ["", f"Inside the curves' lock-in bands: {int(d_in.sum())} of {int(inside.sum())} "
                 f"points depend on the integrator; median dA_rk4 over the others: "
                 f"{_median(table.dA_rk4[inside & ~dep])}, dA_rk4_fine: "
                 f"{_median(table.dA_rk4_fine[inside & ~dep])}."]
    if optima is not None:
        held = optima.S_holds.astype(bool)
        text += [
            "", "## Do the optima survive a converged integrator?", "",
            "One row per PSO optimum (criterion and flow reading of `results/tables/pso_optima.csv`): "
            "its band suppression S = 1 - mean A / mean A_LO over its flow points, computed with each "
            "integrator's A and A_LO (`S_table` is the optima table's value, RK4 at the run's step; "
            "`S_dop853_fine` is the reference sampled on the fine step's grid, against which "
            "`dS_rk4_fine` is measured).  "
            f"The band S holds when |S_dop853 - S_rk4| <= {accuracy['S_tol']:g} (`S_holds`); "
            "`n_dependent` counts the flow points flagged integrator-dependent.", "",
            f"{int(held.sum())} of {len(optima)} optima hold their band S under DOP853."]
        for flow, g in optima.groupby("flow", sort=False):
            if len(g) < 2:
                continue
            order = {n: " > ".join(g.sort_values(f"S_{n}", ascending=False, kind="stable").criterion)
                     for n in ("rk4", "dop853")}
            same = "the same order" if order["rk4"] == order["dop853"] else "**a different order**"
            text += ["", f"Flow `{flow}`, optima by band S: RK4 {order['rk4']}; DOP853 "
                     f"{order['dop853']} ({same})."]
        text += ["", markdown_table(optima[[c for c in SURVIVAL_COLUMNS if c in optima]])]
    text += ["", "## Every point", "",
             markdown_table(table[[c for c in ACCURACY_COLUMNS if c in table]]), ""]
    return "\n".join(text)


def claims_markdown(table: pd.DataFrame, lockin_A_LO_min: float) -> str:
    """``results/claims.md``: the claims table (claim, evidence, rule, verdict) with totals."""
    counts = table.verdict.value_counts()
    text = [
        "# Which of the paper's claims reproduce", "",
        "Generated by `snakemake results/claims.md` from this run's data; every verdict is computed "
        "by the rule stated in its row (`src/vivnes/claims.py`).  A U is inside a curve's lock-in "
        f"band when its locked baseline has A_LO >= {lockin_A_LO_min:g}.  Optima: `band` = judged "
        "over a band of Omega around resonance (default), `omega1` = at Omega = 1 only.  "
        "`reference_verdict`: the verdict under the converged integrator where this run knows it "
        "(regime examples re-checked by DOP853, the optima's band S; `results/accuracy.md`); "
        "every claim under RK4 at a quarter of the step, and under the other assumptions, is in "
        "`results/robustness.md` (`snakemake -j2 robustness`).", "",
        "Totals: " + ", ".join(f"{v} {k}" for k, v in counts.items()) + ".", "",
        markdown_table(table), ""]
    return "\n".join(text)


def optima_markdown(table: pd.DataFrame, check: pd.DataFrame) -> str:
    """``results/tables/pso_optima.md``: the optima and the swarm-versus-grid check."""
    text = [
        "# PSO optima", "",
        "One row per criterion and flow reading; `A`, `A_LO`, `S`, `nes_share` are band means for "
        "`band` (a fresh evaluation of the optimum), `regime` and `U` at Omega = 1.", "",
        markdown_table(table), "",
        "## Did the swarm find the optimum?", "",
        "PSO's best cost beside the best cost on the dense grid (same cost function); `dm_r`, `dr_r` "
        "are the grid spacings.", "",
        markdown_table(check), ""]
    return "\n".join(text)
