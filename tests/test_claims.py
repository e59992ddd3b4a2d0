"""Each verdict rule of the claims report on synthetic inputs."""
import numpy as np
import pandas as pd
import pytest

from vivnes.accuracy import compare, sample_indices
from vivnes.claims import (NOT, PARTLY, REPRODUCED, band_mean, claims_table, count_rule,
                           larger_effect, lockin_onset, monotone, regime_exists,
                           similar_with_less_mass)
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


def test_larger_effect_and_counts():
    assert larger_effect(0.5, 0.2) == REPRODUCED and larger_effect(0.2, 0.5) == NOT
    assert count_rule(3, 3) == REPRODUCED and count_rule(1, 3) == PARTLY and count_rule(0, 3) == NOT


def test_similar_with_less_mass():
    assert similar_with_less_mass(0.19, 0.91, [0.29, 0.3], [0.90, 0.89]) == REPRODUCED
    assert similar_with_less_mass(0.19, 0.70, [0.29, 0.3], [0.90, 0.89]) == PARTLY
    assert similar_with_less_mass(0.30, 0.70, [0.29, 0.3], [0.90, 0.89]) == NOT


def curve(value, name, A, A_LO):
    U = np.linspace(1.0, 2.0, len(A))
    return pd.DataFrame({name: value, "U": U, "A": A, "A_LO": A_LO, "S": 1 - np.array(A) / np.array(A_LO),
                         "blew_up": False})


def test_band_helpers():
    c = curve(0.1, "r_r", [0.01, 0.1, 0.2, 0.01], [0.01, 0.3, 0.4, 0.01])
    assert band_mean(c, "A", 0.05) == pytest.approx(0.15)
    assert lockin_onset(c, 0.05) == pytest.approx(1 + 1 / 3)


def test_claims_table_verdicts_follow_the_data():
    regimes = [dict(expected="SMR", m_r=0.1, r_r=0.05, zeta_theta=0.05, scan_U=[1.0, 1.5],
                    scan_regime=["locked", "SMR"], scan_A_LO=[0.01, 0.3])]
    fig07 = [curve(r, "r_r", [0.01, a, 0.01], [0.01, 0.4, 0.01]) for r, a in ((0.05, 0.02), (0.5, 0.2))]
    fig08 = [curve(m, "m_r", [0.01, a, 0.01], [0.01, 0.4, 0.01]) for m, a in ((0.01, 0.3), (0.3, 0.02))]
    for d, m in zip(fig07, (0.3, 0.3)):
        d["m_r"] = m
    for d in fig08:
        d["r_r"] = 0.05
    optima = pd.DataFrame({"criterion": ["total_energy", "S", "nes_share"], "flow": "band",
                           "m_r": [0.29, 0.19, 0.3], "r_r": [0.05, 0.05, 0.05],
                           "S": [0.90, 0.91, 0.89], "regime": ["SMR", "SMR", "chaotic"]})
    t = claims_table(regimes, fig07, fig08, optima, {"m_r": [0.01, 0.3], "r_r": [0.05, 0.5]})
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


def test_periodic_point_agrees_across_integrators():
    t = compare([Parameters(m_r=0.2, r_r=0.1, zeta_theta=0.2, U=1.4)])
    row = t.iloc[0]
    assert row.dA_rk4 < 0.01 and row.dA_rk4_fine < 0.01 and row.dmax_rk4 < 0.01
    assert not row.integrator_dependent


def test_sample_indices():
    assert sample_indices(441, 4).tolist() == [0, 147, 293, 440]
    assert sample_indices(3, 5).tolist() == [0, 1, 2]
