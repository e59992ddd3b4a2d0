"""Poincaré sections at the zero up-crossings (vivnes.analysis.sections)."""
from pathlib import Path

import numpy as np
import pytest
import yaml

from vivnes.config import settings
from vivnes.numerics.integrate import simulate
from vivnes.analysis.sections import poincare_section, up_crossings

CONFIG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "config.yaml").read_text())


def test_sinusoid_section_is_one_point():
    """q = sin(tau), eta = cos(tau): every up-crossing is at tau = 2 pi k, where
    (eta, eta') = (1, 0); linear interpolation over dt = 0.05 errs by about dt^2 / 8."""
    tau = np.arange(0.0, 40 * np.pi, 0.05) + 0.3  # no sample on a crossing
    tc, eta, eta_dot = poincare_section(tau, np.sin(tau), np.cos(tau), -np.sin(tau))
    assert len(tc) == 20  # 2 pi, ..., 40 pi (the series runs on to 40 pi + 0.3)
    np.testing.assert_allclose(tc, 2 * np.pi * np.arange(1, 21), atol=1e-4)
    np.testing.assert_allclose(eta, 1.0, atol=0.05**2 / 8)
    np.testing.assert_allclose(eta_dot, 0.0, atol=1e-4)


def test_quasiperiodic_section_is_not_a_point():
    """eta = cos(sqrt(2) tau) sampled at the crossings of sin(tau) fills [-1, 1]."""
    tau = np.arange(0.0, 400.0, 0.05)
    _, eta = poincare_section(tau, np.sin(tau), np.cos(np.sqrt(2) * tau))
    assert np.ptp(eta) > 1.9


@pytest.mark.parametrize("omega", [1.0, 2.5, 0.3])
def test_crossing_count_of_a_known_signal(omega):
    """sin(omega tau) on [-1, T) crosses 0 upwards at 2 pi k / omega, k = 0, 1, ...;
    down-crossings and the series' ends are not counted."""
    T = 100.0
    tau = np.arange(-1.0, T, 0.01)
    k, s = up_crossings(np.sin(omega * tau))
    assert len(k) == int(np.floor(T * omega / (2 * np.pi) - 1e-9)) + 1
    assert np.all((s >= 0) & (s <= 1))


def test_sample_on_zero_counts_once():
    q = np.array([-1.0, 0.0, 1.0, 0.0, -1.0, 0.0, 2.0])
    k, s = up_crossings(q)
    np.testing.assert_array_equal(k, [0, 4])
    np.testing.assert_array_equal(s, [1.0, 1.0])
    tc, x = poincare_section(np.arange(7.0), q, np.arange(7.0) * 10)
    np.testing.assert_array_equal(tc, [1.0, 5.0])
    np.testing.assert_array_equal(x, [10.0, 50.0])


def _section(fig: str, dt: float):
    """(eta, eta') at the wake's up-crossings over tau 500-1000 of a regime example, and A."""
    case = {k: v for k, v in CONFIG["regimes"][fig].items() if k != "regime"}
    run = dict(CONFIG["run"], tau_end=1000.0, tau_permanent=500.0, dt=dt)
    r = simulate(settings.parameters(CONFIG["physics"], run, **case), record=True)
    Y = r.states[0][r.tau >= 500.0]
    _, eta, eta_dot = poincare_section(r.tau[r.tau >= 500.0], Y[:, 4], Y[:, 0], Y[:, 1])
    return eta, eta_dot, np.sqrt(2) * Y[:, 0].std()


def test_periodic_regime_example_section_is_one_point():
    """The periodic example (Fig 3) has converged by tau = 500: its section is one point up
    to the linear interpolation between RK4 samples, whose error in eta (or eta') is at
    most dt^2 / 8 |eta''| <= dt^2 / 8 A (eta'' ~ -eta at the resonance Omega ~ 1), so the
    points spread by at most dt^2 / 4 A; at a quarter of the step the spread falls by the
    square (more than 8x).  The chaotic example (Fig 6) spreads by a tenth of A or more."""
    dt = CONFIG["run"]["dt"]
    eta, eta_dot, A = _section("fig03", dt)
    assert len(eta) > 50
    tol = dt**2 / 4 * A
    assert np.ptp(eta) < tol and np.ptp(eta_dot) < tol
    fine_eta, fine_eta_dot, _ = _section("fig03", dt / 4)
    assert np.ptp(fine_eta) < np.ptp(eta) / 8 and np.ptp(fine_eta_dot) < np.ptp(eta_dot) / 8
    chaos_eta, chaos_eta_dot, A6 = _section("fig06", dt)
    assert np.ptp(chaos_eta) > 0.1 * A6 > 10 * tol
