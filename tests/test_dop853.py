"""Compiled batched DOP853 against scipy's solve_ivp(DOP853), and its independence of RK4."""
import numpy as np
import pytest

from vivnes import Parameters, simulate
from vivnes.dop853 import simulate_dop853
from vivnes.metrics import summarize
from vivnes.reference import solve_reference

SHORT = dict(tau_end=300.0, tau_permanent=150.0)
# non-chaotic points: the locked NES (Fig 2 set), the periodic one (Fig 3 set)
POINTS = [dict(m_r=0.1, r_r=0.5, zeta_theta=0.2, U=1.6), dict(m_r=0.2, r_r=0.1, zeta_theta=0.2, U=1.4)]


@pytest.fixture(scope="module")
def batch():
    ps = [Parameters(**kw, **SHORT) for kw in POINTS]
    return ps, simulate_dop853(ps + ps, locked=[False] * len(ps) + [True] * len(ps))


@pytest.mark.parametrize("i", range(2 * len(POINTS)))
def test_summary_matches_scipy_dop853(batch, i):
    ps, r = batch
    p, locked = ps[i % len(ps)], i >= len(ps)
    tau, states = solve_reference(p, locked=locked, rtol=1e-10, atol=1e-12)
    ref = summarize(tau, states, p, locked=locked)
    assert r.A[i] == pytest.approx(ref["A"], rel=1e-8)
    for key in ("E", "E_NES", "nes_share", "theta_min", "theta_max", "peak_max"):
        assert r.__dict__[key][i] == pytest.approx(ref[key], rel=1e-7, abs=1e-12), key
    assert r.n_peaks[i] == ref["n_peaks"]
    np.testing.assert_allclose(r.peaks_of(i), ref["peaks"], rtol=1e-7)
    np.testing.assert_allclose(r.final_state[i], states[-1], rtol=1e-6, atol=1e-9)


def test_batched_equals_one_at_a_time(batch):
    ps, r = batch
    one = simulate_dop853(ps[1])
    assert one.A[0] == r.A[1] and np.array_equal(one.peaks_of(0), r.peaks_of(1))


def test_is_independent_of_rk4_and_controls_its_error():
    """The error against a tighter scipy solution falls with the tolerance, the
    step count grows as h ~ tol^(1/8), and the answer is not RK4's: RK4 at dt 0.1
    is far further from the truth than DOP853 at rtol 1e-10."""
    p = Parameters(**POINTS[1], tau_end=20.0, tau_permanent=10.0)
    _, truth = solve_reference(p, rtol=1e-13, atol=1e-14)
    loose, tight = simulate_dop853(p, rtol=1e-6, atol=1e-8), simulate_dop853(p)
    err = lambda r: abs(r.final_state[0] - truth[-1]).max()  # noqa: E731
    assert tight.n_steps[0] > 2 * loose.n_steps[0]
    assert err(tight) < 1e-8 < err(loose) < 1e-3
    assert err(simulate(p)) > 1e3 * err(tight)


def test_blow_up_is_flagged():
    r = simulate_dop853(Parameters(**POINTS[0], **SHORT), blowup_bound=1e-3)
    assert r.blew_up[0] and np.isnan(r.A[0]) and 0 <= r.tau_blowup[0] < 300
