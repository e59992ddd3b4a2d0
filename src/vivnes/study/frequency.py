"""The dominant frequency of a recorded response, in units of the natural frequency
(docs/model.md §13.1): the data of the lock-in frequency figure.

The equations run in tau = omega t, omega = omega0 / sqrt(1 + m_r) the natural frequency
[rad/s] of the cylinder carrying the absorber's mass (§3.1), so f_n = omega / (2 pi) [Hz].
A response of nu cycles per unit tau makes nu cycles in 1 / omega seconds: f = nu omega
[Hz], and f / f_n = 2 pi nu (:func:`f_over_f_n`).  The undamped cylinder, eta = cos tau,
has nu = 1 / (2 pi) and f = f_n.  In the same units the Strouhal frequency St U / D is
Omega = omega_f / omega.

:func:`dominant_frequency` estimates nu from Welch's averaged periodogram
(``scipy.signal.welch``, a Hann window by default), its largest bin refined by a parabola
through the logarithm of the three bins around it; :func:`frequency_sweep` records each
system over a flow-speed grid, in batches of bounded memory, and tabulates the dominant
frequencies of eta and q over the permanent regime tau >= tau_permanent.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import pandas as pd
from scipy.signal import welch

from vivnes.numerics.integrate import simulate, steps
from vivnes.model.params import Parameters

#: Most bytes of recorded states one batch of :func:`frequency_sweep` holds.
RECORD_BUDGET_BYTES = 256 * 2 ** 20


def f_over_f_n(nu):
    """f / f_n [-] of a frequency of ``nu`` cycles per unit tau (f_n = omega / (2 pi))."""
    return 2.0 * np.pi * np.asarray(nu, float)


def _refine(log_p: np.ndarray, k: int) -> float:
    """The offset [bins] of the vertex of the parabola through log_p[k - 1 : k + 2]."""
    a, b, c = log_p[k - 1], log_p[k], log_p[k + 1]
    den = a - 2.0 * b + c
    return 0.5 * (a - c) / den if den < 0.0 else 0.0


def dominant_frequency(x, dt: float, nperseg: int = 4096, window: str = "hann") -> float:
    """The frequency [cycles per unit tau] of the largest peak of ``x``'s power spectrum.

    ``x``: samples Delta tau = ``dt`` apart.  Welch's method with segments of ``nperseg``
    samples (the whole series if shorter), half overlapping, each windowed (``window``)
    and its mean removed; the largest bin above zero frequency, refined by parabolic
    interpolation of the log spectrum (a bin's width is 1 / (nperseg dt)).  NaN if ``x``
    is not finite, shorter than 4 samples, or constant.
    """
    x = np.asarray(x, float)
    if len(x) < 4 or not np.isfinite(x).all():
        return math.nan
    nu, p = welch(x, fs=1.0 / dt, window=window, nperseg=min(int(nperseg), len(x)),
                  detrend="constant", scaling="density")
    k = 1 + int(np.argmax(p[1:]))
    if not p[k] > 0.0:
        return math.nan
    if k + 1 < len(p) and p[k - 1] > 0.0 and p[k + 1] > 0.0:
        k_refined = k + _refine(np.log(p), k)
    else:
        k_refined = float(k)
    return float(k_refined * (nu[1] - nu[0]))


def _batches(n: int, steps: int) -> list[slice]:
    """Row slices of at most :data:`RECORD_BUDGET_BYTES` of recorded states each."""
    size = max(1, RECORD_BUDGET_BYTES // (steps * 6 * 8))
    return [slice(i, min(i + size, n)) for i in range(0, n, size)]


def frequency_sweep(systems: Sequence[tuple[str, Parameters, bool]], U: np.ndarray, U_per_U_r: float,
                    *, nperseg: int = 4096, window: str = "hann", **sim_options) -> pd.DataFrame:
    """Each system ``(name, parameters, locked)`` at every flow speed of ``U`` [m/s] (from
    its own initial state), recorded; one row per system and U: system, m_r, r_r,
    zeta_theta, U, U_r = U / ``U_per_U_r`` (m/s per unit of reduced velocity, f0 D), Omega
    (the Strouhal frequency St U / D by f_n), A, blew_up, and the
    dominant frequencies of eta and q over tau >= tau_permanent by f_n,
    ``f_eta_over_f_n`` and ``f_q_over_f_n`` (:func:`dominant_frequency`, NaN where the
    run blew up).  Keywords go to :func:`vivnes.numerics.integrate.simulate`."""
    rows = [(name, p.replace(U=float(u)), bool(locked)) for name, p, locked in systems for u in U]
    params = [p for _, p, _ in rows]
    n_steps, i_perm = steps(params[0])
    dt = params[0].dt
    f_eta, f_q, A, blew = (np.full(len(rows), math.nan) for _ in range(4))
    for part in _batches(len(rows), n_steps + 1):
        res = simulate(params[part], locked=[lk for _, _, lk in rows[part]], record=True, **sim_options)
        perm = res.states[:, i_perm:, :]
        f_eta[part] = [dominant_frequency(s[:, 0], dt, nperseg, window) for s in perm]
        f_q[part] = [dominant_frequency(s[:, 4], dt, nperseg, window) for s in perm]
        A[part], blew[part] = res.A, res.blew_up
    return _sweep_table([name for name, _, _ in rows], params, U_per_U_r, f_eta, f_q, A, blew)


def _sweep_table(names: list[str], params: list[Parameters], U_per_U_r: float, f_eta: np.ndarray,
                 f_q: np.ndarray, A: np.ndarray, blew: np.ndarray) -> pd.DataFrame:
    """The rows of :func:`frequency_sweep` (frequencies in Omega's units of f_n)."""
    return pd.DataFrame({
        "system": names, "m_r": [p.m_r for p in params],
        "r_r": [p.r_r for p in params], "zeta_theta": [p.zeta_theta for p in params],
        "U": [p.U for p in params], "U_r": [p.U / U_per_U_r for p in params],
        "Omega": [p.Omega for p in params],
        "f_eta_over_f_n": f_over_f_n(f_eta), "f_q_over_f_n": f_over_f_n(f_q),
        "A": A, "blew_up": blew.astype(bool)})
