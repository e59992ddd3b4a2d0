"""Batched fixed-step RK4 integrator (the paper's method), compiled with numba.

One call, :func:`simulate`, integrates N parameter sets in parallel over the
available cores; each trajectory runs entirely in compiled code, with no
Python work per step.  It always returns the *summary* of every trajectory
(:mod:`vivnes.numerics.summary`: the running sums the metrics need, accumulated over the
permanent regime tau >= tau_permanent) and, with ``record=True``, also the full
states on the Delta-tau grid.  A 10,000-point sweep in summary mode holds only O(N) numbers
plus at most ``max_peaks`` eta maxima per trajectory.

A trajectory whose state becomes non-finite, or exceeds ``blowup_bound`` in
absolute value (theta excepted: it grows without bound during rotation), is
stopped and flagged with the tau at which it happened (``tau_blowup``); its
metrics are NaN *and* ``blew_up`` is True, so a blow-up never passes as a
NaN amplitude.

Chaos indicator: with ``lyapunov=True`` each NES trajectory carries a shadow
trajectory started ``lyap_d0`` away; the separation is renormalised every
``lyap_renorm`` steps (Benettin et al. 1980) and the logarithmic growth
accumulated over the permanent regime gives the largest Lyapunov exponent
[1 / unit tau].  Locked baselines carry no shadow (their exponent is NaN).

Absorbers (docs/model.md §16): the rotational NES of the paper, the linear TMD and the
cubic NES, in one call.  The kernel is written once: its steppers are built per model
(rotational NES, locked baseline, translational absorber: :func:`_make_step`), the model a
compile-time constant of each, so the lane loops hold no branch on it; a block integrator
(:func:`_make_run_block`) serves the paper's two models, choosing between their steppers
once per step, and another the translational absorbers, a kernel of its own
(:func:`_integrate_translational_blocks`) compiled only when a run has such rows.

How it is fast: trajectories that share dt, the grid and the model run in blocks of up to
``LANES`` lanes, advanced in lockstep by one thread (blocks in parallel), so the lane loop
of a step is a SIMD loop (AVX2 on x86: 4 lanes per instruction; 8 with AVX-512; two
instructions per operation, see :mod:`vivnes.jit.target`), and so is the loop that adds a
sample to the sums and tests it for a maximum of eta (:func:`_make_accumulate`; the
rotational NES does it in its stepper's loop).  One stepper per model serves the transient,
the permanent regime and the Lyapunov shadow (the rotational NES has a second, which adds
the samples too), which keeps the compile short; so does leaving the inlining of the pure
functions the lane loops call (the right-hand sides, the energies, the blow-up test) to
LLVM (:func:`vivnes.jit.target.rk4_compile_options`) rather than to numba.  Arithmetic is plain
IEEE (no fastmath, no contraction into FMA), so a trajectory's result does not depend on
the batch it runs in, bit for bit.
"""
from __future__ import annotations

import math
import time
from typing import Sequence

import numpy as np

from vivnes.numerics.grid import sample_index
from vivnes.model.equations import (damper_power, energies, energies_translational, eom_locked, eom_nes,
                    eom_translational, fluid_power)
from vivnes.model.params import STATE_NAMES, Parameters
from vivnes.numerics.summary import (C_A, C_A0, C_CD, C_CL, C_DA, C_DAMP, C_K1, C_K3, C_LAM, C_OM, C_RR,
                      C_ZETA, C_ZT, LANES, LYAP, LYAP_T, N_PEAKS, N_SAMPLES, NACC, NCOEF, ROTATIONAL,
                      TAU_BLOWUP, TRANSLATIONAL, BatchResult, add_peak, add_power, add_sample,
                      batch_result, coefficients, concat, init_acc, is_peak, model_of)
# numba as vivnes.jit.target configured it
from vivnes.jit.target import (njit, njit_as, numba, rk4_compile_options)
from vivnes.jit.trig import REDUCE_MAX, sincos

# A block's per-lane arrays are flat, row r of lane j at r * LANES + j (the layout of
# vivnes.numerics.summary's accumulators): with that compile-time row stride LLVM sees one array
# per pointer group and vectorises the lane loop (with 2-D arrays, whose row stride is a
# run-time value, it gave up on the accumulating step: too many groups to check for
# aliasing).
LANE_QUANTUM = 16  # a block's width is a multiple of this (the SIMD loop's width)
PAD_FROM = 3  # blocks of this many rows or more are padded to a multiple of LANE_QUANTUM


_threads = max(1, int(numba.config.NUMBA_NUM_THREADS))  # threads of a simulate() call


def set_threads(n: int) -> int:
    """Run the integrators on ``n`` threads (a Snakemake job's ``threads``).

    ``n`` is clipped to [1, numba.config.NUMBA_NUM_THREADS] (the cores numba sees);
    returns the number set.  The default is all of them.
    """
    global _threads
    _threads = max(1, min(int(n), numba.config.NUMBA_NUM_THREADS))
    return _threads


#: CPU seconds (the process's, every thread) this process spent in the compiled kernels
#: (``run``: :func:`run_threaded`) and in loading or compiling them (``load``:
#: :func:`compiled`), for ``tools/process_times.py``'s split of a build's CPU.
KERNEL_SECONDS = {"run": 0.0, "load": 0.0}


def run_threaded(kernel, n_items: int, *args) -> None:
    """Call the compiled, GIL-free ``kernel(*args, first, stride)`` on the threads of
    :func:`set_threads`, thread i taking items i, i + stride, ... of ``n_items``; its CPU
    seconds are added to :data:`KERNEL_SECONDS` ``["run"]``.

    Threads instead of numba's ``prange``: the kernel compiles as a plain loop (a parfor
    about doubles the compile time), and since every item writes only its own rows the
    result does not depend on the number of threads.
    """
    t0 = time.process_time()
    try:
        k = min(_threads, n_items)
        if k <= 1:
            kernel(*args, 0, 1)
            return
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(k) as pool:
            for f in [pool.submit(kernel, *args, i, k) for i in range(k)]:
                f.result()
    finally:
        KERNEL_SECONDS["run"] += time.process_time() - t0


@njit(cache=True, error_model="numpy")
def _f_nes(y0, y1, y2, y3, y4, y5, cf, j):
    """d/dtau of the 6-state of lane j with the NES free: Eq. (2)."""
    eta_dd, theta_dd, q_dd = eom_nes(y0, y1, y2, y3, y4, y5, cf[C_A * LANES + j],
                                     cf[C_RR * LANES + j], cf[C_ZETA * LANES + j],
                                     cf[C_CD * LANES + j], cf[C_CL * LANES + j],
                                     cf[C_ZT * LANES + j], cf[C_LAM * LANES + j],
                                     cf[C_OM * LANES + j], cf[C_A0 * LANES + j])
    return y1, eta_dd, y3, theta_dd, y5, q_dd


@njit(cache=True, error_model="numpy")
def _f_locked(y0, y1, y2, y3, y4, y5, cf, j):
    """d/dtau of the 6-state of lane j with the absorber locked (x frozen)."""
    eta_dd, q_dd = eom_locked(y0, y1, y4, y5, cf[C_ZETA * LANES + j], cf[C_CD * LANES + j],
                              cf[C_CL * LANES + j], cf[C_LAM * LANES + j],
                              cf[C_OM * LANES + j], cf[C_A0 * LANES + j])
    return y1, eta_dd, 0.0, 0.0, y5, q_dd


@njit(cache=True, error_model="numpy")
def _f_translational(y0, y1, y2, y3, y4, y5, cf, j):
    """d/dtau of the 6-state of lane j with a translational absorber (TMD or cubic NES)."""
    eta_dd, xi_dd, q_dd = eom_translational(y0, y1, y2, y3, y4, y5, cf[C_A * LANES + j],
                                            cf[C_ZETA * LANES + j], cf[C_CD * LANES + j],
                                            cf[C_CL * LANES + j], cf[C_DA * LANES + j],
                                            cf[C_K1 * LANES + j], cf[C_K3 * LANES + j],
                                            cf[C_LAM * LANES + j], cf[C_OM * LANES + j],
                                            cf[C_A0 * LANES + j])
    return y1, eta_dd, y3, xi_dd, y5, q_dd


@njit(cache=True, error_model="numpy")
def _e_nes(y0, y1, y2, y3, sn, cs, cf, j):
    """(E_LO, E_NES) of lane j's state, sin and cos of theta given."""
    return energies(y0, y1, sn, cs, y3, cf[C_A * LANES + j], cf[C_RR * LANES + j])


@njit(cache=True, error_model="numpy")
def _e_translational(y0, y1, y2, y3, sn, cs, cf, j):
    """(E_LO, E_abs) of lane j's state with a translational absorber (sn, cs unused)."""
    return energies_translational(y0, y1, y2, y3, cf[C_A * LANES + j], cf[C_K1 * LANES + j],
                                  cf[C_K3 * LANES + j])


@njit(cache=True, error_model="numpy")
def _bad(y0, y1, y2, y3, y4, y5, bound):
    """Has a state left the trusted range?  "not (|x| < bound)" is also true for NaN;
    theta must stay where sincos is valid (scalars in: no array reference counting
    in the per-lane loop)."""
    return (not (abs(y0) < bound)) | (not (abs(y1) < bound)) | (not (abs(y2) <= REDUCE_MAX)) \
        | (not (abs(y3) < bound)) | (not (abs(y4) < bound)) | (not (abs(y5) < bound))


# Rows of a block's coefficient array cf beyond vivnes.numerics.summary's: sin and cos of the
# initial theta (the locked model's theta for good).  Rows of its scratch array S (flat
# like Y): eta one and two samples back, and whether the sample before the last was a
# maximum (1.0) or not (0.0).  Few arrays: every pair of arrays that a vector loop writes
# and reads costs a run-time overlap check, and LLVM gives up beyond 8.
C_SIN, C_COS = NCOEF, NCOEF + 1
NCF = NCOEF + 2
S_ETA1, S_ETA2, S_MAX = range(3)
NSCRATCH = 3


def _make_add_lane(model: str, energy, theta: str):
    """The compiled addition of one lane's sample for the energy function ``energy``
    (inlined where it is called): the state goes to the sums A and is tested for the
    maximum of eta it closes.  ``theta`` says where sin and cos of x come from:
    ``"state"`` (the rotational NES: sincos of x), ``"frozen"`` (the locked baseline: theta
    never changes, rows C_SIN, C_COS of cf hold them) or ``"none"`` (a translational
    absorber, whose energies need none)."""
    frozen, from_state = theta == "frozen", theta == "state"  # compile-time constants

    @njit_as(f"add_lane_{model}", cache=True, inline="always", error_model="numpy")
    def add_lane(A, cf, S, j, y0, y1, y2, y3, y4, inv_n, first):
        """Add lane j's state (sample m; q' is not needed) to the sums A; mark in S's row
        S_MAX whether the lane's previous sample (m - 1, in row S_ETA1; m - 2 in S_ETA2)
        was a maximum of eta (:func:`vivnes.numerics.summary.is_peak`) and move those rows on.
        Returns 1 if it was, else 0.  Branch-free, so that a loop over lanes vectorises."""
        if frozen:
            sn, cs = cf[C_SIN * LANES + j], cf[C_COS * LANES + j]
        elif from_state:
            sn, cs = sincos(y2)
        else:
            sn, cs = 0.0, 1.0
        e_lo, e_abs = energy(y0, y1, y2, y3, sn, cs, cf, j)
        add_sample(A, j, y0, y2, y3, e_lo, e_abs, inv_n, first)
        add_power(A, j, damper_power(y3, cf[C_DAMP * LANES + j]),
                  fluid_power(y1, y4, cf[C_CD * LANES + j], cf[C_CL * LANES + j]))
        eta_1, eta_2 = S[S_ETA1 * LANES + j], S[S_ETA2 * LANES + j]
        pk = is_peak(eta_2, eta_1, y0)
        S[S_MAX * LANES + j] = 1.0 if pk else 0.0
        S[S_ETA2 * LANES + j] = eta_1
        S[S_ETA1 * LANES + j] = y0
        return 1 if pk else 0

    return add_lane


def _make_accumulate(model: str, add_lane):
    """The compiled accumulation of a sample, ``add_lane`` (:func:`_make_add_lane`) in one
    SIMD loop over a block's lanes."""

    @njit_as(f"accumulate_{model}", cache=True, error_model="numpy")
    def accumulate(A, Y, cf, S, inv_n, first, L):
        """Add the current states of lanes 0..L-1 (:func:`_make_add_lane`); returns how
        many lanes' previous samples were maxima of eta."""
        n_max = 0
        for j in range(L):
            n_max += add_lane(A, cf, S, j, Y[j], Y[1 * LANES + j], Y[2 * LANES + j], Y[3 * LANES + j],
                              Y[4 * LANES + j], inv_n, first)
        return n_max

    return accumulate


def _make_step(model: str, f, add_lane, fused: bool):
    """A compiled RK4 stepper for the derivative ``f`` (one per model and mode, so the lane
    loop has no branch and LLVM vectorises it across lanes).  Every lane does the textbook
    step ``y + h/6 (k1 + 2 (k2 + k3) + k4)`` in plain IEEE arithmetic, whatever the batch.

    ``fused`` (the rotational NES's permanent regime): the same loop first adds each lane's
    current state, the sample before the step, with ``add_lane`` (:func:`_make_add_lane`).
    That state is also the step's first stage, so sin and cos of its theta, which the sums
    need, are the ones stage one computes: the same pure arithmetic on the same value in one
    loop body, and LLVM keeps one copy (4 sincos per lane step, not 5).  The other models
    need no sincos for their sums, and add them in a loop of their own (one stepper fewer
    to compile).
    """

    @njit_as(f"rk4_step_{model}" + ("_fused" if fused else ""), cache=True, error_model="numpy")
    def rk4_step(Y, cf, h, L, bound, A, S, inv_n, first):
        """One classical 4th-order Runge-Kutta step of size h for lanes 0..L-1 of Y, in
        place.  Returns how many lanes left the trusted range (:func:`_bad`) with it and
        (``fused``) how many lanes' previous samples were maxima of eta."""
        hh = 0.5 * h
        s = h / 6.0
        n_bad = 0
        n_max = 0
        for j in range(L):
            y0, y1, y2 = Y[j], Y[1 * LANES + j], Y[2 * LANES + j]
            y3, y4, y5 = Y[3 * LANES + j], Y[4 * LANES + j], Y[5 * LANES + j]
            if fused:
                n_max += add_lane(A, cf, S, j, y0, y1, y2, y3, y4, inv_n, first)
            a0, a1, a2, a3, a4, a5 = f(y0, y1, y2, y3, y4, y5, cf, j)
            b0, b1, b2, b3, b4, b5 = f(y0 + hh * a0, y1 + hh * a1, y2 + hh * a2, y3 + hh * a3,
                                       y4 + hh * a4, y5 + hh * a5, cf, j)
            c0, c1, c2, c3, c4, c5 = f(y0 + hh * b0, y1 + hh * b1, y2 + hh * b2, y3 + hh * b3,
                                       y4 + hh * b4, y5 + hh * b5, cf, j)
            d0, d1, d2, d3, d4, d5 = f(y0 + h * c0, y1 + h * c1, y2 + h * c2, y3 + h * c3,
                                       y4 + h * c4, y5 + h * c5, cf, j)
            z0 = y0 + s * (a0 + 2.0 * (b0 + c0) + d0)
            z1 = y1 + s * (a1 + 2.0 * (b1 + c1) + d1)
            z2 = y2 + s * (a2 + 2.0 * (b2 + c2) + d2)
            z3 = y3 + s * (a3 + 2.0 * (b3 + c3) + d3)
            z4 = y4 + s * (a4 + 2.0 * (b4 + c4) + d4)
            z5 = y5 + s * (a5 + 2.0 * (b5 + c5) + d5)
            Y[j], Y[1 * LANES + j], Y[2 * LANES + j] = z0, z1, z2
            Y[3 * LANES + j], Y[4 * LANES + j], Y[5 * LANES + j] = z3, z4, z5
            n_bad += 1 if _bad(z0, z1, z2, z3, z4, z5, bound) else 0
        return n_bad, n_max

    return rk4_step


@njit(cache=True, error_model="numpy")
def _load_block(rows, coef, y_init, shadow, d0, rec, record):
    """The flat per-lane arrays of a block: coefficients cf, states Y, shadow states Ys
    (displaced d0 along (1, ..., 1) / sqrt(6); empty without ``shadow``), cf's rows
    C_SIN, C_COS set to sin and cos of the initial theta.  With ``record``, the initial
    states are sample 0 of rec."""
    L = rows.shape[0]
    cf = np.zeros(NCF * LANES)
    Y = np.zeros(6 * LANES)
    Ys = np.zeros(6 * LANES if shadow else 0)
    e = d0 / math.sqrt(6.0)
    for j in range(L):
        r = rows[j]
        for i in range(NCOEF):
            cf[i * LANES + j] = coef[r, i]
        for i in range(6):
            Y[i * LANES + j] = y_init[r, i]
            if shadow:
                Ys[i * LANES + j] = y_init[r, i] + e
    for j in range(L):
        cf[C_SIN * LANES + j], cf[C_COS * LANES + j] = sincos(Y[2 * LANES + j])
        if record:
            for i in range(6):
                rec[rows[j], 0, i] = Y[i * LANES + j]
    return cf, Y, Ys


@njit(cache=True, error_model="numpy")
def _stop_blown(Y, Ys, shadow, alive, A, final, rows, tau, L, bound):
    """Stop the live lanes whose state left the trusted range at tau: flag them, keep
    their last state in ``final`` and zero them (a dead lane's arithmetic stays finite,
    and it is never counted again)."""
    for j in range(L):
        if alive[j] and _bad(Y[j], Y[LANES + j], Y[2 * LANES + j], Y[3 * LANES + j],
                             Y[4 * LANES + j], Y[5 * LANES + j], bound):
            alive[j] = False
            A[TAU_BLOWUP * LANES + j] = tau
            for i in range(6):
                final[rows[j], i] = Y[i * LANES + j]
                Y[i * LANES + j] = 0.0
                if shadow:
                    Ys[i * LANES + j] = 0.0


@njit(cache=True, error_model="numpy")
def _record(rec, rows, k, Y, alive, L):
    """Store sample k of the live lanes in rec."""
    for j in range(L):
        if alive[j]:
            for i in range(6):
                rec[rows[j], k, i] = Y[i * LANES + j]


@njit(cache=True, error_model="numpy")
def _renormalise(Y, Ys, A, L, d0, span, count):
    """Bring each shadow back to distance d0 from its trajectory along their separation,
    adding log(separation / d0) over ``span`` [tau] to the Lyapunov sums if ``count``.
    A degenerate separation (zero or not finite) restarts the shadow and counts no growth."""
    for j in range(L):
        dist = 0.0
        for i in range(6):
            dist += (Ys[i * LANES + j] - Y[i * LANES + j]) ** 2
        dist = math.sqrt(dist)
        if not (dist > 0.0 and dist < math.inf):
            dist = d0
        if count:
            A[LYAP * LANES + j] += math.log(dist / d0)
            A[LYAP_T * LANES + j] += span
        f = d0 / dist
        for i in range(6):
            Ys[i * LANES + j] = Y[i * LANES + j] + f * (Ys[i * LANES + j] - Y[i * LANES + j])


@njit(cache=True, error_model="numpy")
def _add_peaks(A, peaks, rows, S, alive, npk, L):
    """Record the maxima of eta that the last accumulation marked (S's rows S_MAX, S_ETA2)
    in the live lanes."""
    for j in range(L):
        if S[S_MAX * LANES + j] != 0.0 and alive[j]:
            npk[j] = add_peak(A, j, peaks, rows[j], npk[j], S[S_ETA2 * LANES + j])


@njit(cache=True, error_model="numpy")
def _store_block(rows, A, Y, alive, npk, n_acc, acc, final, L):
    """Write the block's counts, sums and live final states to the rows of acc, final
    (lanes that repeat a row, the padding, write the same values again: harmless)."""
    for j in range(L):
        r = rows[j]
        A[N_SAMPLES * LANES + j] = n_acc
        A[N_PEAKS * LANES + j] = npk[j]
        if alive[j]:
            for i in range(6):
                final[r, i] = Y[i * LANES + j]
    for j in range(L):
        for c in range(NACC):
            acc[rows[j], c] = A[c * LANES + j]


def _make_advance(name: str, step, step_fused, accumulate):
    """The compiled sample and step of a block at sample k of a model (inlined where it is
    called): with ``step_fused`` (the rotational NES) its fused stepper adds the permanent
    samples, the last by a step of a copy of the states that is dropped (one step per block,
    and one compiled function fewer: about 1 s of the compile); else ``accumulate`` adds
    them before ``step`` steps."""
    fused = step_fused is not None  # compile-time: the branch not taken is dropped (and its None)

    @njit_as(f"advance_{name}", cache=True, inline="always", error_model="numpy")
    def advance(Y, cf, h, L, bound, A, S, n_acc, permanent, last):
        """Add sample k (if ``permanent``) and step to k + 1 (unless ``last``); returns how
        many lanes left the trusted range and how many previous samples were maxima of eta."""
        n_bad, n_max = 0, 0
        if fused:
            if permanent:
                n_bad, n_max = step_fused(Y.copy() if last else Y, cf, h, L, bound, A, S,
                                          1.0 / n_acc, n_acc == 1.0)
                n_bad = 0 if last else n_bad
            elif not last:
                n_bad, _ = step(Y, cf, h, L, bound, A, S, 0.0, False)
        else:
            if permanent:
                n_max = accumulate(A, Y, cf, S, 1.0 / n_acc, n_acc == 1.0, L)
            if not last:
                n_bad, _ = step(Y, cf, h, L, bound, A, S, 0.0, False)
        return n_bad, n_max

    return advance


def _make_run_block(name: str, step, advance, advance_locked=None):
    """The compiled integration of one block: ``step``, the model's RK4 stepper
    (:func:`_make_step`, which also steps the Lyapunov shadow), and ``advance``, its sample
    and step (:func:`_make_advance`).  With ``advance_locked``, the locked baseline's, the
    same kernel also integrates locked blocks (chosen by its argument ``lock``): one function
    compiled for the paper's two models, not two, about 2 s of the compile.  Which functions
    it calls is fixed when it compiles; the model is a branch per step, none in the lane
    loops.

    Numba-inlined into its kernel's entry point (:func:`_integrate_blocks`), which calls it
    once: one function fewer that LLVM optimises and emits with everything it inlines (with
    the helpers below, the paper's compile 0.73 of what it was and the translational
    absorbers' 0.55: docs/performance.md, "The compile jobs").
    Its rare paths (:func:`_load_block`, :func:`_stop_blown`, :func:`_record`,
    :func:`_renormalise`, :func:`_add_peaks`, :func:`_store_block`) are compiled functions of
    their own instead, which LLVM still inlines (:func:`vivnes.jit.target.rk4_compile_options`):
    the same types in both kernels, so the translational absorbers' compile job loads the
    paper's from the cache instead of typing them again (``tests/test_kernel_sharing.py``)."""
    # a compile-time constant: without a locked part, numba drops the branch that calls it
    # (advance_locked is None there; were the branch kept, compiling would fail, loudly)
    with_locked = advance_locked is not None

    @njit_as(f"run_block_{name}", cache=True, inline="always", error_model="numpy")
    def run_block(rows, coef, y_init, h, n_steps, i_perm, bound, lyap_on, d0, renorm,
                  acc, peaks, final, rec, record, lock):
        """Integrate the trajectories ``rows`` (one block: they share h, n_steps, i_perm
        and the model, the locked baseline if ``lock``) in lockstep.  With ``lyap_on``
        (and not ``lock``: a locked baseline needs no chaos indicator), the lanes of ``Ys``
        carry the shadow trajectories of those of ``Y`` for the Lyapunov exponent.

        Sample k (the state at tau = k h) enters the sums when k >= i_perm, before (or,
        for the rotational NES, with) the step that leaves it (:func:`_make_advance`);
        sample k - 1 is a maximum of eta once it and both its neighbours are permanent.
        """
        L = rows.shape[0]
        shadow = lyap_on and not lock
        cf, Y, Ys = _load_block(rows, coef, y_init, shadow, d0, rec, record)
        A = np.empty(NACC * LANES)
        init_acc(A)
        S = np.full(NSCRATCH * LANES, math.nan)  # no samples back yet
        alive = np.ones(L, dtype=np.bool_)
        npk = np.zeros(L, dtype=np.int64)
        n_acc = 0.0
        # the per-step code is written out here or in the model's advance (numba-inlined); only
        # rare paths are helpers (compiled apart, inlined by LLVM).  An inlined helper with array
        # arguments called on every step once cost about 2 % of the kernel's time; the advance
        # measured no cost
        for k in range(n_steps + 1):
            permanent, last = k >= i_perm, k == n_steps
            n_acc += 1.0 if permanent else 0.0
            if with_locked and lock:
                n_bad, n_max = advance_locked(Y, cf, h, L, bound, A, S, n_acc, permanent, last)
            else:
                n_bad, n_max = advance(Y, cf, h, L, bound, A, S, n_acc, permanent, last)
            if n_max > 0 and k - 2 >= i_perm:  # (the lanes stopped before this step are not alive)
                _add_peaks(A, peaks, rows, S, alive, npk, L)
            if last:
                break
            if shadow:
                step(Ys, cf, h, L, bound, A, S, 0.0, False)
            if n_bad > 0:
                _stop_blown(Y, Ys, shadow, alive, A, final, rows, (k + 1) * h, L, bound)
            if record:
                _record(rec, rows, k + 1, Y, alive, L)
            if shadow and (k + 1) % renorm == 0:
                _renormalise(Y, Ys, A, L, d0, renorm * h, k + 1 >= i_perm + renorm)
        _store_block(rows, A, Y, alive, npk, n_acc, acc, final, L)

    return run_block


def _parts(model: str, f, energy, theta: str, fused: bool) -> tuple:
    """(step, advance) of one model (:func:`_make_step`, :func:`_make_advance`), ``fused``
    or not; ``model`` names its kernels (:func:`vivnes.jit.target.njit_as`: a name per model,
    never one shared by another model's kernel in numba's cache)."""
    add_lane = _make_add_lane(model, energy, theta)
    step = _make_step(model, f, add_lane, False)
    if fused:
        return step, _make_advance(model, step, _make_step(model, f, add_lane, True), None)
    return step, _make_advance(model, step, None, _make_accumulate(model, add_lane))


#: the paper's models in one kernel: the rotational NES, and (``lock``) the locked baseline
_run_paper = _make_run_block("rotational_locked", *_parts("rotational", _f_nes, _e_nes, "state", True),
                             _parts("locked", _f_locked, _e_nes, "frozen", False)[1])
_run_translational = _make_run_block(
    "translational", *_parts("translational", _f_translational, _e_translational, "none", False))


@njit(cache=True, nogil=True, error_model="numpy")
def _integrate_blocks(blocks, widths, coef, y_init, h, n_steps, i_perm, model, bound, lyap_on,
                      d0, renorm, acc, peaks, final, rec, record, first, stride):
    """Blocks first, first + stride, ... of the paper's models, rotational NES and locked
    baseline (one thread's share, see :func:`run_threaded`)."""
    for b in range(first, blocks.shape[0], stride):
        _run_paper(blocks[b, :widths[b]], coef, y_init, h[b], n_steps[b], i_perm[b], bound, lyap_on, d0,
                   renorm, acc, peaks, final, rec, record, model[b] != ROTATIONAL)


@njit(cache=True, nogil=True, error_model="numpy")
def _integrate_translational_blocks(blocks, widths, coef, y_init, h, n_steps, i_perm, model, bound,
                                    lyap_on, d0, renorm, acc, peaks, final, rec, record, first, stride):
    """Blocks first, first + stride, ... of the translational absorbers (TMD, cubic NES): a
    kernel of its own, compiled only by a run that has such rows, so that the paper's
    runs do not pay its compile time (``model`` is there for the common signature)."""
    for b in range(first, blocks.shape[0], stride):
        _run_translational(blocks[b, :widths[b]], coef, y_init, h[b], n_steps[b], i_perm[b], bound,
                           lyap_on, d0, renorm, acc, peaks, final, rec, record, False)


def compiled(kernel, args: tuple) -> None:
    """Compile ``kernel`` for the types of ``args`` (or load it from numba's cache) with the
    RK4 kernels' LLVM options (:func:`vivnes.jit.target.rk4_compile_options`: the lane loops'
    calls inlined, two vectors per operation), running nothing: its
    blocks from the first after the last; a no-op once this process has that
    specialisation (so that no call compiles one outside the block)."""
    call = (*args, len(args[0]), 1)
    if tuple(numba.typeof(a) for a in call) not in kernel.signatures:
        t0 = time.process_time()
        with rk4_compile_options():
            kernel(*call)
        KERNEL_SECONDS["load"] += time.process_time() - t0


def _blocks(keys: list[tuple]) -> tuple[np.ndarray, np.ndarray]:
    """Group row indices by key (the rows of one block share h, n_steps, i_perm and
    the model) into blocks of at most LANES rows; a block of PAD_FROM rows or more is
    padded with its last row to a multiple of LANE_QUANTUM, 16: the width of the kernels'
    vector loop on AVX-512, two iterations of it on AVX2 (:data:`vivnes.jit.target.FORCED_WIDTH`;
    a block of 3 rows or more would otherwise run its remainder lane by lane, and one 16-lane
    iteration costs about as much as two or three lanes alone).  Returns (blocks, widths)."""
    groups: dict[tuple, list[int]] = {}
    for i, key in enumerate(keys):
        groups.setdefault(key, []).append(i)
    rows, widths = [], []
    for idx in groups.values():
        for s in range(0, len(idx), LANES):
            blk = idx[s:s + LANES]
            # one or two rows run as they are (no padding work); more are padded to a
            # multiple of the SIMD loop's width
            width = len(blk) if len(blk) < PAD_FROM else -(-len(blk) // LANE_QUANTUM) * LANE_QUANTUM
            rows.append(blk + [blk[-1]] * (LANES - len(blk)))
            widths.append(width)
    return np.array(rows, dtype=np.int64), np.array(widths, dtype=np.int64)


def initial_state_array(plist: Sequence[Parameters], initial_states, who: str) -> np.ndarray:
    """The (N, 6) starting states: the parameters' own, or ``initial_states`` (checked finite)."""
    if initial_states is None:
        return np.array([p.initial_state for p in plist], dtype=np.float64)
    y_init = np.ascontiguousarray(initial_states, dtype=np.float64)
    if y_init.shape != (len(plist), 6) or not np.isfinite(y_init).all():
        raise ValueError(f"{who}: initial_states must be a finite ({len(plist)}, 6) array")
    return y_init


def steps(p: Parameters) -> tuple[int, int]:
    """(n_steps, i_perm): number of RK4 steps and index of the first permanent sample.

    The grid is tau_k = k dt, k = 0..n_steps, with n_steps the first k reaching
    tau_end and the permanent regime the samples with tau_k >= tau_permanent
    (:func:`vivnes.numerics.grid.sample_index`).
    """
    return sample_index(p.tau_end, p.dt), sample_index(p.tau_permanent, p.dt)


def _parameter_list(params: Parameters | Sequence[Parameters]) -> list[Parameters]:
    """``params`` as a non-empty list of :class:`Parameters`, or a TypeError / ValueError."""
    if isinstance(params, Parameters):
        return [params]
    if isinstance(params, (str, bytes, dict)) or not hasattr(params, "__iter__"):
        raise TypeError(f"simulate: params must be a Parameters or a sequence of Parameters, "
                        f"not {type(params).__name__}")
    plist = list(params)
    for i, p in enumerate(plist):
        if not isinstance(p, Parameters):
            raise TypeError(f"simulate: params[{i}] is a {type(p).__name__}, not a Parameters")
    if not plist:
        raise ValueError("simulate: no parameter sets given")
    return plist


def _block_plan(plist: list[Parameters], lk: np.ndarray):
    """The rows' blocks of lanes (rows of one step, grid and model) and each block's step
    Delta-tau, number of steps, first permanent step and model; and every row's grid key."""
    grid = [steps(p) for p in plist]
    models = [model_of(p, bool(lock)) for p, lock in zip(plist, lk)]
    keys = [(p.dt, g[0], g[1], m) for p, g, m in zip(plist, grid, models)]
    blocks, widths = _blocks(keys)
    first = blocks[:, 0]
    h = np.array([plist[i].dt for i in first], dtype=np.float64)
    n_steps = np.array([grid[i][0] for i in first], dtype=np.int64)
    i_perm = np.array([grid[i][1] for i in first], dtype=np.int64)
    return keys, blocks, widths, h, n_steps, i_perm, np.array(models, dtype=np.int64)[first]


def simulate(params: Parameters | Sequence[Parameters], *, locked: bool | Sequence[bool] = False,
             record: bool = False, lyapunov: bool = False, max_peaks: int = 512,
             blowup_bound: float = 1e6, lyap_d0: float = 1e-8, lyap_renorm: int = 10,
             initial_states: np.ndarray | None = None) -> BatchResult:
    """Integrate one or many parameter sets with RK4 in one compiled, parallel call.

    The paper's method (docs/model.md §7.1): classical fourth-order Runge-Kutta on a fixed
    grid of step Delta-tau in the dimensionless time tau = omega t, of the equations of
    motion of :mod:`vivnes.model.equations` (the rotational NES, paper Eq. 2; the locked
    baseline; the TMD and the cubic NES).  Each row's numbers are the same bit for bit
    whatever batch, thread count or vector width it runs in.

    Parameters
    ----------
    params : Parameters or sequence of Parameters, length N
        The parameter sets; each row may differ in every field, Delta-tau and tau_end
        included.
    locked : bool or sequence of bool, length N, default False
        Per row (or for all), integrate the locked baseline instead (the absorber attached
        but unable to move; the same for every absorber: rows of different absorbers run
        in blocks of their own, but locked rows share one kernel).
    record : bool, default False
        Keep the full states on the Delta-tau grid; all rows must then share dt and
        tau_end.  Memory: N * (n_steps + 1) * 6 * 8 bytes.
    lyapunov : bool, default False
        Also estimate the largest Lyapunov exponent [1/tau] of the absorber rows (about
        doubles their cost; locked rows never carry the shadow trajectory).
    max_peaks : int, default 512
        How many maxima of eta over the permanent regime to keep per row (all are counted).
    blowup_bound : float, default 1e6
        A state component beyond this in magnitude counts as blow-up [-].
    lyap_d0 : float, default 1e-8
        Initial separation of the shadow trajectory [-].
    lyap_renorm : int, default 10
        Steps between renormalisations of the separation.
    initial_states : ndarray of shape (N, 6), optional
        Starting states (eta, eta', theta or xi, theta' or xi', q, q') overriding the
        parameters' own (used by continuation sweeps).

    Returns
    -------
    BatchResult
        Per row: A = sqrt(2) std(eta) over tau >= tau_permanent [-] (A/D), the mean
        energies by k D^2 and the absorber's energy share [%], the dissipated share of the
        fluid's work [%], the maxima of eta (``peaks``, shape (N, max_peaks), NaN-padded)
        and their count, the final state (N, 6), ``blew_up`` and ``tau_blowup``, the
        Lyapunov exponent (NaN unless ``lyapunov``), and with ``record`` the states
        (N, n_steps + 1, 6) on the grid ``tau``.

    Raises
    ------
    TypeError
        ``params`` is not a Parameters or a sequence of them.
    ValueError
        No parameter sets; ``max_peaks`` or ``lyap_renorm`` below 1, ``blowup_bound`` or
        ``lyap_d0`` not positive; ``record`` with rows of different dt or tau_end.

    References
    ----------
    Placeres Araujo, da Silva, Marques, *Passive control of vortex-induced vibrations with
    a rotational nonlinear energy sink* (the model and the method); Facchinetti, de Langre,
    Biolley (2004), *J. Fluids Struct.* 19, 123-140 (the wake oscillator).

    Examples
    --------
    >>> from vivnes import Parameters, simulate
    >>> res = simulate([Parameters(m_r=0.1, r_r=0.05, zeta_theta=0.05, U=u) for u in (1.3, 1.4)])
    >>> res.A.shape
    (2,)
    """
    plist = _parameter_list(params)
    n = len(plist)
    lk = np.broadcast_to(np.asarray(locked, dtype=bool), (n,))
    if max_peaks < 1 or lyap_renorm < 1 or not blowup_bound > 0 or not lyap_d0 > 0:
        raise ValueError("simulate: max_peaks, lyap_renorm must be >= 1; blowup_bound, lyap_d0 > 0")
    coef = np.stack([coefficients(p) for p in plist])
    keys, blocks, widths, h, n_steps, i_perm, blk_model = _block_plan(plist, lk)
    y_init = initial_state_array(plist, initial_states, "simulate")
    if record and len(set(k[:2] for k in keys)) != 1:
        raise ValueError("simulate(record=True): all parameter sets must share dt and tau_end")
    rec = np.full((n, int(n_steps[0]) + 1, 6), np.nan) if record else np.empty((1, 1, 6))
    acc = np.empty((n, NACC))
    peaks = np.full((n, max_peaks), np.nan)
    final = np.empty((n, 6))
    tr = blk_model == TRANSLATIONAL
    for kernel, sel in ((_integrate_blocks, ~tr), (_integrate_translational_blocks, tr)):
        if sel.any():
            args = (blocks[sel], widths[sel], coef, y_init, h[sel], n_steps[sel], i_perm[sel],
                    blk_model[sel], float(blowup_bound), bool(lyapunov), float(lyap_d0),
                    int(lyap_renorm), acc, peaks, final, rec, bool(record))
            compiled(kernel, args)
            run_threaded(kernel, int(sel.sum()), *args)
    row_dt = np.array([p.dt for p in plist], dtype=np.float64)
    if not record:
        return batch_result(acc, peaks, final, lk.copy(), lyapunov, row_dt=row_dt)
    return batch_result(acc, peaks, final, lk.copy(), lyapunov, rec, plist[0].dt, row_dt=row_dt)


__all__ = ["BatchResult", "simulate", "concat", "steps", "coefficients", "set_threads", "STATE_NAMES"]
