"""The accuracy sample (lock-in band, PSO optima) and the band S under each integrator."""
import numpy as np
import pandas as pd
import pytest

from vivnes import Parameters
from vivnes.study.accuracy import (compare, compare_optima, confirmed_at_U, confirmed_speeds, lockin_sample,
                             optimum_points, reference_regimes)
from vivnes.study.objective import Flow
from vivnes.model.params import U_at_Omega
from vivnes.present.reports import accuracy_markdown
from vivnes.analysis.survival import INTEGRATORS, band_suppression, optima_survival


def synthetic_curve(n=41, start="fixed"):
    U = np.linspace(0.9, 2.0, n)
    A_LO = np.where((U > 1.25) & (U < 1.7), 0.3, 0.01)  # lock-in on 1.25 < U < 1.7
    return pd.DataFrame({"start": start, "m_r": 0.3, "r_r": 0.1, "zeta_theta": 0.1, "U": U,
                         "A": 0.02, "A_LO": A_LO, "blew_up": False, "lo_blew_up": False})


def test_lockin_sample_lies_in_the_band_and_spreads_over_it():
    curve = synthetic_curve()
    band = curve.U[curve.A_LO >= 0.05]
    rows = lockin_sample(curve, 0.05, in_lockin=8, over_grid=0)
    assert len(rows) == 8 and rows.in_lockin.all()
    assert rows.U.between(band.min(), band.max()).all()
    assert rows.U.min() == band.min() and rows.U.max() == band.max()  # both ends of the band
    gaps = np.diff(rows.U.to_numpy())
    assert gaps.max() <= 2 * gaps.min() + 1e-12  # evenly spread, not bunched
    both = lockin_sample(curve, 0.05, in_lockin=8, over_grid=4)
    assert both.in_lockin.sum() >= 8 and {0.9, 2.0} <= set(np.round(both.U, 12))
    assert both.U.is_monotonic_increasing and both.U.is_unique


def test_lockin_sample_small_band_blow_ups_and_continuation():
    curve = synthetic_curve(n=11)  # 4 points in the band
    assert lockin_sample(curve, 0.05, 8, 0).in_lockin.sum() == (curve.A_LO >= 0.05).sum()
    curve.loc[curve.A_LO >= 0.05, "blew_up"] = [True, False, False, False]
    rows = lockin_sample(curve, 0.05, 8, 0)
    assert len(rows) == 3 and not rows.blew_up.any()
    both = pd.concat([synthetic_curve(start="up"), synthetic_curve(start="down")])
    assert lockin_sample(both, 0.05, 8, 4).U.is_unique
    assert len(lockin_sample(synthetic_curve().assign(A_LO=0.0), 0.05, 8, 4)) == 4  # no band


def test_band_suppression_is_the_formula():
    A, A_LO = np.array([0.01, 0.02, 0.03]), np.array([0.2, 0.3, 0.4])
    assert band_suppression(A, A_LO) == pytest.approx(1 - 0.02 / 0.3)
    assert band_suppression(A, A_LO) != pytest.approx(np.mean(1 - A / A_LO))  # not a mean of S


def synthetic_points():
    rows = []
    for crit, shift in (("S", 0.0), ("nes_share", 0.05)):
        for k, (a, lo) in enumerate(((0.01, 0.2), (0.02, 0.3), (0.03, 0.4))):
            rows.append({"criterion": crit, "flow": "band", "point": k, "S_table": 0.9, "m_r": 0.2,
                         "r_r": 0.05, "integrator_dependent": k == 0 and crit == "nes_share",
                         "A_rk4": a, "A_rk4_fine": a, "A_dop853": a + shift,
                         "A_LO_rk4": lo, "A_LO_rk4_fine": lo, "A_LO_dop853": lo})
    return pd.DataFrame(rows)


def test_optima_survival_on_synthetic_amplitudes():
    s = optima_survival(synthetic_points(), S_tol=0.02)
    assert list(s.criterion) == ["S", "nes_share"] and (s.n_flow == 3).all()
    assert s.S_rk4.iloc[0] == pytest.approx(1 - 0.02 / 0.3)
    assert s.S_dop853.iloc[1] == pytest.approx(1 - 0.07 / 0.3)
    assert s.dS_rk4.iloc[1] == pytest.approx(0.05 / 0.3)
    assert s.S_holds.tolist() == [True, False] and s.n_dependent.tolist() == [0, 1]
    md = accuracy_markdown(synthetic_points().assign(source="x", U=1.0, dA_rk4=0.0),
                           {"dt_fine": 0.025, "rtol": 1e-10, "atol": 1e-12, "rel_tol": 0.01,
                            "S_tol": 0.02, "points_per_curve": 4, "points_in_lockin": 8}, s, 0.05)
    assert "## Do the optima survive a converged integrator?" in md
    assert "1 of 2 optima hold their band S" in md
    assert "RK4 S > nes_share; DOP853 S > nes_share (the same order)" in md


def test_the_lockin_summary_gives_each_step_its_own_median():
    t = synthetic_points().assign(source="x", U=1.0, dA_rk4=0.004, dA_rk4_fine=0.0003, in_lockin=True)
    md = accuracy_markdown(t, {"dt_fine": 0.025, "rtol": 1e-10, "atol": 1e-12, "rel_tol": 0.01,
                               "points_per_curve": 4, "points_in_lockin": 8})
    assert ("Inside the curves' lock-in bands: 1 of 6 points depend on the integrator; median dA_rk4 "
            "over the others: 4.00e-03, dA_rk4_fine: 3.00e-04.") in md


def test_optimum_points_are_the_swarms_flow_points():
    base = Parameters()
    optima = pd.DataFrame({"criterion": ["S", "S"], "flow": ["band", "omega1"], "m_r": [0.2, 0.1],
                           "r_r": [0.05, 0.5], "S": [0.9, 0.95]})
    flows = {"band": Flow("band", 0.85, 1.3, 4), "omega1": Flow("omega1")}
    pts = optimum_points(optima, base, 0.1, flows)
    assert len(pts) == 4 + 1 and (pts.zeta_theta == 0.1).all()
    band = pts[pts.flow == "band"]
    np.testing.assert_allclose(band.U, [U_at_Omega(o, base, m_r=0.2) for o in np.linspace(0.85, 1.3, 4)])
    assert pts[pts.flow == "omega1"].U.item() == pytest.approx(U_at_Omega(1.0, base, m_r=0.1))


def short(**kw):
    return Parameters(tau_end=300.0, tau_permanent=150.0, **kw)


def test_fine_rk4_is_closer_to_the_reference_on_a_periodic_point():
    t = compare([Parameters(m_r=0.2, r_r=0.1, zeta_theta=0.2, U=1.4)]).iloc[0]  # the Fig 3 example
    assert t.lyapunov < 0.01
    assert t.dA_rk4_fine < t.dA_rk4 and t.dmax_rk4_fine < t.dmax_rk4


def test_compare_optima_baselines_and_band_S():
    base = short()
    pts = optimum_points(pd.DataFrame({"criterion": ["S"], "flow": ["band"], "m_r": [0.2],
                                       "r_r": [0.05], "S": [0.9]}),
                         base, 0.1, {"band": Flow("band", 0.95, 1.1, 2)})
    t = compare_optima(pts, base)
    assert len(t) == 2 and list(t.point) == [0, 1]
    for name in INTEGRATORS:
        assert (t[f"A_LO_{name}"] > t[f"A_{name}"]).all()  # the NES suppresses in lock-in
    assert (t.dA_LO_rk4_fine < t.dA_LO_rk4).all()  # the locked baseline is periodic: converges
    s = optima_survival(t, 0.02).iloc[0]
    assert s.S_dop853 == pytest.approx(1 - t.A_dop853.mean() / t.A_LO_dop853.mean())


def test_confirmed_speeds_keep_only_where_both_agree():
    ref = pd.DataFrame({"U": [1.2, 1.3, 1.4], "regime_ref": ["SMR", "periodic", "SMR"]})
    assert confirmed_speeds([1.4, 1.3, 1.2], ref, "SMR") == [1.2, 1.4]
    assert confirmed_speeds([1.3], ref, "SMR") == []
    assert confirmed_speeds([1.2 + 1e-15], ref, "SMR") == [1.2 + 1e-15]  # the scan's rounding of U


def test_confirmed_at_U_needs_both_integrators_and_the_scan_point_at_U():
    scan = [1.2, 1.3, 1.4]
    assert confirmed_at_U(1.3, "SMR", "SMR", "SMR", scan, [1.2, 1.3 + 1e-12])
    assert not confirmed_at_U(1.3, "SMR", "SMR", "periodic", scan, [1.3])  # the reference disagrees
    assert not confirmed_at_U(1.3, "SMR", "chaotic", "SMR", scan, [1.3])  # RK4 disagrees
    # the scan point at U (the same U up to rounding) was not confirmed: not robust
    assert not confirmed_at_U(1.3, "SMR", "SMR", "SMR", scan, [1.2, 1.4])
    # U off the scan grid: the two integrators at U decide alone
    assert confirmed_at_U(1.35, "SMR", "SMR", "SMR", scan, [])


def test_reference_regimes_of_the_locked_and_periodic_examples():
    from vivnes.analysis.regimes import RegimeThresholds

    t = reference_regimes([Parameters(m_r=0.1, r_r=0.5, zeta_theta=0.2, U=1.3),   # Fig 2
                           Parameters(m_r=0.2, r_r=0.1, zeta_theta=0.2, U=1.4)],  # Fig 3
                          RegimeThresholds())
    assert t.regime_ref.tolist() == ["locked", "periodic"]
    assert (t.lyapunov_fine.abs() < 0.01).all() and (t.A_dop853 > 0).all()
