"""Verdicts need evidence (issue 38, item 6): every rule of the claims report and of the
absorber study says ``undetermined`` when it has nothing to count (n = 0) or only NaN
evidence, and a blown-up absorber row is never a winner."""
import numpy as np
import pandas as pd
import pytest

from vivnes.analysis.absorber_verdicts import (FAILS, HOLDS, PARTLY as A_PARTLY, UNDETERMINED as A_UND,
                                      count_verdict, mechanism, verdicts, winners)
from vivnes.model.absorbers import DESIGN_FIELDS, ROWS
from vivnes.analysis.absorber_verdicts import study_table
from vivnes.analysis.claims import (NOT, PARTLY, REPRODUCED, UNDETERMINED, VERDICTS, chaos_persists,
                                    claims_table, count_rule, larger_effect, monotone, regime_exists,
                                    share_near_full, similar_with_less_mass, value_range)
from vivnes.present.reports import absorbers_markdown, claims_markdown, robustness_summary
from vivnes.analysis.robustness import robustness_table

NAN = float("nan")


def test_undetermined_is_a_verdict():
    assert UNDETERMINED == "undetermined" and UNDETERMINED in VERDICTS and A_UND == UNDETERMINED


@pytest.mark.parametrize("rule, empty, all_nan", [
    (lambda a, th: regime_exists(["SMR"] * len(a), a, "SMR", th), [], [NAN, NAN]),
    (lambda a, th: monotone(np.arange(len(a)), a, increasing=True), [], [NAN, NAN, NAN]),
    (lambda a, th: share_near_full(a, th), [], [NAN, NAN]),
    (lambda a, th: chaos_persists(a, th), [], [NAN, NAN]),
    (lambda a, th: larger_effect(value_range(a), value_range([0.1, 0.2])), [], [NAN, NAN]),
    (lambda a, th: larger_effect(value_range([0.1, 0.9]), value_range(a)), [], [NAN, NAN]),
    (lambda a, th: similar_with_less_mass(0.1, 0.9, a, a) if len(a) else
     similar_with_less_mass(0.1, 0.9, [], []), [], [NAN, NAN]),
])
def test_every_claims_rule_is_undetermined_at_n_0_and_on_all_nan(rule, empty, all_nan):
    assert rule(np.array(empty, float), 0.05) == UNDETERMINED
    assert rule(np.array(all_nan, float), 0.05) == UNDETERMINED


def test_count_rule_at_n_0_and_with_unknowns_that_could_tip_it():
    assert count_rule(0, 0) == UNDETERMINED  # was "not reproduced"
    assert count_rule(0, 3, 3) == UNDETERMINED
    assert count_rule(2, 3, 1) == UNDETERMINED  # reproduced or partly
    assert count_rule(0, 3, 1) == UNDETERMINED  # not reproduced or partly
    assert count_rule(1, 3, 1) == PARTLY  # partly whatever the unknown is
    assert (count_rule(3, 3), count_rule(1, 3), count_rule(0, 3)) == (REPRODUCED, PARTLY, NOT)
    assert share_near_full([95.0, NAN]) == UNDETERMINED and share_near_full([95.0, 50.0, NAN]) == PARTLY


def _curve(value, name, A, A_LO):
    U = np.linspace(1.0, 2.0, len(A))
    return pd.DataFrame({name: value, "U": U, "A": A, "A_LO": A_LO, "S": 1 - np.array(A) / np.array(A_LO),
                         "blew_up": False, "m_r": 0.3, "r_r": 0.05})


def test_a_curve_without_a_lock_in_band_leaves_its_claims_undetermined_not_unreproduced():
    """The tiny build's "smaller r_r mitigates more ... 0.05: nan, 0.1: nan -> not reproduced"."""
    no_band = [_curve(r, "r_r", [0.01] * 3, [0.01] * 3) for r in (0.05, 0.1)]  # A_LO below 0.05
    regimes = [dict(expected="SMR", m_r=0.1, r_r=0.05, zeta_theta=0.05, scan_U=[], scan_regime=[],
                    scan_A_LO=[])]
    optima = pd.DataFrame({"criterion": ["S"], "flow": "band", "m_r": [NAN], "r_r": [NAN], "S": [NAN],
                           "regime": [None]})
    t = claims_table(regimes, no_band, no_band, optima, {"m_r": [0.01, 0.3], "r_r": [0.05, 0.5]},
                     lyapunov=pd.DataFrame(columns=["kind", "method", "case", "tau_start", "tau_end",
                                                    "lyapunov"]))
    v = dict(zip(t.claim, t.verdict))
    assert v["smaller r_r mitigates more"] == UNDETERMINED
    assert v["r_r matters more than m_r"] == UNDETERMINED
    assert v["larger m_r lowers the amplitude"] == UNDETERMINED
    assert v["larger m_r moves the curves to lower U"] == UNDETERMINED
    assert v["the SMR regime exists"] == UNDETERMINED
    assert v["all three optima are SMR (band reading)"] == UNDETERMINED
    assert v["all optima sit at r_r = 0.05 (band reading)"] == UNDETERMINED
    assert v["the fig06 chaos persists beyond tau 2000"] == UNDETERMINED
    assert set(t.verdict) == {UNDETERMINED}  # nothing in this run is evidence for any claim
    md = claims_markdown(t, 0.05)
    assert f"Totals: {len(t)} undetermined." in md and "`undetermined`: the run" in md


def test_robustness_does_not_count_a_loss_of_evidence_as_a_change():
    def c(v):
        return pd.DataFrame({"claim": ["a", "b"], "where": "w", "evidence": "e", "rule": "r", "verdict": v})
    t = robustness_table({"main": c([REPRODUCED, PARTLY]), "dt": c([UNDETERMINED, NOT])})
    assert t.changes.tolist() == ["", "dt"]
    assert "1 of the 1 verdicts evaluated in both change (1 claims are not evaluated in both" in \
        robustness_summary(t, {"dt": {"run": {"dt": 2.0}}})


# ---- the absorber study -----------------------------------------------------------------------

def _study(detunes, blown=()):
    """A made-up study table: every row at m_r 0.1 and each detune; rotational_nes best;
    the (absorber, detune) pairs in ``blown`` blew up (S NaN, as the evaluation leaves them)."""
    rows = []
    for d in detunes:
        for k, row in enumerate(ROWS):
            bad = (row, d) in blown or ("*", d) in blown
            S = NAN if bad else 0.9 - 0.1 * k
            rows.append({"absorber": row, "m_r": 0.1, "detune": d, "S": S, "S_dop853": S,
                         "S_wide": S, "dissipated_share": 50.0, "regime": "periodic", "peak_share": 10.0,
                         "wide_holds_lockin": True, **{f: NAN for f in DESIGN_FIELDS}, "A": 0.1,
                         "A_LO": 1.0, "blew_up": bad, "at_bound": "", "optimum_from": "swarm"})
    t = pd.DataFrame(rows)
    return study_table(t.drop(columns=["S_dop853"]), t[["absorber", "m_r", "detune", "S_dop853"]], 0.02)


STUDY = {"band": {"Omega_lo": 0.85, "Omega_hi": 1.3, "n": 10}, "zeta_theta": 0.1,
         "wide": {"Omega_lo": 0.5, "Omega_hi": 2.0, "n": 31}, "bounds": {"tmd": {"f": [0.5, 1.5]}},
         "figure_m_r": 0.1, "wide_fraction": 0.5}
MISTUNED = "the winner at each m_r is also the winner on a mistuned structure"


def test_count_verdict_at_n_0_and_with_unknowns():
    assert count_verdict(0, 0) == A_UND  # was "does not hold"
    assert count_verdict(0, 2, 2) == A_UND and count_verdict(1, 2, 1) == A_UND
    assert (count_verdict(2, 2), count_verdict(1, 2), count_verdict(0, 2)) == (HOLDS, A_PARTLY, FAILS)


def test_no_mistuning_leaves_the_mistuning_claim_undetermined():
    """``absorbers.detune: []`` read "does not hold" beside "changed under mistuning: none"."""
    v = verdicts(_study([0.0]), 0.02).set_index("claim")
    assert v.loc[MISTUNED, "verdict"] == A_UND
    assert "no mistuning configured" in v.loc[MISTUNED, "evidence"]


def test_a_blown_up_row_is_never_the_winner_and_the_report_counts_them():
    """``detune: [-0.999, 0.2]``: every absorber at d = -0.999 blew up, yet rotational_nes won
    with residual nan."""
    t = _study([0.0, -0.999, 0.2], blown={("*", -0.999), ("rotational_nes", 0.2)})
    w = winners(t).set_index("detune")
    assert w.loc[-0.999, "winner"] == "" and np.isnan(w.loc[-0.999, "residual"])
    assert w.loc[-0.999, "n_blew_up"] == len(ROWS)
    assert w.loc[0.2, "winner"] != "rotational_nes" and np.isfinite(w.loc[0.2, "residual"])
    v = verdicts(t, 0.02).set_index("claim").verdict
    assert v[MISTUNED] == A_UND  # d +0.2 changed its winner, d -0.999 unknown: partly or does not hold
    t1 = _study([0.0, -0.999, 0.1, 0.2], blown={("*", -0.999), ("rotational_nes", 0.2)})
    assert verdicts(t1, 0.02).set_index("claim").verdict[MISTUNED] == A_PARTLY  # d 0.1 kept it
    md = absorbers_markdown(t, verdicts(t, 0.02), winners(t), pd.DataFrame({"absorber": []}), 0.02, STUDY)
    assert f"{len(ROWS) + 1} of {len(t)} rows blew up" in md


def test_absorber_rules_on_an_all_blown_up_study_are_undetermined():
    t = _study([0.0], blown={("*", 0.0)})
    v = verdicts(t, 0.02)
    assert set(v.verdict) - {HOLDS} == {A_UND}, v[["claim", "verdict"]]
    # only "no optimum sits on a bound" may hold: at_bound is known even for a blown-up design
    assert (v.verdict == HOLDS).sum() <= 1
    assert winners(t).winner.tolist() == [""]
    assert mechanism(NAN, NAN, True) == A_UND and mechanism(NAN, 0.3, True) == A_UND
