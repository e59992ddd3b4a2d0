"""The paper's claims (docs/model.md §14), each checked against our runs by a stated rule.

Every rule returns one of :data:`VERDICTS` and is a plain function of numbers,
so it can be tested on synthetic inputs.  :func:`claims_table` applies them to
the pipeline's outputs; each row carries the rule in words next to its
evidence, so a reader can redo the judgement.

"Lock-in band" of a curve: the flow speeds at which its locked baseline's
amplitude A_LO is at least ``lockin_A_LO_min`` (a config key).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from vivnes.analysis.evidence import (FULL_SHARE, NOT, PARTLY, REPRODUCED, UNDETERMINED, VERDICTS,  # noqa: F401
                       count_finite, count_rule, share_text)

# The thresholds of the rules of :func:`claims_table`; each row's rule text is formatted
# from the same constant its verdict uses, so the two cannot drift apart.
#: The regime every PSO optimum should be in at Omega = 1 (Sec. 4.3).
OPTIMA_REGIME = "SMR"
#: An optimum "sits at" the lower r_r bound when its r_r is within this fraction above it.
R_R_AT_BOUND_REL = 0.01
#: An energy optimum's m_r is "near its upper bound" from this fraction of the bound on.
M_R_NEAR_BOUND = 0.9
#: "Similar mitigation": the S optimum's band S at most this far below the energy optima's best.
S_SIMILAR_TOL = 0.05


def regime_exists(regimes, A_LO, name: str, lockin_A_LO_min: float) -> str:
    """reproduced: the regime occurs at a scanned U inside the lock-in band;
    partly: only outside it; not reproduced: nowhere; undetermined: no U scanned, or
    found only where A_LO is NaN (inside or outside unknown)."""
    regimes, A_LO = np.asarray(regimes), np.asarray(A_LO, float)
    hit = regimes == name
    if (hit & (A_LO >= lockin_A_LO_min)).any():
        return REPRODUCED
    if not len(hit) or (hit & np.isnan(A_LO)).any():
        return UNDETERMINED
    return PARTLY if hit.any() else NOT


def monotone(x, y, increasing: bool) -> str:
    """reproduced: y strictly monotone in x the stated way; partly: the end
    points are ordered that way but not every step; not reproduced otherwise;
    undetermined with fewer than two points or any NaN (a point without evidence could
    sit anywhere)."""
    order = np.argsort(np.asarray(x, float))
    y = np.asarray(y, float)[order]
    if len(y) < 2 or np.isnan(y).any():
        return UNDETERMINED
    d = np.diff(y) if increasing else -np.diff(y)
    if len(d) and (d > 0).all():
        return REPRODUCED
    return PARTLY if len(d) and (y[-1] - y[0]) * (1 if increasing else -1) > 0 else NOT


def larger_effect(range_a: float, range_b: float) -> str:
    """reproduced: the first parameter's effect (range of S) exceeds the second's;
    undetermined if either range is NaN (see :func:`value_range`)."""
    if np.isnan(range_a) or np.isnan(range_b):
        return UNDETERMINED
    return REPRODUCED if range_a > range_b else NOT


def value_range(values) -> float:
    """max - min of ``values``; NaN with fewer than two values or any NaN (no effect measured)."""
    v = np.asarray(values, float)
    return float(np.ptp(v)) if len(v) >= 2 and not np.isnan(v).any() else float("nan")


def similar_with_less_mass(m_r_S: float, S_S: float, m_r_others, S_others,
                           tol: float = S_SIMILAR_TOL) -> str:
    """reproduced: the S optimum has less mass than every energy optimum and an S
    within ``tol`` of the best of them; partly: one of the two; not: neither."""
    m_r_others, S_others = np.asarray(m_r_others, float), np.asarray(S_others, float)
    if not len(m_r_others):
        return UNDETERMINED
    known = [not np.isnan([m_r_S, *m_r_others]).any(), not np.isnan([S_S, *S_others]).any()]
    less = known[0] and m_r_S < m_r_others.min()
    similar = known[1] and S_S >= S_others.max() - tol
    return count_rule(int(less) + int(similar), 2, known.count(False))


def band_mean(df: pd.DataFrame, column: str, lockin_A_LO_min: float) -> float:
    """Mean of ``column`` over the curve's lock-in band (NaN if it has none)."""
    band = (df.A_LO >= lockin_A_LO_min) & ~df.blew_up
    return float(df.loc[band, column].mean()) if band.any() else float("nan")


def lockin_onset(df: pd.DataFrame, lockin_A_LO_min: float) -> float:
    """The lowest U [m/s] of the curve's lock-in band."""
    band = df.A_LO >= lockin_A_LO_min
    return float(df.U[band].min()) if band.any() else float("nan")


def peak_share(series: pd.DataFrame, tau_permanent: float) -> float:
    """Largest instantaneous NES energy share ``nes_share`` [%] of a time series
    (columns tau, nes_share) over the permanent regime tau >= tau_permanent."""
    perm = series.nes_share[series.tau >= tau_permanent]
    return float(perm.max()) if len(perm) else float("nan")


def share_near_full(peaks, level: float = 90.0) -> str:
    """reproduced: every optimum's peak NES share reaches ``level`` [%]; partly: some do."""
    peaks = np.asarray(peaks, float)
    return count_rule(*count_finite(peaks >= level, peaks))


def chaos_persists(exponents, threshold: float) -> str:
    """Finite-time Lyapunov exponents [1/tau] of consecutive windows: reproduced
    if every one is above ``threshold`` (the chaos persists); partly if the first
    is but a later one is not (a chaotic transient); not reproduced otherwise;
    undetermined with no window or a NaN exponent."""
    lam = np.asarray(exponents, float)
    if not len(lam) or np.isnan(lam).any():
        return UNDETERMINED
    if len(lam) and (lam > threshold).all():
        return REPRODUCED
    return PARTLY if len(lam) and lam[0] > threshold else NOT


def _monotone_rule(what: str, of: str, increasing: bool) -> str:
    """The rule text of :func:`monotone` for ``what`` against ``of``."""
    return (f"reproduced if the {what} {'rises' if increasing else 'falls'} strictly with {of}; "
            "partly if only end to end")


def _row(claim, where, evidence, rule, verdict, reference=""):
    """One claim; ``reference``: its verdict under the converged integrator, where known."""
    return {"claim": claim, "where": where, "evidence": evidence, "rule": rule, "verdict": verdict,
            "reference_verdict": reference}


def _confirmation(r: dict, name: str, A_LO_of: dict, th: float,
                  dt_fine: float | None) -> tuple[str, str]:
    """(evidence text, verdict) of a regime example under the reference integrator, from
    its metadata (``checked_at``, ``confirmed_at``, ``U_confirmed``; empty if absent);
    ``dt_fine``: the step of the RK4 run that judges chaos (``review.accuracy.dt_fine``)."""
    if "confirmed_at" not in r:
        return "", ""
    ok = [u for u in r["confirmed_at"] if A_LO_of.get(round(u, 9), 0.0) >= th]
    fine = f"dtau = {dt_fine:g}" if dt_fine is not None else "the accuracy check's finer step"
    text = (f"; the reference (DOP853; chaos by RK4 at {fine}) confirms it at {len(r['confirmed_at'])} "
            f"of {len(r.get('checked_at', []))} checked U ({len(ok)} inside lock-in), the figure's "
            f"U {r['U']:g} m/s " + ("confirmed" if r.get("U_confirmed") else "not confirmed"
                                    + (f" (nearest confirmed {r['nearest_confirmed_U']:.4g} m/s)"
                                       if r.get("nearest_confirmed_U") is not None else "")))
    verdict = REPRODUCED if ok else (PARTLY if r["confirmed_at"] else NOT)
    if not r.get("checked_at"):
        verdict = UNDETERMINED
    return text, verdict


def claims_table(regimes: list[dict], fig07: list[pd.DataFrame], fig08: list[pd.DataFrame],
                 optima: pd.DataFrame, bounds: dict, lockin_A_LO_min: float = 0.05, *,
                 fig09: dict | None = None, tau_permanent: float = 1000.0, share_level: float = 90.0,
                 lyapunov: pd.DataFrame | None = None, lyapunov_min: float = 0.01,
                 chaos_case: str = "fig06", chaos_from: float = 2000.0,
                 accuracy_optima: pd.DataFrame | None = None,
                 dt_fine: float | None = None) -> pd.DataFrame:
    """All claims with evidence and verdict.

    ``regimes``: the regime examples' metadata (expected, m_r, r_r, zeta_theta,
    scan_U, scan_regime, scan_A_LO); ``fig07``/``fig08``: the curves' tables;
    ``optima``: the PSO optima table; ``bounds``: the PSO bounds.

    Optional rows: ``fig09``, criterion -> the band optimum's time series at
    Omega = 1 (columns tau, nes_share [%]), gives "the NES share comes close to
    100 %" (peak share over tau >= ``tau_permanent`` against ``share_level`` [%];
    its evidence also gives each of those optima's ``dissipated_share`` from ``optima``);
    ``lyapunov``, the table of :func:`vivnes.numerics.lyapunov.review_table`, gives
    whether ``chaos_case``'s chaos persists beyond tau ``chaos_from`` (kernel
    exponents by window against ``lyapunov_min`` [1/tau]); ``accuracy_optima``, the table of
    :func:`vivnes.analysis.survival.optima_survival`, gives whether the band optima's S holds under
    the converged integrator.  Column ``reference_verdict``: a claim's verdict under the
    converged integrator where this run knows it (regime examples re-checked by DOP853, chaos
    judged by RK4 at the step ``dt_fine``, ``review.accuracy.dt_fine``, which the evidence names).
    """
    th = lockin_A_LO_min
    rows = [*_regime_rows(regimes, th, dt_fine), *_trend_rows(fig07, fig08, th),
            *_optima_rows(optima, bounds)]
    if fig09:
        rows.append(_share_row(fig09, optima, tau_permanent, share_level))
    if lyapunov is not None:
        rows.append(_chaos_row(lyapunov, chaos_case, chaos_from, lyapunov_min))
    if accuracy_optima is not None:
        rows.append(_survival_row(accuracy_optima))
    return pd.DataFrame(rows)


def _regime_rows(regimes: list[dict], th: float, dt_fine: float | None) -> list[dict]:
    """Claims 1a-e: each regime example's regime exists inside the lock-in band."""
    rows = []
    for r in regimes:
        name = r["expected"]
        U, reg, A_LO = (np.asarray(r[k]) for k in ("scan_U", "scan_regime", "scan_A_LO"))
        inside = U[(reg == name) & (A_LO >= th)]
        ev = (f"m_r={r['m_r']:g}, r_r={r['r_r']:g}, zeta_theta={r['zeta_theta']:g}: {name} at "
              f"{int((reg == name).sum())} of {len(U)} scanned U, {len(inside)} inside lock-in"
              + (f" (U {inside.min():.3g}-{inside.max():.3g} m/s)" if len(inside) else ""))
        more, ref_verdict = _confirmation(r, name, dict(zip(np.round(U.astype(float), 9), A_LO)), th,
                                          dt_fine)
        rows.append(_row(f"the {name} regime exists", "Sec. 4.1, Figs 2-6", ev + more,
                         "reproduced if found at a U inside the lock-in band; partly if only "
                         "outside; else not reproduced (reference: the same rule on the U it confirms)",
                         regime_exists(reg, A_LO, name, th), ref_verdict))
    return rows


def _trend_rows(fig07: list[pd.DataFrame], fig08: list[pd.DataFrame], th: float) -> list[dict]:
    """Claims 2-3: the trends over r_r (Fig 7) and m_r (Fig 8) of the lock-in-band means."""
    rr = [(float(d.r_r.iloc[0]), band_mean(d, "A", th), band_mean(d, "S", th)) for d in fig07]
    mr = [(float(d.m_r.iloc[0]), band_mean(d, "A", th), band_mean(d, "S", th), lockin_onset(d, th))
          for d in fig08]
    d_rr = value_range([x[2] for x in rr])
    d_mr = value_range([x[2] for x in mr])
    return [
        _row("smaller r_r mitigates more", "Sec. 4.2, Fig 7",
             "lock-in-band mean A by r_r: " + ", ".join(f"{x:g}: {a:.3f}" for x, a, _ in rr),
             _monotone_rule("mean A", "r_r", increasing=True),
             monotone([x[0] for x in rr], [x[1] for x in rr], increasing=True)),
        _row("r_r matters more than m_r", "Sec. 4.2, Figs 7-8",
             f"range of lock-in-band mean S: over the r_r set {d_rr:.3f}, over the m_r set "
             f"{d_mr:.3f}", "reproduced if the r_r range exceeds the m_r range",
             larger_effect(d_rr, d_mr)),
        _row("larger m_r lowers the amplitude", "Sec. 4.2, Fig 8",
             "lock-in-band mean A by m_r: " + ", ".join(f"{x[0]:g}: {x[1]:.3f}" for x in mr),
             _monotone_rule("mean A", "m_r", increasing=False),
             monotone([x[0] for x in mr], [x[1] for x in mr], increasing=False)),
        _row("larger m_r moves the curves to lower U", "Sec. 4.2, Fig 8",
             "lock-in onset U [m/s] by m_r: " + ", ".join(f"{x[0]:g}: {x[3]:.3f}" for x in mr),
             _monotone_rule("onset", "m_r", increasing=False),
             monotone([x[0] for x in mr], [x[3] for x in mr], increasing=False)),
    ]


def _optima_rows(optima: pd.DataFrame, bounds: dict) -> list[dict]:
    """Claim 4, under each reading of "at resonance": the optima's regime, r_r and m_r."""
    lo_r, hi_m = bounds["r_r"][0], bounds["m_r"][1]
    rows = []
    for flow, opt in optima.groupby("flow", sort=False):
        opt = opt.set_index("criterion")
        desc = "; ".join(f"{c}: m_r={o.m_r:.3g}, r_r={o.r_r:.3g}, S={o.S:.3f}, {o.regime}"
                         for c, o in opt.iterrows())
        tag = f" ({flow} reading)"
        rows.append(_row(f"all three optima are {OPTIMA_REGIME}" + tag, "Sec. 4.3, Fig 9", desc,
                         f"reproduced if all three are {OPTIMA_REGIME} at Omega = 1; partly if some",
                         count_rule(*count_finite(opt.regime == OPTIMA_REGIME, opt.regime))))
        rows.append(_row(f"all optima sit at r_r = {lo_r:g}" + tag, "Sec. 4.3", desc,
                         f"reproduced if every optimum's r_r is within {100 * R_R_AT_BOUND_REL:g}% of the "
                         "lower bound; partly if some",
                         count_rule(*count_finite(opt.r_r <= lo_r * (1 + R_R_AT_BOUND_REL), opt.r_r))))
        energy = opt.loc[[c for c in ("total_energy", "nes_share") if c in opt.index]]
        rows.append(_row(f"energy criteria put m_r near its upper bound {hi_m:g}" + tag, "Sec. 4.3, Fig 10",
                         desc, f"reproduced if both energy optima have m_r >= {M_R_NEAR_BOUND:g} x the "
                         "bound; partly if one",
                         count_rule(*count_finite(energy.m_r >= M_R_NEAR_BOUND * hi_m, energy.m_r))))
        if "S" in opt.index and len(energy):
            rows.append(_row("S gives similar mitigation with less mass" + tag, "Sec. 4.3, Fig 10", desc,
                             "reproduced if the S optimum has less m_r than both energy optima and an S "
                             f"within {S_SIMILAR_TOL:g} of theirs; partly if one of the two",
                             similar_with_less_mass(opt.loc["S", "m_r"], opt.loc["S", "S"],
                                                    energy.m_r, energy.S, tol=S_SIMILAR_TOL)))
    return rows


def _share_row(fig09: dict, optima: pd.DataFrame, tau_permanent: float, share_level: float) -> dict:
    """The band optima's NES energy share comes close to 100 % (Fig 9)."""
    peaks = {c: peak_share(df, tau_permanent) for c, df in fig09.items()}
    dissipated = optima[optima.flow == "band"].set_index("criterion").dissipated_share
    return _row("the NES energy share comes close to 100 % (band optima)", "Sec. 4.3, Fig 9",
                f"largest instantaneous NES share over tau >= {tau_permanent:g}: "
                + ", ".join(f"{c}: {v:.1f} %" for c, v in peaks.items())
                + "; energy the NES dissipates there at Omega = 1, in % of the fluid force's "
                "work on the cylinder: "
                + ", ".join(f"{c}: {share_text(dissipated[c])}" for c in peaks),
                f"reproduced if every optimum reaches {share_level:g} %; partly if some",
                share_near_full(list(peaks.values()), share_level))


def _chaos_row(lyapunov: pd.DataFrame, chaos_case: str, chaos_from: float, lyapunov_min: float) -> dict:
    """The chaos of ``chaos_case`` persists beyond tau ``chaos_from`` (kernel exponents by window)."""
    sub = lyapunov[(lyapunov.kind == "window") & (lyapunov.method == "kernel")
                   & (lyapunov.case == chaos_case) & (lyapunov.tau_start >= chaos_from)]
    sub = sub.sort_values("tau_start")
    ens = lyapunov[(lyapunov.kind == "ensemble") & (lyapunov.method == "kernel")
                   & lyapunov.case.str.startswith(chaos_case + "~")]
    ev = (f"{chaos_case}, largest Lyapunov exponent [1/tau] by window: "
          + ", ".join(f"{a:g}-{b:g}: {v:.3g}"
                      for a, b, v in zip(sub.tau_start, sub.tau_end, sub.lyapunov)))
    if len(ens) and len(sub):
        last = ens[ens.tau_start == ens.tau_start.max()]
        ev += (f"; nearby starts chaotic in the last window: {int((last.lyapunov > lyapunov_min).sum())} "
               f"of {len(last)}")
    return _row(f"the {chaos_case} chaos persists beyond tau {chaos_from:g}",
                "Sec. 4.1; beyond the paper (its runs end at tau_end)",
                ev if len(sub) else "no windows",
                f"reproduced if the exponent is above {lyapunov_min:g} in every window from tau "
                f"{chaos_from:g}; partly if in the first of them but not in every one (a "
                "chaotic transient); else not reproduced",
                chaos_persists(sub.lyapunov.to_numpy(), lyapunov_min))


def _survival_row(accuracy_optima: pd.DataFrame) -> dict:
    """The band optima's S holds under a converged integrator (the accuracy review's optima)."""
    band = accuracy_optima[accuracy_optima.flow == "band"]
    ev = "; ".join(f"{o.criterion}: S {o.S_rk4:.3f} (RK4) vs {o.S_dop853:.3f} (DOP853)"
                   for o in band.itertuples())
    verdict = count_rule(*count_finite(band.S_holds.fillna(False), band.S_holds))
    # reference: a difference that no flow point's outcome calls integrator-dependent
    # (multistable, a transient of the reference, chaos whose statistics agree) holds too
    free = band.n_dependent.eq(0) if "n_dependent" in band else False
    ref = count_rule(*count_finite((band.S_holds.fillna(False) | free), band.S_holds))
    return _row("the band optima's S holds under a converged integrator", "Sec. 4.3",
                ev, "reproduced if every band optimum's |S_DOP853 - S_RK4| is within "
                "review.accuracy.S_tol; partly if some (reference: also holds where no "
                "flow point is integrator-dependent, docs/model.md 7.6)", verdict, ref)
