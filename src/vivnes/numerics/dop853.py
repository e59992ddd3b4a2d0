"""Compiled, batched reference integrator: adaptive embedded Runge-Kutta DOP853.

The accuracy table checks the RK4 kernel against a method independent of it:
the explicit 8th-order Dormand-Prince pair with its 5th- and 3rd-order error
estimators and step-size control (Hairer, Norsett & Wanner, *Solving ODEs I*,
Sec. II.10), the algorithm of ``scipy.integrate.solve_ivp(method="DOP853")``,
with scipy's Butcher tables, copied into :mod:`vivnes.numerics.dop853_coefficients` (scipy is not
imported at run time: importing ``scipy.integrate`` costs each job 0.2-0.3 s).
Written for numba, it integrates many parameter sets in one call, trajectories
shared out over threads (adaptive steps differ per trajectory, so there is no
lockstep; :func:`vivnes.numerics.integrate.run_threaded`).

Sampling: the step sequence is chosen by the error control alone; the
Delta-tau grid tau_k = k dt of the RK4 kernel is sampled with DOP853's 7th-order
dense output, as ``solve_ivp(t_eval=...)`` does.  Every sample goes through the
RK4 kernel's own accumulation and peak detection (:mod:`vivnes.numerics.summary`), so
both paths produce the same summary quantities from the same samples, and
:func:`simulate_dop853` returns the same :class:`~vivnes.numerics.summary.BatchResult`.
``tests/test_dop853.py`` holds it against scipy itself.

The step itself (stages, error estimate, step-size control) and the initial
step are made for any right-hand side by :func:`make_dop853`;
:mod:`vivnes.numerics.lyapunov` integrates the state with its tangent vector by the same.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from vivnes.numerics import dop853_coefficients as _dc
from vivnes.numerics.integrate import initial_state_array, run_threaded, steps
from vivnes.model.equations import (damper_power, energies, energies_translational, eom_locked, eom_nes,
                    eom_translational, fluid_power)
from vivnes.model.params import Parameters
from vivnes.numerics.summary import (C_A, C_A0, C_CD, C_CL, C_DA, C_DAMP, C_K1, C_K3, C_LAM, C_OM, C_RR,
                      C_ZETA, C_ZT, LANES, LOCKED, N_PEAKS, N_SAMPLES, NACC, TAU_BLOWUP, TRANSLATIONAL,
                      BatchResult, add_peak, add_power, add_sample, batch_result, coefficients,
                      init_acc, is_peak, model_of)
from vivnes.jit.target import njit, njit_as
from vivnes.jit.trig import REDUCE_MAX, sincos

# Step-size control (Hairer et al.; the values solve_ivp uses)
SAFETY = 0.9        # factor on the optimal step
MIN_FACTOR = 0.2    # the most a step may shrink after a rejection
MAX_FACTOR = 10.0   # the most a step may grow after an acceptance
ERROR_ORDER = 7     # order of the error estimator: error ~ h^(ERROR_ORDER + 1)
MAX_STEPS = 10_000_000  # accepted + rejected steps per trajectory before giving up
_RK4_ONLY = frozenset({"lyap_d0", "lyap_renorm"})  # options of simulate() without meaning here

N_STAGES = _dc.N_STAGES                  # 12 stages per step
_A = np.ascontiguousarray(_dc.A, dtype=np.float64)  # (16, 16): 12 stages + 1 + 3 dense-output stages
_B = np.ascontiguousarray(_dc.B, dtype=np.float64)
_E3 = np.ascontiguousarray(_dc.E3, dtype=np.float64)
_E5 = np.ascontiguousarray(_dc.E5, dtype=np.float64)
_D = np.ascontiguousarray(_dc.D, dtype=np.float64)  # (4, 16) dense-output coefficients
_N_EXT = _dc.N_STAGES_EXTENDED            # 16
_N_INTERP = _dc.INTERPOLATOR_POWER        # 7


@njit(cache=True, error_model="numpy")
def _f(y, args, out):
    """d/dtau of the 6-state y into out: Eq. (2), the locked baseline, or a translational
    absorber (TMD, cubic NES; docs/model.md §16.1).

    ``args = (cf, model)``: the row's coefficients (:func:`~vivnes.numerics.summary.coefficients`)
    and its model code (:func:`~vivnes.numerics.summary.model_of`: a locked row of any absorber
    runs the locked baseline).  One function for the three models, a branch on the code,
    compiled once and called, not inlined: one kernel for every row, whatever its model,
    in about 5 s of CPU where a kernel for the paper's models (f inlined) took 9 s and one
    for the translational absorbers 5 s more.  The price: a DOP853 run takes 10-20 % longer
    (the stages call f; inlining this f instead is slower still)."""
    cf, model = args
    if model == LOCKED:
        eta_dd, q_dd = eom_locked(y[0], y[1], y[4], y[5], cf[C_ZETA], cf[C_CD], cf[C_CL],
                                  cf[C_LAM], cf[C_OM], cf[C_A0])
        out[0], out[1], out[2], out[3], out[4], out[5] = y[1], eta_dd, 0.0, 0.0, y[5], q_dd
    elif model == TRANSLATIONAL:
        eta_dd, xi_dd, q_dd = eom_translational(y[0], y[1], y[2], y[3], y[4], y[5], cf[C_A],
                                                cf[C_ZETA], cf[C_CD], cf[C_CL], cf[C_DA], cf[C_K1],
                                                cf[C_K3], cf[C_LAM], cf[C_OM], cf[C_A0])
        out[0], out[1], out[2], out[3], out[4], out[5] = y[1], eta_dd, y[3], xi_dd, y[5], q_dd
    else:
        eta_dd, theta_dd, q_dd = eom_nes(y[0], y[1], y[2], y[3], y[4], y[5], cf[C_A], cf[C_RR],
                                         cf[C_ZETA], cf[C_CD], cf[C_CL], cf[C_ZT], cf[C_LAM],
                                         cf[C_OM], cf[C_A0])
        out[0], out[1], out[2], out[3], out[4], out[5] = y[1], eta_dd, y[3], theta_dd, y[5], q_dd


@njit(cache=True, inline="always", error_model="numpy")
def _rms(x, scale):
    """Root mean square of x / scale (scipy's norm of a scaled error)."""
    s = 0.0
    for i in range(x.shape[0]):
        s += (x[i] / scale[i]) ** 2
    return math.sqrt(s / x.shape[0])


@njit(cache=True, inline="always", error_model="numpy")
def accept_step(y, y_new, K):
    """Accept a step: y = y_new, and its last stage f(y_new) becomes the next step's first
    (K[0] = K[N_STAGES]).  Element by element: a slice assignment compiles numba's
    shape-mismatch error path with it, about 3 s of compile time for the two kernels."""
    for i in range(y.shape[0]):
        y[i] = y_new[i]
        K[0, i] = K[N_STAGES, i]


def _make_stages(f):
    """The compiled Runge-Kutta stages of DOP853 for ``f`` (see :func:`make_dop853`)."""

    @njit_as(f"stages_{f.__name__}", cache=True, error_model="numpy")
    def stages(y, h, args, K, ytmp, first, stop):
        """Stages first .. stop - 1 from y, step h, into K (tableau rows of ``_A``)."""
        for s in range(first, stop):
            for i in range(y.shape[0]):
                acc = 0.0
                for m in range(s):
                    acc += _A[s, m] * K[m, i]
                ytmp[i] = y[i] + h * acc
            f(ytmp, args, K[s])

    return stages


def _make_initial_step(f):
    """The compiled first-step selection for ``f`` (see :func:`make_dop853`)."""

    @njit_as(f"initial_step_{f.__name__}", cache=True, error_model="numpy")
    def initial_step(y0, f0, args, t_span, rtol, atol):
        """First step size [tau] from y0, f0 = f(y0), for an integration over t_span."""
        n = y0.shape[0]
        scale = np.empty(n)
        for i in range(n):
            scale[i] = atol + abs(y0[i]) * rtol
        d0, d1 = _rms(y0, scale), _rms(f0, scale)
        h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
        h0 = min(h0, t_span)
        y1 = np.empty(n)
        for i in range(n):
            y1[i] = y0[i] + h0 * f0[i]
        f1 = np.empty(n)
        f(y1, args, f1)
        for i in range(n):
            f1[i] -= f0[i]
        d2 = _rms(f1, scale) / h0
        if d1 <= 1e-15 and d2 <= 1e-15:
            h1 = max(1e-6, h0 * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** (1.0 / (ERROR_ORDER + 1))
        return min(100.0 * h0, h1, t_span)

    return initial_step


def _make_step(f, stages, reset_h_abs: bool):
    """The compiled DOP853 step with error control for ``f`` and its ``stages`` (see
    :func:`make_dop853`)."""

    @njit_as(f"step_{f.__name__}", cache=True, error_model="numpy")
    def step(y, t, h_abs, t_bound, args, rtol, atol, K, y_new, ytmp, n_tried):
        """DOP853 steps from (t, y) of size h_abs, shrunk after each rejection, until
        one is accepted: scipy's tableau, error norm and step-size control.

        A step never passes t_bound: it is min(t + h_abs, t_bound) - t.  ``K``
        (at least ``N_STAGES + 1`` = 13 rows of y's length) holds f(y) in row 0
        on entry, which is not written; after an accepted step rows 1 .. 11 hold
        its stages and row 12 f(y_new) (with row 0: what the dense output needs).
        ``y_new`` receives the new state; ``ytmp`` is scratch.  ``n_tried``
        counts the steps tried (accepted and rejected) so far.

        The size proposed for the next step is the factor times h_abs (reset to
        |t_new - t| first if ``reset_h_abs``).

        Returns
        -------
        tuple
            (t_new, h, h_abs, n_tried, ok): the new tau, the step taken, the size
            proposed for the next step [tau], the updated count; ``ok`` is False
            (t_new = t) if the step size fell below 10 ulp of t or the count
            passed ``MAX_STEPS``.
        """
        n = y.shape[0]
        expo = -1.0 / (ERROR_ORDER + 1)
        min_step = 10.0 * (np.nextafter(t, math.inf) - t)
        h_abs = max(h_abs, min_step)
        rejected = False
        while True:
            n_tried += 1
            if h_abs < min_step or n_tried > MAX_STEPS:
                return t, 0.0, h_abs, n_tried, False
            t_new = min(t + h_abs, t_bound)
            h = t_new - t
            if reset_h_abs:
                h_abs = abs(h)
            stages(y, h, args, K, ytmp, 1, N_STAGES)
            for i in range(n):
                acc = 0.0
                for m in range(N_STAGES):
                    acc += _B[m] * K[m, i]
                y_new[i] = y[i] + h * acc
            f(y_new, args, K[N_STAGES])
            e5 = 0.0
            e3 = 0.0
            for i in range(n):
                scale = atol + max(abs(y[i]), abs(y_new[i])) * rtol
                s5 = 0.0
                s3 = 0.0
                for m in range(N_STAGES + 1):
                    s5 += _E5[m] * K[m, i]
                    s3 += _E3[m] * K[m, i]
                e5 += (s5 / scale) ** 2
                e3 += (s3 / scale) ** 2
            if e5 == 0.0 and e3 == 0.0:
                err = 0.0
            else:
                err = abs(h) * e5 / math.sqrt((e5 + 0.01 * e3) * n)
            if err < 1.0:
                factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err ** expo)
                if rejected:
                    factor = min(1.0, factor)
                return t_new, h, h_abs * factor, n_tried, True
            # rejected (a non-finite error estimate counts as the largest rejection)
            h_abs *= max(MIN_FACTOR, SAFETY * err ** expo) if err < math.inf else MIN_FACTOR
            rejected = True

    return step


def make_dop853(f, reset_h_abs: bool):
    """DOP853 for the right-hand side ``f``, compiled: ``(initial_step, step, stages)``.

    ``f(y, args, out)`` writes dy/dtau at the state ``y`` into ``out`` (the system
    is autonomous: no tau argument); ``args``, any value numba can pass, goes to
    it untouched.  One set is made per right-hand side, ``f`` a compile-time
    constant in each function (the way :func:`vivnes.numerics.integrate._make_step` makes
    the RK4 stepper), which the compiler inlines if ``f`` is ``inline="always"``.

    * ``initial_step(y0, f0, args, t_span, rtol, atol)``: the first step size
      (Hairer et al. Sec. II.4, scipy's ``select_initial_step`` for an error
      estimator of order ``ERROR_ORDER``) from y0 with f0 = f(y0), at most t_span;
    * ``step(y, t, h_abs, t_bound, args, rtol, atol, K, y_new, ytmp, n_tried)``:
      DOP853 steps tried from (t, y) until one is accepted (see its docstring);
      :func:`accept_step` then moves the state on;
    * ``stages(y, h, args, K, ytmp, first, stop)``: Runge-Kutta stages first ..
      stop - 1 of the step of size h from y into the rows of K (rows 0 .. first - 1
      given): 1 .. 11 for the step, 13 .. 15 for the dense output.

    ``reset_h_abs``: after computing t_new = min(t + h_abs, t_bound), set h_abs
    to |t_new - t| before the step-size factor multiplies it, as scipy does
    (True); or multiply the h_abs that was tried (False, :func:`simulate_dop853`'s
    convention).  The two differ by the rounding of t + h_abs, and after a step
    cut short by t_bound; on a chaotic orbit that is enough to part the
    trajectories, so each caller keeps the convention its results were made with.

    numba's cache key of a closure holds a pickle of ``f`` with a per-process
    id, so these never load from numba's cache themselves: call them from
    module-level ``cache=True`` functions, whose cached code contains theirs.
    """
    stages = _make_stages(f)
    return _make_initial_step(f), _make_step(f, stages, reset_h_abs), stages


_initial_step, _step, _stages = make_dop853(_f, reset_h_abs=False)


@njit(cache=True, inline="always", error_model="numpy")
def _dense_coefficients(y, y_new, h, K, F):
    """The rows of F, the 7th-order dense output of the accepted step of size h from y
    to y_new, from its 16 stages K (scipy's ``Dop853DenseOutput``)."""
    for i in range(y.shape[0]):
        dy = y_new[i] - y[i]
        F[0, i] = dy
        F[1, i] = h * K[0, i] - dy
        F[2, i] = 2.0 * dy - h * (K[N_STAGES, i] + K[0, i])
        for p in range(4):
            acc = 0.0
            for m in range(_N_EXT):
                acc += _D[p, m] * K[m, i]
            F[3 + p, i] = h * acc


@njit(cache=True, inline="always", error_model="numpy")
def _dense_state(F, y, x, z):
    """The dense output at the fraction x of the step (0: y) into z."""
    for i in range(y.shape[0]):
        v = 0.0
        for p in range(_N_INTERP - 1, -1, -1):
            v += F[p, i]
            v *= x if (_N_INTERP - 1 - p) % 2 == 0 else 1.0 - x
        z[i] = v + y[i]


@njit(cache=True, inline="always", error_model="numpy")
def _out_of_range(y, bound):
    """Has the state left the trusted range (theta: where sincos is valid)?"""
    bad = not (abs(y[2]) <= REDUCE_MAX)
    for i in (0, 1, 3, 4, 5):
        bad = bad or not (abs(y[i]) < bound)
    return bad


@njit(cache=True, error_model="numpy")
def _add(A, y, args, inv_n, first):
    """Add the sample y (a 6-state) of a row to the sums of lane 0 of A; ``args = (cf, model)``
    as for :func:`_f` (the energies of a translational absorber's, or of the rotational NES's
    coordinates, a locked row's included)."""
    cf, model = args
    if model == TRANSLATIONAL:
        e_lo, e_abs = energies_translational(y[0], y[1], y[2], y[3], cf[C_A], cf[C_K1], cf[C_K3])
    else:
        sn, cs = sincos(y[2])
        e_lo, e_abs = energies(y[0], y[1], sn, cs, y[3], cf[C_A], cf[C_RR])
    add_sample(A, 0, y[0], y[2], y[3], e_lo, e_abs, inv_n, first)
    add_power(A, 0, damper_power(y[3], cf[C_DAMP]), fluid_power(y[1], y[4], cf[C_CD], cf[C_CL]))


@njit(cache=True, error_model="numpy")
def _trajectory(r, cf, y_init, dt, n_steps, i_perm, model, rtol, atol, bound, A, peaks, final):
    """Integrate row r (of the model code ``model``) from tau = 0 to n_steps dt, sampling the
    grid k dt by dense output into the sums A (lane 0) and peaks[r].  Returns the number of
    steps tried.

    The counts start as ``np.int64(0)``, not the literal 0: numba would compile their callee
    once for the literal and again for the int64 it unifies to (about 2 s for the step).  The stage
    ranges stay literals: the stages unrolled over their constant bounds run faster."""
    n = 6
    args = (cf, model)
    K = np.zeros((_N_EXT, n))
    y = y_init.copy()
    y_new = np.empty(n)
    z = np.empty(n)
    ytmp = np.empty(n)
    F = np.empty((_N_INTERP, n))
    t_end = n_steps * dt
    _f(y, args, K[0])
    h_abs = _initial_step(y, K[0], args, t_end, rtol, atol)
    n_acc = 0.0
    if i_perm == 0:  # sample 0: the initial state
        n_acc += 1.0
        _add(A, y, args, 1.0 / n_acc, n_acc == 1.0)  # as below: one signature, one compile
    eta_m1, eta_m2 = y[0], math.nan
    npk = np.int64(0)
    lane = np.int64(0)  # lane 0 of A, an int64 as the RK4 kernels' (one add_peak for both)
    k = 1  # next grid sample
    t = 0.0
    n_taken = np.int64(0)
    failed = False
    while k <= n_steps:
        t_new, h, h_abs, n_taken, ok = _step(y, t, h_abs, t_end, args, rtol, atol, K, y_new, ytmp,
                                             n_taken)
        if not ok:
            failed = True
            break
        if k * dt <= t_new:  # dense output on the accepted step [t, t_new]: three more stages
            _stages(y, h, args, K, ytmp, N_STAGES + 1, _N_EXT)
            _dense_coefficients(y, y_new, h, K, F)
            while k <= n_steps and k * dt <= t_new:
                _dense_state(F, y, (k * dt - t) / h, z)
                if k >= i_perm:
                    n_acc += 1.0
                    _add(A, z, args, 1.0 / n_acc, n_acc == 1.0)
                # sample k - 1 is a maximum if it and both its neighbours are permanent
                if k - 2 >= i_perm and is_peak(eta_m2, eta_m1, z[0]):
                    npk = add_peak(A, lane, peaks, r, npk, eta_m1)
                eta_m2, eta_m1 = eta_m1, z[0]
                k += 1
        t = t_new
        accept_step(y, y_new, K)
        if _out_of_range(y, bound):
            failed = True
            break
    if failed:
        A[TAU_BLOWUP * LANES] = t
    for i in range(n):
        final[r, i] = y[i]
    A[N_SAMPLES * LANES] = n_acc
    A[N_PEAKS * LANES] = npk
    return n_taken


@njit(cache=True, nogil=True, error_model="numpy")
def _integrate(coef, y_init, dt, n_steps, i_perm, model, rtol, atol, bound, acc, peaks, final,
               n_taken, first, stride):
    """Rows ``first, first + stride, ...``, each of its own model (``model``: the codes of
    :func:`~vivnes.numerics.summary.model_of`): one thread's share, see
    :func:`vivnes.numerics.integrate.run_threaded`."""
    for r in range(first, coef.shape[0], stride):
        A = np.empty(NACC * LANES)
        init_acc(A)
        n_taken[r] = _trajectory(r, coef[r], y_init[r], dt[r], n_steps[r], i_perm[r], model[r],
                                 rtol, atol, bound, A, peaks, final)
        for c in range(NACC):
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
        :func:`vivnes.numerics.integrate.simulate` defines them (``lyapunov`` is NaN);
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
    model = np.array([model_of(p, bool(k)) for p, k in zip(plist, lk)], dtype=np.int64)
    coef = np.stack([coefficients(p) for p in plist])
    grid = np.array([steps(p) for p in plist], dtype=np.int64).reshape(n, 2)
    dt = np.array([p.dt for p in plist], dtype=np.float64)
    y_init = initial_state_array(plist, initial_states, "simulate_dop853")
    acc = np.empty((n, NACC))
    peaks = np.full((n, max_peaks), np.nan)
    final = np.empty((n, 6))
    n_taken = np.zeros(n, dtype=np.int64)
    run_threaded(_integrate, n, coef, y_init, dt, grid[:, 0].copy(), grid[:, 1].copy(), model,
                 float(rtol), float(atol), float(blowup_bound), acc, peaks, final, n_taken)
    res = batch_result(acc, peaks, final, lk, False, row_dt=dt)
    res.n_steps = n_taken
    return res


__all__ = ["simulate_dop853", "make_dop853", "accept_step", "N_STAGES", "SAFETY", "MIN_FACTOR", "MAX_FACTOR",
           "MAX_STEPS"]
