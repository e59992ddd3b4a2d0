"""The summary contract (vivnes.numerics.summary): samples and maxima in, BatchResult out."""
import math

import numpy as np
import pytest

from vivnes.study.metrics import local_maxima
from vivnes.numerics.summary import (LANES, N_PEAKS, N_SAMPLES, NACC, TAU_BLOWUP, add_peak, add_sample,
                            batch_result, init_acc, is_peak)


def summarise(lanes: dict, max_peaks: int = 4):
    """Feed each lane's samples (eta, x, x_d, e_lo, e_abs rows) through the contract, as
    an integrator does, and build the result of rows 0 .. len(lanes) - 1."""
    A = np.empty(NACC * LANES)
    init_acc(A)
    n = len(lanes)
    peaks = np.full((n, max_peaks), np.nan)
    acc = np.empty((n, NACC))
    for row, (j, s) in enumerate(lanes.items()):
        npk = 0
        for k in range(len(s)):
            add_sample(A, j, *s[k], 1.0 / (k + 1), k == 0)
            if k >= 2 and is_peak(s[k - 2, 0], s[k - 1, 0], s[k, 0]):
                npk = add_peak(A, j, peaks, row, npk, s[k - 1, 0])
        A[N_SAMPLES * LANES + j] = len(s)
        A[N_PEAKS * LANES + j] = npk
        acc[row] = A[j::LANES]
    return batch_result(acc, peaks, np.zeros((n, 6)), np.zeros(n, bool), False)


def samples(seed: int, n: int = 200) -> np.ndarray:
    rng = np.random.default_rng(seed)
    tau = np.arange(n) * 0.1
    eta = 0.3 * np.sin(1.3 * tau) + 0.01 * rng.standard_normal(n)
    x = 0.5 * tau + 0.1 * np.sin(tau)  # a rotating absorber: 0.5 rad per unit tau on average
    x_d = 0.5 + 0.1 * np.cos(tau)
    e_lo = rng.uniform(0.0, 1.0, n)
    e_abs = rng.uniform(0.0, 0.5, n)
    return np.column_stack([eta, x, x_d, e_lo, e_abs])


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_summary_equals_the_statistics_of_the_samples_in_any_lane():
    s0, s1 = samples(0), samples(1)
    r = summarise({0: s0, LANES - 1: s1})  # lanes share one array without mixing
    for i, s in enumerate((s0, s1)):
        eta, x, x_d, e_lo, e_abs = s.T
        assert np.isclose(r.A[i], math.sqrt(2.0) * np.std(eta), rtol=1e-12)
        assert np.isclose(r.E_LO[i], e_lo.mean()) and np.isclose(r.E_NES[i], e_abs.mean())
        assert np.isclose(r.E[i], (e_lo + e_abs).mean())
        share = 100.0 * e_abs / (e_lo + e_abs)
        assert np.isclose(r.nes_share[i], share.mean()) and r.nes_share_max[i] == share.max()
        assert np.isclose(r.theta_dot_mean[i], x_d.mean()) and np.isclose(r.theta_dot_std[i], x_d.std())
        assert r.theta_dot_abs_max[i] == np.abs(x_d).max()
        assert (r.theta_min[i], r.theta_max[i]) == (x.min(), x.max())
        assert np.isclose(r.revolutions[i], (x[-1] - x[0]) / (2.0 * np.pi))
        maxima = local_maxima(eta)
        assert r.n_peaks[i] == len(maxima) > 4 and r.peaks_truncated[i]  # all counted, 4 kept
        assert np.array_equal(r.peaks_of(i), maxima[:4])
        assert (r.peak_min[i], r.peak_max[i]) == (maxima.min(), maxima.max())
    assert not r.blew_up.any() and np.isnan(r.lyapunov).all()


def test_a_blown_up_row_reports_no_metrics():
    A = np.empty(NACC * LANES)
    init_acc(A)
    add_sample(A, 0, 0.1, 0.0, 0.0, 1.0, 1.0, 1.0, True)
    acc = A[0::LANES].copy()[None]
    acc[0, N_SAMPLES] = 1.0
    acc[0, TAU_BLOWUP] = 12.5
    r = batch_result(acc, np.full((1, 2), 0.3), np.zeros((1, 6)), np.zeros(1, bool), False)
    assert r.blew_up[0] and r.tau_blowup[0] == 12.5
    assert np.isnan([r.A[0], r.E[0], r.nes_share[0], r.revolutions[0]]).all()
    assert r.n_peaks[0] == 0 and np.isnan(r.peaks).all()


@pytest.mark.parametrize("which", ["rk4", "dop853"])
def test_a_maximum_at_the_permanent_regimes_first_sample_is_not_counted(which):
    """The maxima are those of the permanent samples alone (local_maxima(eta[i_perm:])): a
    maximum at sample i_perm itself has its left neighbour outside the regime."""
    from vivnes import Parameters
    from vivnes.numerics.dop853 import simulate_dop853
    from vivnes.numerics.integrate import simulate

    p = Parameters(m_r=0.1, U=1.3, tau_end=120.0, tau_permanent=0.0, dt=0.05)
    eta = simulate(p, record=True).states[0][:, 0]
    m = next(j for j in range(800, len(eta) - 1) if eta[j - 1] < eta[j] >= eta[j + 1])  # a maximum
    q = p.replace(tau_permanent=m * p.dt)
    expected = local_maxima(eta[m:])
    r = simulate(q) if which == "rk4" else simulate_dop853(q, max_peaks=4096)
    assert r.n_peaks[0] == len(expected) > 10
    got = r.peaks_of(0)
    if which == "rk4":  # the same trajectory, bit for bit
        assert np.array_equal(got, expected)
    else:  # DOP853's own trajectory, its first maximum the one after sample m
        np.testing.assert_allclose(got[:3], expected[:3], rtol=1e-4)
