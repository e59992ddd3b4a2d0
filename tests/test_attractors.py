"""Integrator error, coexisting attractors, long transients and chaos told apart
(vivnes.study.attractors), on constructed cases and on the real point m_r 0.1, U 1.5425 m/s."""
from types import SimpleNamespace

from pathlib import Path

import numpy as np
import pytest
import yaml

from vivnes import Parameters

from vivnes.config import settings
from vivnes.study.accuracy import compare
from vivnes.study.attractors import (AGREE, CHAOTIC_AGREE, CHAOTIC_DISAGREE, DEPENDENT, ERROR, MULTISTABLE,
                               NOT_SETTLED, TRANSIENT_REF, TRANSIENT_RK4, crosscheck, outcome,
                               perturbed_states)

OPT = dict(rel_tol=0.01, lyapunov_min=0.01)
HIGH, LOW, SEPARATRIX = 0.344, 0.0375, 0.15


def bistable(bias: float, transient: bool = False):
    """A constructed bistable 'integrator': the state's first component relaxes to HIGH from
    above SEPARATRIX and to LOW from below; ``bias`` shifts where it starts (the integrator's
    own error, which decides the branch near the separatrix).  ``transient``: the first run
    from the design's start reports LOW while on its way to HIGH."""
    def run(params, y0):
        x = np.asarray(y0, float)[:, 0] + bias
        A = np.where(x > SEPARATRIX, HIGH, LOW)
        if transient:
            A = np.where(np.isclose(np.asarray(y0, float)[:, 0], 0.15), LOW, HIGH)
        final = np.zeros((len(x), 6))
        final[:, 0] = np.where(A == LOW, 0.1, A) if transient else A
        return SimpleNamespace(A=A, final_state=final, blew_up=np.zeros(len(x), bool))
    return run


def biased(scale: float):
    """An 'integrator' with one attractor whose amplitude it gets wrong by ``scale``."""
    def run(params, y0):
        n = len(y0)
        return SimpleNamespace(A=np.full(n, 0.2 * scale), final_state=np.full((n, 6), 0.2 * scale),
                               blew_up=np.zeros(n, bool))
    return run


def check(run_rk4, run_ref, lam=0.0):
    p = [Parameters(m_r=0.1, r_r=0.05, zeta_theta=0.1, U=1.5, eta0=0.15)]
    start = np.array([[0.15, 0, 0, 0, 0, 0]])
    a, b = run_rk4(p, start), run_ref(p, start)
    return crosscheck(p, a.A, b.A, a.final_state, b.final_state, [lam], run_rk4=run_rk4,
                      run_ref=run_ref, perturbed_starts=4, perturbation=1e-3, **OPT).iloc[0]


def test_two_integrators_on_two_attractors_are_multistable_not_an_error():
    row = check(bistable(+0.001), bistable(-0.001))
    assert row.outcome == MULTISTABLE and MULTISTABLE not in DEPENDENT
    assert row.A_rk4_then_dop853 == HIGH and row.A_dop853_then_rk4 == LOW
    # also chaotic (a positive exponent) does not hide two attractors
    assert check(bistable(+0.001), bistable(-0.001), lam=0.05).outcome == MULTISTABLE


def test_perturbed_starts_alone_reveal_two_attractors():
    cont = {("rk4", "rk4"): HIGH, ("rk4", "dop853"): 0.2, ("dop853", "rk4"): LOW,
            ("dop853", "dop853"): LOW}
    assert outcome(HIGH, LOW, 0.0, cont=cont, perturbed=[0.2, 0.2], **OPT) == ERROR
    assert outcome(HIGH, LOW, 0.0, cont=cont, perturbed=[HIGH, LOW], **OPT) == MULTISTABLE


def test_an_integrator_that_misses_the_one_attractor_is_an_error():
    row = check(biased(1.5), biased(1.0))
    assert row.outcome == ERROR and ERROR in DEPENDENT
    assert row.n_perturbed_at_rk4 == 0 and row.n_perturbed_at_dop853 == 4


def test_a_window_that_caught_a_transient_is_named():
    row = check(bistable(+0.001), bistable(+0.001, transient=True))
    assert row.outcome == TRANSIENT_REF and TRANSIENT_REF not in DEPENDENT
    cont = {("rk4", "rk4"): LOW, ("rk4", "dop853"): LOW, ("dop853", "rk4"): LOW,
            ("dop853", "dop853"): LOW}
    assert outcome(HIGH, LOW, 0.0, cont=cont, **OPT) == TRANSIENT_RK4 and TRANSIENT_RK4 in DEPENDENT


def test_chaos_agreeing_in_A_is_not_flagged_and_statistics_are_judged_by_nearby_starts():
    # fig08, m_r 0.01, U 1.495: dA 6.1e-05 on a chaotic point
    assert outcome(0.1, 0.1 * (1 + 6.1e-5), 0.05, **OPT) == CHAOTIC_AGREE
    assert CHAOTIC_AGREE not in DEPENDENT
    cont = {("rk4", "rk4"): 0.33, ("rk4", "dop853"): 0.31, ("dop853", "rk4"): 0.32,
            ("dop853", "dop853"): 0.321}
    # A differs by 3 %, but the reference's own nearby starts spread over 0.29-0.33
    assert outcome(0.33, 0.32, 0.1, cont=cont, perturbed=[0.29, 0.31, 0.33], **OPT) == CHAOTIC_AGREE
    assert outcome(0.40, 0.32, 0.1, cont=cont, perturbed=[0.318, 0.321], **OPT) == CHAOTIC_DISAGREE
    assert outcome(0.33, 0.32, 0.0, cont=cont, perturbed=[0.318, 0.321], **OPT) == ERROR


def test_answers_that_their_own_integrator_does_not_keep_are_not_settled():
    # both runs still drifting at tau_end: continued, each moves on to a third value
    cont = {("rk4", "rk4"): 0.295, ("rk4", "dop853"): 0.295, ("dop853", "rk4"): 0.295,
            ("dop853", "dop853"): 0.295}
    assert outcome(0.267, 0.274, 0.0, cont=cont, perturbed=[0.271, 0.279], **OPT) == NOT_SETTLED
    assert NOT_SETTLED in DEPENDENT


def test_agreeing_points_are_not_rerun():
    calls = []

    def run(params, y0):
        calls.append(len(params))
        return biased(1.0)(params, y0)
    row = check(biased(1.0), biased(1.0))
    assert row.outcome == AGREE and np.isnan(row.A_rk4_then_dop853)
    p = [Parameters(m_r=0.1, r_r=0.05, zeta_theta=0.1, U=1.5)]
    crosscheck(p, [0.2], [0.2], np.zeros((1, 6)), np.zeros((1, 6)), [0.0], run_rk4=run, run_ref=run,
               perturbed_starts=4, perturbation=1e-3, **OPT)
    assert calls == []


def test_perturbed_starts_are_fixed_and_at_the_stated_absolute_distance():
    start = np.array([0.01, 0, np.pi / 2, 0, 0, 0])
    a, b = perturbed_states(start, 5, 1e-3), perturbed_states(start, 5, 1e-3)
    assert np.array_equal(a, b)
    assert np.allclose(np.linalg.norm(a - start, axis=1), 1e-3)


@pytest.fixture(scope="module")
def config():
    with open(Path(__file__).resolve().parents[1] / "config" / "config.yaml") as f:
        return yaml.safe_load(f)


def test_the_real_point_m_r_0_1_U_1_5425(config):
    """Fig 8's m_r 0.1 curve at U 1.5425 m/s: RK4 gives A 0.344, DOP853 0.037.  Continued,
    DOP853 leaves 0.037 for RK4's answer and keeps it; RK4's answer persists under both."""
    p = settings.parameters(config["physics"], config["run"], m_r=0.1, r_r=0.05, zeta_theta=0.1,
                            U=1.5425)
    acc = config["review"]["accuracy"]
    row = compare([p], lyapunov_min=config["classifier"]["lyapunov_min"],
                  **settings.accuracy_options(acc), **settings.simulate_options(config["run"])).iloc[0]
    assert row.A_rk4 > 5 * row.A_dop853  # the 8x jump of the issue
    assert abs(row.A_rk4_then_dop853 - row.A_rk4) <= acc["rel_tol"] * row.A_rk4
    assert row.outcome == TRANSIENT_REF and not row.integrator_dependent


def test_answers_a_tolerance_apart_are_not_two_attractors():
    """fig07 r_r 0.05, U 1.2675 m/s: A 0.028781 (RK4) against 0.029079 (DOP853), 1.03 % apart;
    a perturbed start at 0.028792 lies within 1 % of both, so it tells neither from the other,
    and DOP853's own continuation moves onto RK4's answer."""
    cont = {("rk4", "rk4"): 0.028781, ("rk4", "dop853"): 0.028787, ("dop853", "rk4"): 0.028784,
            ("dop853", "dop853"): 0.028784}
    assert outcome(0.028781, 0.029079, 0.00024, cont=cont, perturbed=[0.028781, 0.028792],
                   **OPT) == TRANSIENT_REF
