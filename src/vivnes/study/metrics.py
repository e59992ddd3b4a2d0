"""Quantities of docs/model.md §8 computed from a recorded trajectory.

The batched integrator accumulates the same quantities on the fly (summary
mode); these functions compute them from full time series, for the
``solve_ivp`` reference path, for plotting and for tests, which hold the two
against each other.  All quantities are dimensionless (energies by k D^2).
"""
from __future__ import annotations

import numpy as np

from vivnes.analysis.efficiency import suppression as suppression  # its callers' too (vivnes.study.cases)
from vivnes.numerics.grid import sample_index
from vivnes.model.equations import damper_power, energies, energies_translational, fluid_power
from vivnes.model.params import Parameters
from vivnes.numerics.summary import C_DAMP, C_K1, C_K3, coefficients


def permanent(tau: np.ndarray, tau_permanent: float, dt: float) -> np.ndarray:
    """Boolean mask of the permanent regime, the samples with tau >= tau_permanent.

    Uses the integrators' own rule (:func:`vivnes.numerics.grid.sample_index`) so that every
    path picks exactly the same samples.
    """
    return np.arange(len(tau)) >= sample_index(tau_permanent, dt)


def amplitude(eta: np.ndarray) -> float:
    """Characteristic amplitude A = sqrt(2) std(eta) (paper Sec. 3), population std."""
    return float(np.sqrt(2.0) * np.std(eta))


def springs(p: Parameters) -> tuple[float, float] | None:
    """``(k_1, k_3)``, the linear and cubic spring of p's translational absorber
    (:func:`vivnes.model.equations.eom_translational`), or None for the rotational NES."""
    if p.absorber == "rotational":
        return None
    c = coefficients(p)
    return float(c[C_K1]), float(c[C_K3])


def energy_series(states: np.ndarray, a: float, r_r: float,
                  spring: tuple[float, float] | None = None) -> dict[str, np.ndarray]:
    """E_LO, E_NES, E and the absorber's share 100 E_NES / E [%] at every sample of
    ``states`` (shape (n, 6), columns as :data:`vivnes.STATE_NAMES`): the rotational
    NES's energies, or with ``spring = (k_1, k_3)`` (:func:`springs`) a translational
    absorber's (E_NES is then the absorber's energy)."""
    if spring is None:
        th = states[:, 2]
        e_lo, e_nes = energies(states[:, 0], states[:, 1], np.sin(th), np.cos(th), states[:, 3], a, r_r)
    else:
        e_lo, e_nes = energies_translational(states[:, 0], states[:, 1], states[:, 2], states[:, 3],
                                             a, *spring)
    e = e_lo + e_nes
    with np.errstate(invalid="ignore", divide="ignore"):
        share = np.where(e > 0.0, 100.0 * e_nes / e, 0.0)
    return {"E_LO": e_lo, "E_NES": e_nes, "E": e, "nes_share": share}


def energy_flow(states: np.ndarray, p: Parameters) -> dict[str, float]:
    """The energy balance of recorded permanent-regime samples ``states`` (docs/model.md
    §16.4), by k D^2: ``dissipated`` by the absorber's damper and ``fluid_work`` of the
    fluid force on the cylinder, each dt times the sum of the samples' powers (the
    integrators' rectangle rule), and ``dissipated_share`` = 100 dissipated / fluid_work [%]."""
    c = coefficients(p)
    w_damp = p.dt * float(np.sum(damper_power(states[:, 3], c[C_DAMP])))
    w_fluid = p.dt * float(np.sum(fluid_power(states[:, 1], states[:, 4], p.c_d, p.c_l)))
    with np.errstate(invalid="ignore", divide="ignore"):
        share = float(np.float64(100.0) * w_damp / w_fluid)
    return {"dissipated": w_damp, "fluid_work": w_fluid, "dissipated_share": share}


def local_maxima(eta: np.ndarray) -> np.ndarray:
    """Values of the local maxima of eta: samples above the previous one and not
    below the next (the bifurcation-diagram points; same rule as the integrator)."""
    eta = np.asarray(eta)
    if len(eta) < 3:
        return eta[:0]
    mid = eta[1:-1]
    return mid[(mid > eta[:-2]) & (mid >= eta[2:])]


def summarize(tau: np.ndarray, states: np.ndarray, p: Parameters,
              locked: bool = False) -> dict[str, float | np.ndarray]:
    """The summary quantities of one recorded trajectory over its permanent
    regime, under the names of :class:`vivnes.numerics.integrate.BatchResult` (the
    Lyapunov exponent, which needs the dynamics, is NaN)."""
    w = permanent(tau, p.tau_permanent, p.dt)
    s = states[w]
    en = energy_series(s, p.a, p.r_r, None if locked else springs(p))
    td = s[:, 3]
    peaks = local_maxima(s[:, 0])
    return {
        "A": amplitude(s[:, 0]),
        "E_LO": float(en["E_LO"].mean()), "E_NES": float(en["E_NES"].mean()),
        "E": float(en["E"].mean()), "nes_share": float(en["nes_share"].mean()),
        "nes_share_max": float(en["nes_share"].max()),
        "theta_dot_mean": float(td.mean()), "theta_dot_std": float(td.std()),
        "theta_dot_abs_mean": float(np.abs(td).mean()),
        "theta_dot_abs_max": float(np.abs(td).max()),
        "theta_min": float(s[:, 2].min()), "theta_max": float(s[:, 2].max()),
        "revolutions": float((s[-1, 2] - s[0, 2]) / (2.0 * np.pi)),
        "n_peaks": len(peaks), "peaks": peaks,
        "peak_min": float(peaks.min()) if len(peaks) else np.nan,
        "peak_max": float(peaks.max()) if len(peaks) else np.nan,
        "lyapunov": np.nan, "blew_up": not np.isfinite(states).all(), "locked": locked,
        **energy_flow(s, p),
    }
