"""Compiled, batched reference integrator: adaptive embedded Runge-Kutta DOP853.

The accuracy table checks the RK4 kernel against a method independent of it:
the explicit 8th-order Dormand-Prince pair with its 5th- and 3rd-order error
estimators and step-size control (Hairer, Norsett & Wanner, *Solving ODEs I*,
Sec. II.10), the algorithm of ``scipy.integrate.solve_ivp(method="DOP853")``,
whose Butcher tables it takes from ``scipy.integrate._ivp.dop853_coefficients``.
Written for numba, it integrates many parameter sets in one call, one
trajectory per ``prange`` iteration (adaptive steps differ per trajectory, so
there is no lockstep).

Sampling: the step sequence is chosen by the error control alone; the
Delta-tau grid tau_k = k dt of the RK4 kernel is sampled with DOP853's 7th-order
dense output, as ``solve_ivp(t_eval=...)`` does.  Every sample goes through the
RK4 kernel's own accumulation and peak detection (:mod:`vivnes.integrate`), so
both paths produce the same summary quantities from the same samples, and
:func:`simulate_dop853` returns the same :class:`~vivnes.integrate.BatchResult`.
``tests/test_dop853.py`` holds it against scipy itself.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
from numba import njit, prange
from scipy.integrate._ivp import dop853_coefficients as _dc

from .integrate import (_C_A, _C_A0, _C_CD, _C_CL, _C_LAM, _C_OM, _C_RR, _C_ZETA, _C_ZT, _N, _NACC,
                        _NPK, _TAU_BLOWUP, LANES, BatchResult, _acc_sample, _add_peak, _init_acc,
                        _is_peak, _result, coefficients, steps)
from .model import eom_locked, eom_nes
from .params import Parameters
from .trig import REDUCE_MAX, sincos

# Step-size control (Hairer et al.; the values solve_ivp uses)
SAFETY = 0.9        # factor on the optimal step
MIN_FACTOR = 0.2    # the most a step may shrink after a rejection
MAX_FACTOR = 10.0   # the most a step may grow after an acceptance
ERROR_ORDER = 7     # order of the error estimator: error ~ h^(ERROR_ORDER + 1)
MAX_STEPS = 10_000_000  # accepted + rejected steps per trajectory before giving up
_RK4_ONLY = frozenset({"lyap_d0", "lyap_renorm"})  # options of simulate() without meaning here

_N_STAGES = _dc.N_STAGES                  # 12 stages per step
_A = np.ascontiguousarray(_dc.A, dtype=np.float64)  # (16, 16): 12 stages + 1 + 3 dense-output stages
_B = np.ascontiguousarray(_dc.B, dtype=np.float64)
_E3 = np.ascontiguousarray(_dc.E3, dtype=np.float64)
_E5 = np.ascontiguousarray(_dc.E5, dtype=np.float64)
_D = np.ascontiguousarray(_dc.D, dtype=np.float64)  # (4, 16) dense-output coefficients
_N_EXT = _dc.N_STAGES_EXTENDED            # 16
_N_INTERP = _dc.INTERPOLATOR_POWER        # 7


@njit(cache=True, inline="always", error_model="numpy")
def _f(y, cf, locked, out):
    """d/dtau of the 6-state y into out (Eq. (2), or the locked baseline)."""
    if locked:
        eta_dd, q_dd = eom_locked(y[0], y[1], y[4], y[5], cf[_C_ZETA], cf[_C_CD], cf[_C_CL],
                                  cf[_C_LAM], cf[_C_OM], cf[_C_A0])
        out[0], out[1], out[2], out[3], out[4], out[5] = y[1], eta_dd, 0.0, 0.0, y[5], q_dd
    else:
        eta_dd, theta_dd, q_dd = eom_nes(y[0], y[1], y[2], y[3], y[4], y[5], cf[_C_A], cf[_C_RR],
                                         cf[_C_ZETA], cf[_C_CD], cf[_C_CL], cf[_C_ZT], cf[_C_LAM],
                                         cf[_C_OM], cf[_C_A0])
        out[0], out[1], out[2], out[3], out[4], out[5] = y[1], eta_dd, y[3], theta_dd, y[5], q_dd


@njit(cache=True, inline="always", error_model="numpy")
def _rms(x, scale):
    s = 0.0
    for i in range(x.shape[0]):
        s += (x[i] / scale[i]) ** 2
    return math.sqrt(s / x.shape[0])


@njit(cache=True, error_model="numpy")
def _initial_step(y0, f0, cf, locked, t_span, rtol, atol):
    """First step size (Hairer et al. Sec. II.4, as solve_ivp chooses it)."""
    n = y0.shape[0]
    scale = np.empty(n)
    for i in range(n):
        scale[i] = atol + abs(y0[i]) * rtol
    d0, d1 = _rms(y0, scale), _rms(f0, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_span)
    y1 = y0 + h0 * f0
    f1 = np.empty(n)
    _f(y1, cf, locked, f1)
    d2 = _rms(f1 - f0, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (ERROR_ORDER + 1))
    return min(100.0 * h0, h1, t_span)


@njit(cache=True, error_model="numpy")
def _trajectory(r, cf, y_init, dt, n_steps, i_perm, locked, rtol, atol, bound, A, peaks, final):
    """Integrate row r from tau = 0 to n_steps dt, sampling the grid k dt by dense
    output into the sums A (lane 0) and peaks[r].  Returns the number of steps taken."""
    n = 6
    K = np.zeros((_N_EXT, n))
    y = y_init.copy()
    y_new = np.empty(n)
    z = np.empty(n)
    ytmp = np.empty(n)
    F = np.empty((_N_INTERP, n))
    scale = np.empty(n)
    t_end = n_steps * dt
    f = np.empty(n)
    _f(y, cf, locked, f)
    h_abs = _initial_step(y, f, cf, locked, t_end, rtol, atol)
    a, r_r = cf[_C_A], cf[_C_RR]
    # sample 0: the initial state
    n_acc = 0.0
    if i_perm == 0:
        n_acc += 1.0
        sn, cs = sincos(y[2])
        _acc_sample(A, 0, y[0], y[1], y[2], y[3], sn, cs, a, r_r, 1.0, True)
    eta_m1, eta_m2 = y[0], math.nan
    npk = 0
    k = 1  # next grid sample
    t = 0.0
    n_taken = 0
    expo = -1.0 / (ERROR_ORDER + 1)
    failed = False
    while k <= n_steps:
        min_step = 10.0 * (np.nextafter(t, math.inf) - t)
        h_abs = max(h_abs, min_step)
        rejected = False
        while True:  # try steps until one is accepted
            n_taken += 1
            if h_abs < min_step or n_taken > MAX_STEPS:
                failed = True
                break
            t_new = min(t + h_abs, t_end)
            h = t_new - t
            K[0, :] = f
            for s in range(1, _N_STAGES):
                for i in range(n):
                    acc = 0.0
                    for m in range(s):
                        acc += _A[s, m] * K[m, i]
                    ytmp[i] = y[i] + h * acc
                _f(ytmp, cf, locked, K[s])
            for i in range(n):
                acc = 0.0
                for m in range(_N_STAGES):
                    acc += _B[m] * K[m, i]
                y_new[i] = y[i] + h * acc
            _f(y_new, cf, locked, K[_N_STAGES])
            e5 = 0.0
            e3 = 0.0
            for i in range(n):
                scale[i] = atol + max(abs(y[i]), abs(y_new[i])) * rtol
                s5 = 0.0
                s3 = 0.0
                for m in range(_N_STAGES + 1):
                    s5 += _E5[m] * K[m, i]
                    s3 += _E3[m] * K[m, i]
                e5 += (s5 / scale[i]) ** 2
                e3 += (s3 / scale[i]) ** 2
            if e5 == 0.0 and e3 == 0.0:
                err = 0.0
            else:
                err = abs(h) * e5 / math.sqrt((e5 + 0.01 * e3) * n)
            if err < 1.0:
                factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err ** expo)
                if rejected:
                    factor = min(1.0, factor)
                h_abs *= factor
                break
            # rejected (a non-finite error estimate counts as the largest rejection)
            factor = max(MIN_FACTOR, SAFETY * err ** expo) if err < math.inf else MIN_FACTOR
            h_abs *= factor
            rejected = True
        if failed:
            break
        # dense output on the accepted step [t, t_new]: three more stages
        if k * dt <= t_new:
            for s in range(_N_STAGES + 1, _N_EXT):
                for i in range(n):
                    acc = 0.0
                    for m in range(s):
                        acc += _A[s, m] * K[m, i]
                    ytmp[i] = y[i] + h * acc
                _f(ytmp, cf, locked, K[s])
            for i in range(n):
                dy = y_new[i] - y[i]
                F[0, i] = dy
                F[1, i] = h * K[0, i] - dy
                F[2, i] = 2.0 * dy - h * (K[_N_STAGES, i] + K[0, i])
                for p in range(4):
                    acc = 0.0
                    for m in range(_N_EXT):
                        acc += _D[p, m] * K[m, i]
                    F[3 + p, i] = h * acc
            while k <= n_steps and k * dt <= t_new:
                x = (k * dt - t) / h
                for i in range(n):
                    v = 0.0
                    for p in range(_N_INTERP - 1, -1, -1):
                        v += F[p, i]
                        v *= x if (_N_INTERP - 1 - p) % 2 == 0 else 1.0 - x
                    z[i] = v + y[i]
                if k >= i_perm:
                    n_acc += 1.0
                    sn, cs = sincos(z[2])
                    _acc_sample(A, 0, z[0], z[1], z[2], z[3], sn, cs, a, r_r, 1.0 / n_acc,
                                n_acc == 1.0)
                # sample k - 1 is a maximum if it and both its neighbours are permanent
                if k - 2 >= i_perm and _is_peak(eta_m2, eta_m1, z[0]):
                    npk = _add_peak(A, 0, peaks, r, npk, eta_m1)
                eta_m2, eta_m1 = eta_m1, z[0]
                k += 1
        t = t_new
        y[:] = y_new
        f[:] = K[_N_STAGES]
        bad = not (abs(y[2]) <= REDUCE_MAX)
        for i in (0, 1, 3, 4, 5):
            bad = bad or not (abs(y[i]) < bound)
        if bad:
            failed = True
            break
    if failed:
        A[_TAU_BLOWUP * LANES] = t
    final[r, :] = y
    A[_N * LANES] = n_acc
    A[_NPK * LANES] = npk
    return n_taken


@njit(cache=True, parallel=True, error_model="numpy")
def _integrate(coef, y_init, dt, n_steps, i_perm, locked, rtol, atol, bound, acc, peaks, final,
               n_taken):
    for r in prange(coef.shape[0]):
        A = np.empty(_NACC * LANES)
        _init_acc(A)
        n_taken[r] = _trajectory(r, coef[r], y_init[r], dt[r], n_steps[r], i_perm[r], locked[r],
                                 rtol, atol, bound, A, peaks, final)
        for c in range(_NACC):
            acc[r, c] = A[c * LANES]


def simulate_dop853(params: Parameters | Sequence[Parameters], *,
                    locked: bool | Sequence[bool] = False, rtol: float = 1e-10,
                    atol: float = 1e-12, max_peaks: int = 512, blowup_bound: float = 1e6,
                    initial_states: np.ndarray | None = None, **rk4_only) -> BatchResult:
    """Integrate one or many parameter sets with adaptive DOP853 in one compiled call.

    Parameters
    ----------
    params : one :class:`Parameters` or a sequence of them
    locked : per row (or for all), integrate the locked-NES baseline instead
    rtol, atol : relative and absolute error tolerances of the step control [-]
    max_peaks : how many eta maxima to keep per row (all are counted)
    blowup_bound : |state| beyond this counts as blow-up (so does a step size
        below 10 ulp of tau, or more than ``MAX_STEPS`` steps)
    initial_states : (N, 6) starting states overriding the parameters' own
    **rk4_only : the RK4-only options ``lyap_d0``, ``lyap_renorm`` (ignored), accepted
        so that callers can pass the same options to both integrators

    Returns
    -------
    BatchResult
        Summary quantities on the Delta-tau grid of each row, exactly as
        :func:`vivnes.integrate.simulate` defines them (``lyapunov`` is NaN);
        ``n_steps`` (attribute added on this result) counts the DOP853 steps tried.
    """
    unknown = set(rk4_only) - _RK4_ONLY
    if unknown:
        raise TypeError(f"simulate_dop853: unexpected options {sorted(unknown)}")
    plist = [params] if isinstance(params, Parameters) else list(params)
    n = len(plist)
    if n == 0:
        raise ValueError("simulate_dop853: no parameter sets given")
    if not (rtol > 0 and atol > 0 and max_peaks >= 1 and blowup_bound > 0):
        raise ValueError("simulate_dop853: rtol, atol, blowup_bound must be > 0, max_peaks >= 1")
    lk = np.broadcast_to(np.asarray(locked, dtype=bool), (n,)).copy()
    coef = np.stack([coefficients(p) for p in plist])
    grid = np.array([steps(p) for p in plist], dtype=np.int64).reshape(n, 2)
    dt = np.array([p.dt for p in plist], dtype=np.float64)
    if initial_states is None:
        y_init = np.array([p.initial_state for p in plist], dtype=np.float64)
    else:
        y_init = np.ascontiguousarray(initial_states, dtype=np.float64)
        if y_init.shape != (n, 6) or not np.isfinite(y_init).all():
            raise ValueError(f"simulate_dop853: initial_states must be a finite ({n}, 6) array")
    acc = np.empty((n, _NACC))
    peaks = np.full((n, max_peaks), np.nan)
    final = np.empty((n, 6))
    n_taken = np.zeros(n, dtype=np.int64)
    _integrate(coef, y_init, dt, grid[:, 0].copy(), grid[:, 1].copy(), lk, float(rtol), float(atol),
               float(blowup_bound), acc, peaks, final, n_taken)
    res = _result(acc, peaks, final, lk, plist, None, False)
    res.n_steps = n_taken
    return res


__all__ = ["simulate_dop853", "SAFETY", "MIN_FACTOR", "MAX_FACTOR", "MAX_STEPS"]
