"""The regime classifier on constructed signals and on the paper's parameter sets."""
import numpy as np
import pytest

from vivnes import Parameters
from vivnes.study.cases import run_with_baseline
from vivnes.study.metrics import summarize
from vivnes.analysis.regimes import RegimeThresholds, classify, modulation

P = Parameters(tau_end=2000.0, tau_permanent=1000.0)
TAU = np.arange(20001) * 0.1


def signal(eta, theta, lyapunov=0.0):
    theta_dot = np.gradient(theta, TAU)
    states = np.column_stack([eta, np.gradient(eta, TAU), theta, theta_dot,
                              np.zeros_like(eta), np.zeros_like(eta)])
    feats = summarize(TAU, states, P)
    feats["lyapunov"] = lyapunov
    return feats


def slow_on_off(tau, period=40.0):
    """1 during the first half of every slow period, 0 in the second."""
    return ((tau % period) < period / 2).astype(float)


CONSTRUCTED = {
    "locked": signal(0.3 * np.sin(TAU), np.pi / 2 + 0.01 * np.sin(TAU)),
    "periodic": signal(0.1 * np.sin(TAU), 0.8 * np.sin(TAU)),
    "rotation": signal(0.01 * np.sin(TAU), 0.5 * TAU + 0.05 * np.sin(TAU)),
    "SMR": signal(0.3 * (1 + 0.8 * np.sin(2 * np.pi * TAU / 40)) * np.sin(TAU),
                  np.cumsum(slow_on_off(TAU)) * 0.1),
    "chaotic": signal(0.1 * np.sin(TAU), 0.8 * np.sin(TAU), lyapunov=0.1),
}


def test_strong_modulation_is_smr_even_when_chaotic():
    smr = CONSTRUCTED["SMR"]
    assert classify(dict(smr, lyapunov=0.2))[0] == "SMR"
    # and without the modulation the same exponent means chaos
    assert classify(dict(CONSTRUCTED["periodic"], lyapunov=0.2))[0] == "chaotic"


@pytest.mark.parametrize("expected", list(CONSTRUCTED))
def test_constructed_signals(expected):
    assert classify(CONSTRUCTED[expected])[0] == expected


def test_thresholds_move_the_verdict():
    feats = CONSTRUCTED["periodic"]  # theta range 1.6 rad
    assert classify(feats, RegimeThresholds(locked_theta_range_max=2.0))[0] == "locked"
    assert classify(CONSTRUCTED["SMR"], RegimeThresholds(smr_modulation_min=0.9))[0] == "periodic"


def test_a_backward_rotation_is_a_rotation_and_a_modulated_swing_short_of_a_turn_is_not_smr():
    backward = signal(0.01 * np.sin(TAU), -0.5 * TAU + 0.05 * np.sin(TAU))
    assert classify(backward)[0] == "rotation"
    # strongly modulated, theta swinging 4 rad (less than one revolution, 2 pi): periodic
    modulated = signal(0.3 * (1 + 0.8 * np.sin(2 * np.pi * TAU / 40)) * np.sin(TAU), 2.0 * np.sin(TAU))
    assert modulation(modulated["peak_min"], modulated["peak_max"]) > 0.5
    assert classify(modulated)[0] == "periodic"


def test_modulation_definition():
    assert modulation(0.5, 0.5) == 0.0
    assert modulation(0.1, 0.3) == pytest.approx(0.5)
    assert modulation(-0.1, 0.3) == 1.0
    assert modulation(np.nan, np.nan) == 0.0


def test_classify_requires_the_lyapunov_exponent():
    feats = dict(CONSTRUCTED["periodic"], lyapunov=np.nan)
    with pytest.raises(ValueError, match="lyapunov"):
        classify(feats)


# The paper's five parameter sets (docs/model.md §6.3) at flow speeds inside the
# lock-in band where this model shows a regime (see the scan in the README).
PAPER_SETS = [
    (dict(m_r=0.1, r_r=0.5, zeta_theta=0.2, U=1.30), "locked"),     # Fig 2 set
    (dict(m_r=0.2, r_r=0.1, zeta_theta=0.2, U=1.40), "periodic"),   # Fig 3 set
    (dict(m_r=0.1, r_r=0.05, zeta_theta=0.05, U=1.64), "SMR"),      # Fig 4 set
    (dict(m_r=0.1, r_r=0.05, zeta_theta=0.05, U=1.50), "chaotic"),  # Fig 4 set, mid lock-in
    (dict(m_r=0.5, r_r=0.05, zeta_theta=0.0, U=1.14), "rotation"),  # Fig 5 set
    (dict(m_r=0.1, r_r=0.1, zeta_theta=0.0, U=1.50), "chaotic"),    # Fig 6 set
]


def test_paper_parameter_sets():
    cr = run_with_baseline([Parameters(**kw) for kw, _ in PAPER_SETS])
    assert list(cr.regime) == [name for _, name in PAPER_SETS]
    # chaotic rows have a clearly positive exponent, locked/periodic/rotation a near-zero one
    for lyap, (_, name) in zip(cr.nes.lyapunov, PAPER_SETS):
        if name == "chaotic":
            assert lyap > 0.05
        elif name != "SMR":
            assert lyap < 0.01
