"""Markdown reports: the accuracy table, the claims report, the PSO optima table, the
Lyapunov review, the robustness table and the absorber comparison.

Each function takes the tables the pipeline built and returns the whole document as
one string, so the wording lives here (and is tested), not in scripts nor beside the
numerics: the numbers come from :mod:`vivnes.analysis.lyapunov_review`, :mod:`vivnes.analysis.robustness`
and the tables themselves.  No function here integrates anything, so a wording edit
reruns only the jobs that write Markdown.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from vivnes.analysis.evidence import FULL_SHARE, share_text
from vivnes.analysis.lyapunov_review import (check_verdicts, ensemble_chaos_ends, ensemble_summary,
                                             kernel_rows, map_sample_counts, window_wide)
from vivnes.analysis.robustness import (NOT_EVALUATED, evaluated_in_both, flat_overrides, variant_columns,
                                        verdict_changed)
from vivnes.io import markdown_table

ACCURACY_COLUMNS = ("source", "m_r", "r_r", "zeta_theta", "U", "Omega", "in_lockin", "A_rk4",
                    "A_rk4_fine", "A_dop853", "dA_rk4", "dA_rk4_fine", "mean_max_rk4",
                    "mean_max_dop853", "dmax_rk4", "A_LO_dop853", "dA_LO_rk4", "lyapunov",
                    "A_rk4_then_dop853", "A_dop853_then_rk4", "A_dop853_then_dop853",
                    "A_perturbed_min", "A_perturbed_max", "outcome", "integrator_dependent")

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
    :func:`vivnes.analysis.survival.optima_survival` (one row per optimum) and ``lockin_A_LO_min``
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
        "is the integrator's error, not a sampling one).", "",
        f"Where A by RK4 at the run's step and by DOP853 differ by more than {accuracy['rel_tol']:g} "
        "*relative* (|A_RK4 - A_DOP853| / A_DOP853), each end state is continued by both "
        "integrators (`A_rk4_then_dop853`: RK4's end state run on by DOP853, and so on) and DOP853 "
        f"starts from {accuracy.get('perturbed_starts', 0)} perturbed initial states "
        f"(`A_perturbed_min`-`A_perturbed_max`; each {accuracy.get('perturbation', 0):g} away, "
        "*absolute*, in state units).  `outcome` then says which it is: integrator error, "
        "coexisting attractors (multistable), a long transient of one run, a window not settled "
        "at tau_end, or chaotic with statistics that agree or disagree (the rule: docs/model.md, "
        "section 7.6).  `integrator_dependent` is true for integrator error, chaotic statistics "
        "that disagree, a long transient of RK4's run and an unsettled window: read no precision "
        "into those points; the bifurcation figures draw them hollow.", "",
        "The sample: the five regime examples; for every Fig 7, 8 and 10 curve, "
        f"{accuracy.get('points_in_lockin', 0)} points spread over its lock-in band{band_rule} "
        f"(`in_lockin`) and {accuracy.get('points_per_curve', 0)} spread over its whole U grid; "
        "and every PSO optimum at each flow point at which it was judged, with its locked "
        "baseline (`A_LO_dop853`, `dA_LO_rk4`).", "",
        f"{int(dep.sum())} of {len(table)} points depend on the integrator; "
        f"median dA_rk4 over the others: {median}."]
    if "outcome" in table:
        counts = table.outcome.value_counts()
        text += ["", "Outcomes: " + ", ".join(f"{k} {v}" for k, v in counts.items()) + "."]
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


def claims_markdown(table: pd.DataFrame, lockin_A_LO_min: float, note: str = "") -> str:
    """``results/claims.md``: the claims table (claim, evidence, rule, verdict) with totals;
    ``note``, if any, a paragraph under the title (:func:`vivnes.model.stepbound.override_note`)."""
    counts = table.verdict.value_counts()
    text = [
        "# Which of the paper's claims reproduce", "", *([note, ""] if note else []),
        "Generated by `snakemake results/claims.md` from this run's data; every verdict is computed "
        "by the rule stated in its row (`src/vivnes/analysis/claims.py`).  A U is inside a curve's lock-in "
        f"band when its locked baseline has A_LO >= {lockin_A_LO_min:g}.  Optima: `band` = judged "
        "over a band of Omega around resonance (default), `omega1` = at Omega = 1 only.  "
        "`reference_verdict`: the verdict under the converged integrator where this run knows it "
        "(regime examples re-checked by DOP853, the optima's band S; `results/accuracy.md`); "
        "every claim under RK4 at a quarter of the step, and under the other assumptions, is in "
        "`results/robustness.md` (`snakemake -j2 robustness`).", "",
        "Totals: " + ", ".join(f"{v} {k}" for k, v in counts.items()) + ".  `undetermined`: the run "
        "gives the rule too little evidence to decide (nothing to count, NaN evidence such as a "
        "curve without a lock-in band, or unknown cases that could give either of two verdicts).", "",
        markdown_table(table), ""]
    return "\n".join(text)


def _share_notes(table: pd.DataFrame) -> tuple[pd.DataFrame, list[str]]:
    """The optima table with ``dissipated_share`` flagged where it exceeds 100 % (a window
    too short to be permanent: :data:`vivnes.analysis.claims.FULL_SHARE`), and a paragraph on them."""
    over = table.dissipated_share > FULL_SHARE
    if not over.any():
        return table, []
    shown = table.astype({"dissipated_share": object})
    shown.loc[over, "dissipated_share"] = [share_text(v) for v in table.dissipated_share[over]]
    rows = "; ".join(f"{r.criterion} ({r.flow}): {r.dissipated_share:.1f} %"
                     for r in table[over].itertuples())
    return shown, [f"**dissipated_share over 100 %** ({rows}): over a permanent regime the NES dissipates at "
                   "most the fluid force's work, so the energy stored in the system fell over the window "
                   "tau >= tau_permanent, which is too short to be permanent; lengthen run.tau_end - "
                   "run.tau_permanent before reading these shares.", ""]


def optima_markdown(table: pd.DataFrame, check: pd.DataFrame) -> str:
    """``results/tables/pso_optima.md``: the optima and the swarm-versus-grid check; a
    ``dissipated_share`` over 100 % is flagged (:func:`_share_notes`)."""
    table, notes = _share_notes(table)
    text = [
        "# PSO optima", "",
        "One row per criterion and flow reading; `A`, `A_LO`, `S`, `nes_share` are band means for "
        "`band` (a fresh evaluation of the optimum), `dissipated_share`, `regime` and `U` at Omega = 1. "
        "`dissipated_share`: the energy the NES damper dissipates over tau >= tau_permanent, in % of "
        "the work the fluid force does on the cylinder there.", "",
        *notes,
        markdown_table(table), "",
        "## Did the swarm find the optimum?", "",
        "PSO's best cost beside the best cost on the dense grid (same cost function); `dm_r`, `dr_r` "
        "are the grid spacings.", "",
        markdown_table(check), ""]
    return "\n".join(text)


#: The methods of :func:`vivnes.numerics.lyapunov.review_table` (its ``method`` column), in words.
LYAPUNOV_METHODS = {"kernel": "RK4 kernel, two trajectories (Benettin)",
                    "rk4_tangent": "tangent of the RK4 map, same trajectory",
                    "dop853_tangent": "DOP853 state + tangent, own trajectory"}


def transient_sentence(table: pd.DataFrame, case: str, threshold: float) -> str:
    """A sentence on whether ``case``'s chaos (kernel, by window) is transient, and where it ends."""
    w = window_wide(table, "window", threshold)
    w = w[w.case == case]
    if w.empty:
        return f"No window exponents for {case}."
    r = w.iloc[0]
    cols = [c for c in w.columns if "-" in c and c[0].isdigit()]
    first, last = cols[0].split("-")[0], cols[-1].split("-")[1]
    if math.isnan(r.chaos_ends):
        return (f"{case}: the chaos persists: the finite-time exponent is still above {threshold:g} "
                f"in the last window, tau {cols[-1]} (it is not shown to be transient up to tau {last}).")
    if r.chaos_ends <= float(first):
        return (f"{case}: no chaos in the windows: the exponent is at most {threshold:g} from tau "
                f"{first} on.")
    return (f"{case}: the chaos is transient: the finite-time exponent falls to {threshold:g} or "
            f"below at tau {r.chaos_ends:g} and stays there up to tau {last}.")


def _lyapunov_check_section(table: pd.DataFrame, threshold: float, rel_tol: float) -> list[str]:
    """The independent check over the check window: rule, verdict table, one line per case."""
    chk = check_verdicts(table, threshold, rel_tol)
    cw = table[table.kind == "check"]
    cw_text = f"{cw.tau_start.iloc[0]:g}-{cw.tau_end.iloc[0]:g}" if len(cw) else "-"
    text = [f"## Independent check over tau {cw_text}", "",
            "Methods: " + "; ".join(f"`{k}`: {v}" for k, v in LYAPUNOV_METHODS.items()) + ". The tangent "
            "methods integrate the variational equations v' = J(x) v with J derived by sympy from Eq. (2). "
            "On a chaotic orbit DOP853's trajectory parts from the RK4 one after a few hundred tau (the "
            "two agree only as statistics over the window), and where the chaos is a transient one "
            "trajectory may leave it inside the window while another does not. Rule: a chaotic case "
            f"agrees if the kernel and DOP853 are both above {threshold:g} and within {100 * rel_tol:g} % "
            f"of each other; any other case if all three are below {threshold:g} in magnitude. For the "
            "chaotic cases the same comparison is made over nearby starts (eta(0) (1 + k eps), "
            "`review.lyapunov.check_members`, `ensemble_rel`): `*_chaotic` counts the starts above the "
            "threshold by each method, `*_mean` is their mean exponent, `agrees_mean` compares the means.",
            "", markdown_table(chk), ""]
    for r in chk.itertuples(index=False):
        text.append(f"- {r.case} ({r.expected}), from its own start: "
                    + ("agrees" if r.agrees else "does NOT agree")
                    + f": {_own_reason(r, threshold, rel_tol)} (kernel {r.kernel:.4g}, DOP853 "
                    f"{r.dop853_tangent:.4g}, same-trajectory tangent {r.rk4_tangent:.4g}).")
        if "starts" in chk.columns and not pd.isna(getattr(r, "starts")):
            text.append(f"- {r.case} over {int(r.starts)} starts: chaotic in the window on "
                        f"{int(r.kernel_chaotic)} by the kernel, {int(r.dop853_chaotic)} by DOP853; mean "
                        f"exponent of those {r.kernel_mean:.4g} (kernel) and {r.dop853_mean:.4g} (DOP853), "
                        f"{100 * r.rel_diff_mean:.1f} % apart: "
                        + ("agrees" if r.agrees_mean else "does NOT agree") + ".")
    return text + [""]


def _own_reason(r, threshold: float, rel_tol: float) -> str:
    """Why a case's own-start verdict of :func:`_lyapunov_check_section` is what it is, by the
    rule stated there: which estimates are on which side of the threshold, and how far apart
    the kernel and DOP853 are."""
    if r.expected == "chaotic":
        low = [name for name, v in (("the kernel", r.kernel), ("DOP853", r.dop853_tangent))
               if not v > threshold]
        if low:
            return f"{' and '.join(low)} not above {threshold:g}"
        apart = f"{100 * r.rel_diff_dop853:.1f} % apart"
        return f"both above {threshold:g}, {apart}" + ("" if r.agrees else f", more than {100 * rel_tol:g} %")
    high = [name for name, v in (("the kernel", r.kernel), ("DOP853", r.dop853_tangent),
                                 ("the same-trajectory tangent", r.rk4_tangent)) if not abs(v) < threshold]
    if high:
        return (("all three" if len(high) == 3 else " and ".join(high))
                + f" at or above {threshold:g} in magnitude: not {r.expected} by the exponent")
    return f"all three below {threshold:g} in magnitude"


def _lyapunov_window_section(table: pd.DataFrame, threshold: float) -> list[str]:
    """The kernel's exponents by window, the transient sentences, the map sample and
    DOP853's own trajectory by window (nothing if there are no windows)."""
    win = window_wide(table, "window", threshold)
    if not len(win):
        return []
    text = ["## Finite-time exponents by window (RK4 kernel)", "",
            "One row per point: the regime examples expected chaotic, then a sample of the "
            "regime maps' chaotic points (`case` = map:row). `chaos_ends`: start of the first "
            f"window from which the exponent stays at or below {threshold:g} (NaN: still chaotic "
            "in the last window).", "", markdown_table(win), ""]
    for case in table[(table.kind == "window") & (table.expected == "chaotic")
                      & ~table.case.str.contains(":")].case.unique():
        text.append("- " + transient_sentence(table, case, threshold))
    first_end = float(table[table.kind == "window"].tau_end.min())
    counts = map_sample_counts(win, first_end)
    if len(counts):
        text.append("- Map sample: " + "; ".join(
            f"{c.map} map: {c.persisting} of {c.points} still chaotic in the last window, {c.quiet} at "
            f"or below the threshold from tau {first_end:g} on" for c in counts.itertuples()) + ".")
    dop = window_wide(table, "window", threshold, method="dop853_tangent")
    if len(dop):
        text += ["", "DOP853's own trajectory, same windows:", "", markdown_table(dop)]
        for r in dop.itertuples(index=False):
            text.append(f"- {r.case} (DOP853): " + ("still chaotic in the last window"
                        if math.isnan(r.chaos_ends) else f"chaos ends at tau {r.chaos_ends:g}"))
    return text + [""]


def _lyapunov_ensemble_section(table: pd.DataFrame, threshold: float) -> list[str]:
    """How many nearby starts are chaotic in each window, and where each one's chaos ends."""
    ens = ensemble_summary(table, threshold)
    if not len(ens):
        return []
    text = ["## Nearby starts", "",
            "The chaotic examples started from eta(0) (1 + k eps), k = 1, 2, ... (eps = "
            "`review.lyapunov.ensemble_rel`): how many of the members are chaotic in each window. "
            "A chaotic transient ends at a time that depends on the start (and on the integrator).", "",
            markdown_table(ens), ""]
    t0 = float(kernel_rows(table, "ensemble").tau_start.min())
    for base, ends in ensemble_chaos_ends(table, threshold).items():
        fin = ends[np.isfinite(ends)]
        at = ", ".join(f"<= {e:g}" if e <= t0 else f"{e:g}" for e in sorted(fin)) or "-"
        text.append(f"- {base}: {len(fin)} of {len(ends)} nearby starts stop being chaotic within the "
                    f"windows (chaos ends at tau {at}); "
                    f"{len(ends) - len(fin)} are still chaotic in the last window.")
    return text + [""]


def lyapunov_markdown(table: pd.DataFrame, threshold: float, rel_tol: float) -> str:
    """``results/lyapunov.md``: the check, the window tables, the ensemble and the generated
    sentences, from the table of :func:`vivnes.numerics.lyapunov.review_table`.

    ``threshold``: the classifier's chaos threshold ``classifier.lyapunov_min`` [1/tau];
    ``rel_tol``: the relative difference within which two estimates agree
    (``review.lyapunov.rel_tol``).
    """
    text = ["# The largest Lyapunov exponent, checked", "",
            "Generated by `snakemake results/lyapunov.md` (`src/vivnes/numerics/lyapunov.py`). Exponents in "
            f"1/tau; the classifier calls a point chaotic above {threshold:g} "
            "(`classifier.lyapunov_min`).", ""]
    text += _lyapunov_check_section(table, threshold, rel_tol)
    text += _lyapunov_window_section(table, threshold)
    text += _lyapunov_ensemble_section(table, threshold)
    return "\n".join(text)


def robustness_summary(table: pd.DataFrame, overrides: dict[str, dict]) -> str:
    """Which verdicts of a :func:`vivnes.analysis.robustness.robustness_table` change under which
    assumption, as a paragraph."""
    names = variant_columns(table)
    ref = names[0]
    sentences = []
    for n in names[1:]:
        what = ", ".join(flat_overrides(overrides.get(n, {}))) or "no override"
        both = evaluated_in_both(table[n], table[ref])
        moved = table[verdict_changed(table[n], table[ref])]
        unjudged = "" if both.all() else (f" ({int((~both).sum())} claims are not evaluated in both, "
                                          f"marked {NOT_EVALUATED} or undetermined)")
        if moved.empty:
            sentences.append(f"Under `{n}` ({what}) every verdict evaluated in both is the same as in "
                             f"`{ref}`{unjudged}.")
        else:
            items = "; ".join(f"\"{r.claim}\": {r[ref]} -> {r[n]}" for _, r in moved.iterrows())
            sentences.append(f"Under `{n}` ({what}) {len(moved)} of the {int(both.sum())} verdicts "
                             f"evaluated in both change{unjudged}: {items}.")
    stable = int((table["changes"] == "").sum())
    sentences.append(f"{stable} of {len(table)} claims have the same verdict in every variant that "
                     f"evaluates them.")
    return " ".join(sentences)


def robustness_markdown(table: pd.DataFrame, optima: pd.DataFrame, overrides: dict[str, dict]) -> str:
    """``results/robustness.md``: the verdicts per variant, the band optima, the summary."""
    verdict_cols = ["claim", *variant_columns(table)]
    variants = "; ".join(f"`{n}`: {', '.join(flat_overrides(o)) or 'as main'}" for n, o in overrides.items())
    text = ["# Robustness of the paper's claims to our assumptions", "",
            "Each variant is the main configuration with the keys below overridden, built by the same "
            "rules into `results/variants/<name>/`; a verdict is computed by the same rule as in "
            "`results/claims.md`.", "",
            f"Variants: {variants}.", "",
            robustness_summary(table, overrides), "",
            markdown_table(table[verdict_cols]), "",
            "## The band optima per variant", "",
            markdown_table(optima), "",
            "## Evidence where it differs", "",
            markdown_table(table[["claim", "evidence"]]), ""]
    return "\n".join(text)


#: The columns of the absorber report's table of optima.
ABSORBER_OPTIMA_COLUMNS = ("absorber", "m_r", "r_r", "zeta_theta", "f", "zeta_a", "kappa", "S", "S_dop853",
                           "S_wide", "dissipated_share", "regime", "peak_share", "integrator_dependent",
                           "at_bound", "optimum_from")


def absorbers_markdown(table: pd.DataFrame, verdicts: pd.DataFrame, winners: pd.DataFrame,
                       mechanisms: pd.DataFrame, S_tol: float, study: dict) -> str:
    """``results/absorbers.md``: the absorber comparison (docs/model.md §17) from its table
    (:func:`vivnes.analysis.absorber_verdicts.study_table`) and what that module computed from
    it (``verdicts``, ``winners``, ``mechanisms``): verdicts, the winner at each m_r
    nominal and mistuned, the mechanism of each absorber's suppression, and the optima (a
    parameter an absorber does not have left empty).

    ``study``: ``band`` (pso.flows.band), ``wide`` (absorbers.wide), ``zeta_theta``
    (pso.zeta_theta), ``bounds`` (absorbers.bounds), ``figure_m_r``, ``wide_fraction``
    (:data:`vivnes.analysis.absorber_verdicts.WIDE_FRACTION`).
    """
    band, wide = study["band"], study["wide"]
    w = winners
    nominal = w[w.detune == 0.0]
    lines = [(f"at m_r = {r.m_r:g}, **{r.winner}** (residual {r.residual:.3g}); the runner-up "
              f"{r.runner_up} leaves {r.ratio:.2f} times as much ({r.runner_up_residual:.3g})")
             if r.winner else f"at m_r = {r.m_r:g}, no winner: every absorber row blew up"
             for r in nominal.itertuples()]
    mis = w[w.detune != 0.0][["m_r", "detune", "winner", "residual", "runner_up", "ratio"]]
    nom = table[table.detune == 0.0]
    blew = table[table.blew_up.astype(bool)]
    blown = (f"{len(blew)} of {len(table)} rows blew up (a state past run.blowup_bound): "
             + "; ".join(f"{r.absorber} m_r {r.m_r:g} d {r.detune:+g}" for r in blew.itertuples())
             + "; a blown-up row is never a winner, and a verdict its evidence could tip is "
             "`undetermined`." if len(blew) else f"None of the {len(table)} rows blew up.")
    bounds = "; ".join(f"{row}: " + ", ".join(f"{k} in [{lo:g}, {hi:g}]" for k, (lo, hi) in b.items())
                       for row, b in study["bounds"].items())
    text = [
        "# Which absorber suppresses VIV best at equal mass?", "",
        "Generated by `snakemake -j2 absorbers` from this run's data (docs/model.md §17); every verdict "
        "is computed by the rule stated in its row (`src/vivnes/analysis/absorber_verdicts.py`).  "
        "At each mass ratio m_r each absorber's own free parameters were optimised for the band suppression "
        f"S = 1 - mean A / mean A_LO over Omega {band['Omega_lo']:g} to {band['Omega_hi']:g} "
        f"({band['n']} points, the `band` reading of the paper's PSO), by the paper's swarm with a "
        f"landscape grid as its check (bounds: {bounds}; the paper's row holds zeta_theta = "
        f"{study['zeta_theta']:g}; Den Hartog's TMD is not optimised).  The residual 1 - S is the "
        "amplitude the absorber leaves, as a fraction of the locked baseline's: smaller is better.", "",
        "`S_wide` is the same suppression over Omega "
        f"{wide['Omega_lo']:g} to {wide['Omega_hi']:g} ({wide['n']} points), which holds the lock-in of "
        "the design and of its baseline (`wide_holds_lockin`): band S rewards a design that moves the "
        "lock-in out of the band; S_wide does not.  A suppression counts as dissipative when "
        f"S_wide >= {study['wide_fraction']:g} S.  `dissipated_share`: the absorber damper's dissipated "
        "energy over the fluid's work on the cylinder, summed over the band's points "
        "(tau >= tau_permanent) [%].  "
        "`regime` and `peak_share` (the largest instantaneous absorber energy share [%]) at Omega = 1.  "
        "`S_dop853`: the band S by the DOP853 reference; `integrator_dependent` where "
        f"|S_dop853 - S| > {S_tol:g} (review.accuracy.S_tol).  A mistuned structure has its natural "
        "frequency omega (1 + d), the absorber's physical parameters as designed; every row of "
        "`results/tables/absorbers.csv` is one (absorber, m_r, d).", "",
        "## Verdicts", "",
        "`undetermined`: the run gives the rule too little evidence (nothing to count, or cases "
        "without evidence that could give either of two verdicts).  " + blown, "",
        markdown_table(verdicts), "",
        "## The winner at each m_r (nominal structure)", "",
        *[f"- {line}" for line in lines], "",
        "## The winner on a mistuned structure", "",
        markdown_table(mis) if len(mis) else "No mistuning configured (absorbers.detune is empty).", "",
        "## Dissipation or a moved lock-in?", "",
        markdown_table(mechanisms), "",
        "## The optima (nominal structure)", "",
        markdown_table(nom[list(ABSORBER_OPTIMA_COLUMNS)].astype(object).where(nom.notna(), "")), "",
        f"The figure `results/fig_absorbers.pdf` draws the residual against m_r and, at m_r = "
        f"{study['figure_m_r']:g}, against d.", ""]
    return "\n".join(text)
