"""Each verdict rule of the claims report on synthetic inputs."""
import numpy as np
import pandas as pd
import pytest

from vivnes.analysis import claims as claims_module
from vivnes.study.accuracy import compare, sample_indices
from vivnes.analysis.claims import (NOT, PARTLY, REPRODUCED, UNDETERMINED, band_mean, chaos_persists,
                                    claims_table, count_rule, larger_effect, lockin_onset, monotone,
                                    peak_share, regime_exists, share_near_full, similar_with_less_mass)
from vivnes import Parameters


def test_regime_exists():
    assert regime_exists(["locked", "SMR"], [0.01, 0.3], "SMR", 0.05) == REPRODUCED
    assert regime_exists(["SMR", "locked"], [0.01, 0.3], "SMR", 0.05) == PARTLY
    assert regime_exists(["locked", "locked"], [0.01, 0.3], "SMR", 0.05) == NOT


def test_monotone():
    assert monotone([0.1, 0.05, 0.2], [2.0, 1.0, 3.0], increasing=True) == REPRODUCED
    assert monotone([1, 2, 3], [1.0, 0.5, 3.0], increasing=True) == PARTLY
    assert monotone([1, 2, 3], [3.0, 2.0, 1.0], increasing=True) == NOT
    assert monotone([1, 2, 3], [3.0, 2.0, 1.0], increasing=False) == REPRODUCED
    assert monotone([1, 2, 3], [1.0, 1.0, 2.0], increasing=True) == PARTLY  # a flat step: not strictly


def test_larger_effect_and_counts():
    assert larger_effect(0.5, 0.2) == REPRODUCED and larger_effect(0.2, 0.5) == NOT
    assert count_rule(3, 3) == REPRODUCED and count_rule(1, 3) == PARTLY and count_rule(0, 3) == NOT


def test_similar_with_less_mass():
    assert similar_with_less_mass(0.19, 0.91, [0.29, 0.3], [0.90, 0.89]) == REPRODUCED
    assert similar_with_less_mass(0.19, 0.70, [0.29, 0.3], [0.90, 0.89]) == PARTLY
    assert similar_with_less_mass(0.30, 0.70, [0.29, 0.3], [0.90, 0.89]) == NOT
    # within tol of the worst energy optimum but not of the best: not similar
    assert similar_with_less_mass(0.19, 0.85, [0.29, 0.3], [0.95, 0.80]) == PARTLY


def curve(value, name, A, A_LO):
    U = np.linspace(1.0, 2.0, len(A))
    return pd.DataFrame({name: value, "U": U, "A": A, "A_LO": A_LO, "S": 1 - np.array(A) / np.array(A_LO),
                         "blew_up": False})


def test_band_helpers():
    c = curve(0.1, "r_r", [0.01, 0.1, 0.2, 0.01], [0.01, 0.3, 0.4, 0.01])
    assert band_mean(c, "A", 0.05) == pytest.approx(0.15)
    assert lockin_onset(c, 0.05) == pytest.approx(1 + 1 / 3)


BOUNDS = {"m_r": [0.01, 0.3], "r_r": [0.05, 0.5]}


def synthetic_runs():
    """(regimes, fig07, fig08) for :func:`claims_table`: one SMR example, two curves each."""
    regimes = [dict(expected="SMR", m_r=0.1, r_r=0.05, zeta_theta=0.05, scan_U=[1.0, 1.5],
                    scan_regime=["locked", "SMR"], scan_A_LO=[0.01, 0.3])]
    fig07 = [curve(r, "r_r", [0.01, a, 0.01], [0.01, 0.4, 0.01]) for r, a in ((0.05, 0.02), (0.5, 0.2))]
    fig08 = [curve(m, "m_r", [0.01, a, 0.01], [0.01, 0.4, 0.01]) for m, a in ((0.01, 0.3), (0.3, 0.02))]
    for d, m in zip(fig07, (0.3, 0.3)):
        d["m_r"] = m
    for d in fig08:
        d["r_r"] = 0.05
    return regimes, fig07, fig08


def test_claims_table_verdicts_follow_the_data():
    optima = pd.DataFrame({"criterion": ["total_energy", "S", "nes_share"], "flow": "band",
                           "m_r": [0.29, 0.19, 0.3], "r_r": [0.05, 0.05, 0.05],
                           "S": [0.90, 0.91, 0.89], "regime": ["SMR", "SMR", "chaotic"]})
    t = claims_table(*synthetic_runs(), optima, BOUNDS)
    v = dict(zip(t.claim, t.verdict))
    assert v["the SMR regime exists"] == REPRODUCED
    assert v["smaller r_r mitigates more"] == REPRODUCED
    assert v["larger m_r lowers the amplitude"] == REPRODUCED
    assert v["all three optima are SMR (band reading)"] == PARTLY
    assert v["all optima sit at r_r = 0.05 (band reading)"] == REPRODUCED
    assert v["S gives similar mitigation with less mass (band reading)"] == REPRODUCED
    # the r_r effect (0.45 in S) is smaller than the m_r effect (0.7): not reproduced
    assert v["r_r matters more than m_r"] == NOT
    assert set(t.verdict) <= {REPRODUCED, PARTLY, NOT}


def test_rule_text_is_formatted_from_the_constant_its_verdict_uses(monkeypatch):
    """Tightening a rule's threshold changes its verdict and its stated rule together."""
    optima = pd.DataFrame({"criterion": ["total_energy", "S", "nes_share"], "flow": "band",
                           "m_r": [0.29, 0.19, 0.3], "r_r": [0.05, 0.0504, 0.05],
                           "S": [0.90, 0.87, 0.89], "regime": ["SMR", "SMR", "SMR"]})
    claims = {"sit": "all optima sit at r_r = 0.05 (band reading)",
              "near": "energy criteria put m_r near its upper bound 0.3 (band reading)",
              "similar": "S gives similar mitigation with less mass (band reading)"}

    def rows():
        t = claims_table(*synthetic_runs(), optima, BOUNDS).set_index("claim")
        return {k: (t.loc[c, "rule"], t.loc[c, "verdict"]) for k, c in claims.items()}

    before = rows()
    assert before["sit"] == ("reproduced if every optimum's r_r is within 1% of the lower bound; "
                             "partly if some", REPRODUCED)
    assert before["near"] == ("reproduced if both energy optima have m_r >= 0.9 x the bound; "
                              "partly if one", REPRODUCED)
    assert "an S within 0.05 of theirs" in before["similar"][0] and before["similar"][1] == REPRODUCED
    monkeypatch.setattr(claims_module, "R_R_AT_BOUND_REL", 0.005)  # 0.0504 is 0.8 % above 0.05
    monkeypatch.setattr(claims_module, "M_R_NEAR_BOUND", 0.98)  # 0.29 < 0.294
    monkeypatch.setattr(claims_module, "S_SIMILAR_TOL", 0.01)  # 0.87 < 0.90 - 0.01
    after = rows()
    assert after["sit"] == ("reproduced if every optimum's r_r is within 0.5% of the lower bound; "
                            "partly if some", PARTLY)
    assert after["near"] == ("reproduced if both energy optima have m_r >= 0.98 x the bound; "
                             "partly if one", PARTLY)
    assert "an S within 0.01 of theirs" in after["similar"][0] and after["similar"][1] == PARTLY
    monkeypatch.setattr(claims_module, "OPTIMA_REGIME", "chaotic")
    t = claims_table(*synthetic_runs(), optima, BOUNDS).set_index("claim")
    row = t.loc["all three optima are chaotic (band reading)"]
    assert row.rule.startswith("reproduced if all three are chaotic at Omega = 1") and row.verdict == NOT


def test_monotone_rule_text_names_its_direction():
    t = claims_table(*synthetic_runs(), pd.DataFrame(columns=["criterion", "flow"]), BOUNDS)
    rule = dict(zip(t.claim, t.rule))
    assert rule["smaller r_r mitigates more"] == ("reproduced if the mean A rises strictly with r_r; "
                                                  "partly if only end to end")
    assert rule["larger m_r lowers the amplitude"].startswith("reproduced if the mean A falls strictly")
    assert rule["larger m_r moves the curves to lower U"].startswith("reproduced if the onset falls")


def test_peak_share_is_over_the_permanent_regime_only():
    s = pd.DataFrame({"tau": [0.0, 500.0, 1000.0, 1500.0], "nes_share": [99.0, 98.0, 60.0, 91.0]})
    assert peak_share(s, 1000.0) == 91.0
    assert share_near_full([95.0, 91.0, 90.0]) == REPRODUCED
    assert share_near_full([95.0, 50.0, 30.0]) == PARTLY
    assert share_near_full([60.0, 50.0]) == NOT


def test_chaos_persists():
    assert chaos_persists([0.2, 0.25, 0.3], 0.01) == REPRODUCED
    assert chaos_persists([0.2, 0.0, 0.0], 0.01) == PARTLY  # a chaotic transient
    assert chaos_persists([0.001, 0.2], 0.01) == NOT
    assert chaos_persists([], 0.01) == UNDETERMINED  # no window: no evidence


def lyapunov_table(fig06_by_window, ensemble_last):
    rows = []
    for i, v in enumerate(fig06_by_window):
        rows.append(("window", "fig06", "kernel", 1000.0 * (i + 1), 1000.0 * (i + 2), v))
    n = len(fig06_by_window)
    for k, v in enumerate(ensemble_last):
        rows.append(("ensemble", f"fig06~{k + 1}", "kernel", 1000.0 * n, 1000.0 * (n + 1), v))
    return pd.DataFrame(rows, columns=["kind", "case", "method", "tau_start", "tau_end", "lyapunov"])


def test_optional_rows_fig09_share_and_lasting_chaos():
    regimes = [dict(expected="chaotic", m_r=0.1, r_r=0.1, zeta_theta=0.0, scan_U=[1.5],
                    scan_regime=["chaotic"], scan_A_LO=[0.3])]
    fig07 = [curve(r, "r_r", [0.01, a, 0.01], [0.01, 0.4, 0.01]) for r, a in ((0.05, 0.02), (0.5, 0.2))]
    fig08 = [curve(m, "m_r", [0.01, a, 0.01], [0.01, 0.4, 0.01]) for m, a in ((0.01, 0.3), (0.3, 0.02))]
    optima = pd.DataFrame({"criterion": ["total_energy", "S"], "flow": "band", "m_r": [0.3, 0.2],
                           "r_r": [0.05, 0.05], "S": [0.85, 0.9], "regime": ["SMR", "SMR"],
                           "dissipated_share": [12.5, 33.0]})
    args = (regimes, fig07, fig08, optima, {"m_r": [0.01, 0.3], "r_r": [0.05, 0.5]})
    base = claims_table(*args)
    tau = np.arange(0.0, 2000.1, 500.0)
    fig09 = {"total_energy": pd.DataFrame({"tau": tau, "nes_share": [100, 0, 95, 80, 70.0]}),
             "S": pd.DataFrame({"tau": tau, "nes_share": [100, 0, 40, 80, 70.0]})}
    lyap = lyapunov_table([0.26, 0.27, 0.24, 0.003, 0.0], [0.2, 0.0, 0.001])
    t = claims_table(*args, fig09=fig09, tau_permanent=1000.0, lyapunov=lyap)
    assert len(t) == len(base) + 2  # existing callers get the same rows
    v = dict(zip(t.claim, t.verdict))
    ev = dict(zip(t.claim, t.evidence))
    share = "the NES energy share comes close to 100 % (band optima)"
    assert v[share] == PARTLY and "total_energy: 95.0 %" in ev[share] and "S: 80.0 %" in ev[share]
    dissipated = ev[share].split("; ")[1]  # each optimum's dissipated share, from the optima table
    assert "fluid force's work" in dissipated and "total_energy: 12.5 %, S: 33.0 %" in dissipated
    chaos = "the fig06 chaos persists beyond tau 2000"
    assert v[chaos] == PARTLY  # chaotic from 2000 to 4000, then periodic: a transient
    assert "2000-3000: 0.27" in ev[chaos] and "1 of 3" in ev[chaos]
    lasting = lyapunov_table([0.26, 0.27, 0.24, 0.3], [])
    t = claims_table(*args, lyapunov=lasting)
    assert dict(zip(t.claim, t.verdict))[chaos] == REPRODUCED


def test_periodic_point_agrees_across_integrators():
    t = compare([Parameters(m_r=0.2, r_r=0.1, zeta_theta=0.2, U=1.4)])
    row = t.iloc[0]
    assert row.dA_rk4 < 0.01 and row.dA_rk4_fine < 0.01 and row.dmax_rk4 < 0.01
    assert not row.integrator_dependent


def test_sample_indices():
    assert sample_indices(441, 4).tolist() == [0, 147, 293, 440]
    assert sample_indices(3, 5).tolist() == [0, 1, 2]


def test_reference_verdicts_from_the_confirmed_regimes_and_the_optima_survival():
    base = dict(expected="SMR", m_r=0.1, r_r=0.05, zeta_theta=0.05, U=1.5, scan_U=[1.0, 1.5, 1.6],
                scan_regime=["SMR", "SMR", "locked"], scan_A_LO=[0.01, 0.3, 0.3])
    outside = dict(base, checked_at=[1.0, 1.5], confirmed_at=[1.0], U_confirmed=False,
                   nearest_confirmed_U=1.0)
    inside = dict(base, checked_at=[1.0, 1.5], confirmed_at=[1.5], U_confirmed=True,
                  nearest_confirmed_U=1.5)
    fig = [curve(r, "r_r", [0.01, 0.1, 0.01], [0.01, 0.4, 0.01]).assign(m_r=0.3) for r in (0.05, 0.5)]
    optima = pd.DataFrame({"criterion": ["S"], "flow": "band", "m_r": [0.2], "r_r": [0.05], "S": [0.9],
                           "regime": ["SMR"]})
    survival = pd.DataFrame({"criterion": ["S", "total_energy"], "flow": "band", "S_rk4": [0.91, 0.89],
                             "S_dop853": [0.915, 0.80], "S_holds": [True, False]})
    bounds = {"m_r": [0.01, 0.3], "r_r": [0.05, 0.5]}
    for meta, expected in ((outside, PARTLY), (inside, REPRODUCED)):
        t = claims_table([meta], fig, fig, optima, bounds, accuracy_optima=survival).set_index("claim")
        row = t.loc["the SMR regime exists"]
        assert row.verdict == REPRODUCED and row.reference_verdict == expected
        assert ("not confirmed (nearest confirmed 1 m/s)" in row.evidence) == (meta is outside)
        assert t.loc["the band optima's S holds under a converged integrator", "verdict"] == PARTLY
    plain = claims_table([base], fig, fig, optima, bounds).set_index("claim")
    assert plain.loc["the SMR regime exists", "reference_verdict"] == ""
    # the evidence names the step that judged chaos, as configured (it once said dtau/4 always)
    for dt_fine in (0.05, 0.00625):
        t = claims_table([inside], fig, fig, optima, bounds, dt_fine=dt_fine).set_index("claim")
        assert f"chaos by RK4 at dtau = {dt_fine:g})" in t.loc["the SMR regime exists", "evidence"]


def test_band_S_reference_verdict_counts_differences_that_are_not_integrator_dependent():
    """An optimum whose S differs only at flow points classed multistable, a transient of the
    reference, or chaos whose statistics agree (n_dependent 0) holds under the reference."""
    base = dict(expected="SMR", m_r=0.1, r_r=0.05, zeta_theta=0.05, U=1.0, scan_U=[0.9, 1.0, 1.5],
                scan_regime=["SMR", "SMR", "locked"], scan_A_LO=[0.01, 0.3, 0.3])
    fig = [curve(r, "r_r", [0.01, 0.1, 0.01], [0.01, 0.4, 0.01]).assign(m_r=0.3) for r in (0.05, 0.5)]
    optima = pd.DataFrame({"criterion": ["S"], "flow": "band", "m_r": [0.2], "r_r": [0.05], "S": [0.9],
                           "regime": ["SMR"]})
    bounds = {"m_r": [0.01, 0.3], "r_r": [0.05, 0.5]}
    claim = "the band optima's S holds under a converged integrator"
    for n_dependent, expected in (([0, 0], REPRODUCED), ([0, 2], PARTLY)):
        survival = pd.DataFrame({"criterion": ["S", "total_energy"], "flow": "band", "S_rk4": [0.91, 0.89],
                                 "S_dop853": [0.915, 0.80], "S_holds": [True, False],
                                 "n_dependent": n_dependent})
        t = claims_table([base], fig, fig, optima, bounds, accuracy_optima=survival)
        row = t.set_index("claim").loc[claim]
        assert row.verdict == PARTLY and row.reference_verdict == expected
