"""Benchmark: ``python -m vivnes.bench [--n 1000] [--n-ref 3] [--seed 0] [--repeat 3]``.

Integrates ``n`` random (m_r, r_r) designs at the paper's settings (tau 2000,
Delta-tau 0.1, zeta_theta 0.1, U at Omega = 1 for each m_r) in summary mode
with the batched RK4 integrator, and, in the same run, the same designs with
two peers: a plain numba RK4 as a researcher fluent in numba would write it
(:func:`peer_amplitudes`: one trajectory per ``prange`` iteration, the six
states as scalar locals, libm ``math.sin``/``math.cos``, only A computed), and
a sample of ``n_ref`` with ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6) and
a numpy right-hand side, the way a first script would.  Prints trajectories
per second (median of ``repeat`` timings) and the ratios (the one against solve_ivp is
labelled for what it is: another method at another accuracy).

Then the kernel table: RK4 steps per second per thread (lane steps of the
trajectories, the Lyapunov shadow's not counted, over the CPU seconds of the call, so
a thread waiting for a core is not charged) for each kernel (rotational NES, locked
baseline, TMD, cubic NES) and mode (summary, with the Lyapunov shadow, recording every
state), medians of ``repeat``; the recording mode on at most 64 designs (its states
take 8 bytes x 6 x 20,001 per design).  The first call of each kernel and mode (numba
compiles it, or loads it from the cache) is timed apart, in CPU seconds: run with an
empty ``NUMBA_CACHE_DIR`` to measure compiling; so is that of the reference kernels
(DOP853 and the tangent-linear ones, :func:`reference_first_calls`).

Last, the machine's ceiling (:func:`machine_peak`): additions and multiplications per
second on one core, in a loop of independent 512-bit (AVX-512) or 256-bit operations
(8 independent chains per element), and divisions per second likewise (in thread CPU
time, like the kernels; the fastest of ``repeat``); with the count of operations per
lane step of each kernel and mode (:data:`LOOP_OPS`), the steps per second the arithmetic
alone would allow, and the fraction of it each reaches, one line per kernel and mode:
``<kernel> <mode>: <rate> M steps/s per thread, <pct> % of the ceiling``.
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from vivnes.numerics.grid import sample_index
from vivnes.numerics.integrate import coefficients, simulate
from vivnes.numerics.dop853 import simulate_dop853
from vivnes.numerics.lyapunov import tangent_lyapunov
from vivnes.model.params import Parameters, U_at_Omega
from vivnes.jit.target import njit, prange


def numpy_rhs(p: Parameters):
    """Eq. (2) written directly with numpy, as a first script would have it."""
    a, r_r, zeta, c_d, c_l = p.a, p.r_r, p.zeta, p.c_d, p.c_l
    zt, lam, Om, A0 = p.zeta_theta, p.lam, p.Omega, p.A0

    def f(tau, y):
        eta, eta_d, th, th_d, q, q_d = y
        s, c = np.sin(th), np.cos(th)
        M = np.array([[1.0, -a * r_r * s], [-s / r_r, 1.0]])
        F = np.array([-(2 * zeta + c_d) * eta_d - eta + c_l * q + a * r_r * th_d ** 2 * c,
                      -2 * zt * th_d])
        eta_dd, th_dd = np.linalg.solve(M, F)
        q_dd = -lam * Om * (q ** 2 - 1) * q_d - Om ** 2 * q + A0 * eta_dd
        return np.array([eta_d, eta_dd, th_d, th_dd, q_d, q_dd])

    return f


@njit(cache=True)
def _peer_rhs(eta, eta_d, th, th_d, q, q_d, a, r_r, zeta, c_d, c_l, zt, lam, Om, A0):
    """Eq. (2) with libm sin/cos, scalars in and out."""
    s, c = math.sin(th), math.cos(th)
    f_eta = -(2.0 * zeta + c_d) * eta_d - eta + c_l * q + a * r_r * th_d * th_d * c
    f_th = -2.0 * zt * th_d
    eta_dd = (f_eta + a * r_r * s * f_th) / (1.0 - a * s * s)
    th_dd = f_th + s * eta_dd / r_r
    q_dd = -lam * Om * (q * q - 1.0) * q_d - Om * Om * q + A0 * eta_dd
    return eta_d, eta_dd, th_d, th_dd, q_d, q_dd


@njit(cache=True, parallel=True)
def peer_amplitudes(coef, y_init, h, n_steps, i_perm):
    """A = sqrt(2) std(eta) over the samples k >= i_perm of RK4 with step h [-],
    one trajectory per prange iteration (coef rows as
    :func:`vivnes.numerics.integrate.coefficients`, y_init rows the initial states)."""
    n = coef.shape[0]
    out = np.empty(n)
    for r in prange(n):
        a, r_r, zeta, c_d, c_l = coef[r, 0], coef[r, 1], coef[r, 2], coef[r, 3], coef[r, 4]
        zt, lam, Om, A0 = coef[r, 5], coef[r, 6], coef[r, 7], coef[r, 8]
        y0, y1, y2, y3, y4, y5 = (y_init[r, 0], y_init[r, 1], y_init[r, 2], y_init[r, 3],
                                  y_init[r, 4], y_init[r, 5])
        cnt, mean, m2 = 0, 0.0, 0.0
        for k in range(n_steps + 1):
            if k >= i_perm:
                cnt += 1
                d = y0 - mean
                mean += d / cnt
                m2 += d * (y0 - mean)
            if k == n_steps:
                break
            k0, k1, k2, k3, k4, k5 = _peer_rhs(y0, y1, y2, y3, y4, y5, a, r_r, zeta, c_d, c_l,
                                               zt, lam, Om, A0)
            l0, l1, l2, l3, l4, l5 = _peer_rhs(y0 + 0.5 * h * k0, y1 + 0.5 * h * k1,
                                               y2 + 0.5 * h * k2, y3 + 0.5 * h * k3,
                                               y4 + 0.5 * h * k4, y5 + 0.5 * h * k5,
                                               a, r_r, zeta, c_d, c_l, zt, lam, Om, A0)
            m0, m1, m2_, m3, m4, m5 = _peer_rhs(y0 + 0.5 * h * l0, y1 + 0.5 * h * l1,
                                                y2 + 0.5 * h * l2, y3 + 0.5 * h * l3,
                                                y4 + 0.5 * h * l4, y5 + 0.5 * h * l5,
                                                a, r_r, zeta, c_d, c_l, zt, lam, Om, A0)
            n0, n1, n2, n3, n4, n5 = _peer_rhs(y0 + h * m0, y1 + h * m1, y2 + h * m2_,
                                               y3 + h * m3, y4 + h * m4, y5 + h * m5,
                                               a, r_r, zeta, c_d, c_l, zt, lam, Om, A0)
            y0 += h / 6.0 * (k0 + 2.0 * l0 + 2.0 * m0 + n0)
            y1 += h / 6.0 * (k1 + 2.0 * l1 + 2.0 * m1 + n1)
            y2 += h / 6.0 * (k2 + 2.0 * l2 + 2.0 * m2_ + n2)
            y3 += h / 6.0 * (k3 + 2.0 * l3 + 2.0 * m3 + n3)
            y4 += h / 6.0 * (k4 + 2.0 * l4 + 2.0 * m4 + n4)
            y5 += h / 6.0 * (k5 + 2.0 * l5 + 2.0 * m5 + n5)
        out[r] = math.sqrt(2.0 * m2 / cnt)
    return out


#: Vector operations per lane step in each RK4 kernel's compiled loops, as (additions,
#: subtractions and multiplications; divisions and square roots): the ``vaddpd``/``vsubpd``/
#: ``vmulpd`` and ``vdivpd``/``vsqrtpd`` of the loop, 8 lanes an iteration on AVX2, divided
#: out (numba's ``inspect_asm()`` inside :func:`vivnes.jit.target.rk4_compile_options`, fresh
#: cache; docs/performance.md).  ``step``: the RK4 step; ``fused``: the rotational NES's step
#: that also adds the sample to the sums (the permanent regime); ``sample``: the other models'
#: accumulation of a sample, a loop of its own; ``renormalise``: the Lyapunov shadow's
#: renormalisation, every ``lyap_renorm`` steps.  Besides these, conversions, comparisons,
#: logic and blends (about 60 a lane step for the rotational NES) compete for the same ports.
LOOP_OPS = {
    "rotational": {"step": (406, 8), "fused": (448, 9)},
    "locked": {"step": (102, 0), "sample": (43, 1)},
    "tmd": {"step": (165, 4), "sample": (47, 1)},
    "cubic": {"step": (165, 4), "sample": (47, 1)},  # the same compiled loops as the TMD
    "renormalise": (31, 3),
}
LYAP_RENORM = 10  # simulate's default lyap_renorm, which kernel_table uses


def lane_step_ops(kernel: str, mode: str, permanent: float) -> tuple[float, float]:
    """(additions and multiplications, divisions) per counted lane step of ``kernel`` in
    ``mode`` (:data:`MODES`), with the share ``permanent`` of the steps in the permanent regime
    (:data:`LOOP_OPS`): with the Lyapunov shadow (every kernel but the locked baseline's) a
    second step and the renormalisation; recording adds stores, no arithmetic."""
    loops = LOOP_OPS[kernel]
    if kernel == "rotational":
        ops = [(1.0 - permanent) * p + permanent * f for p, f in zip(loops["step"], loops["fused"])]
    else:
        ops = [p + permanent * a for p, a in zip(loops["step"], loops["sample"])]
    if mode == "lyapunov" and kernel != "locked":
        ops = [o + p + r / LYAP_RENORM for o, p, r in zip(ops, loops["step"], LOOP_OPS["renormalise"])]
    return ops[0], ops[1]


def ceiling(add_mul: float, div: float, ops: tuple[float, float]) -> float:
    """Lane steps per second that ``add_mul`` additions and multiplications and ``div``
    divisions per second allow a kernel of ``ops`` (:func:`lane_step_ops`) [1/s]."""
    return min(add_mul / ops[0], div / ops[1] if ops[1] > 0 else math.inf)


@njit(cache=True, error_model="numpy")
def _add_mul_probe(x, out, reps):
    """95 additions and multiplications per element: 8 independent chains (4 of
    multiplications, 4 of additions) of 11 operations each, and their sum.  Elements are
    independent, and so are the chains within one: the core has independent work to fill
    its pipelines while each result is pending.  One chain per element times the
    operations' latency, not the core's throughput (the probe read 1.6 times too low
    with one, paired on an AVX2 EPYC).  A lower bound of the core's peak: more chains
    were no faster [-]."""
    for _ in range(reps):
        for i in range(x.shape[0]):
            v = x[i]
            m0, m1, m2, m3 = v * 1.0001, v * 1.0002, v * 0.9999, v * 0.9998
            a0, a1, a2, a3 = v + 0.5, v + 0.25, v + 0.125, v + 0.0625
            for _k in range(10):
                m0, m1, m2, m3 = m0 * v, m1 * v, m2 * v, m3 * v
                a0, a1, a2, a3 = a0 + 0.5, a1 + 0.25, a2 + 0.125, a3 + 0.0625
            out[i] = ((m0 + m1) + (m2 + m3)) + ((a0 + a1) + (a2 + a3))


#: Additions and multiplications per element of :func:`_add_mul_probe`.
ADD_MUL_PROBE_OPS = 95


@njit(cache=True, error_model="numpy")
def _div_probe(x, out, reps):
    """One division per element, elements independent [-].  NumPy's error model, as the
    kernels': Python's checks each divisor for zero, and the loop is not vectorised (the
    probe read 4 times too low with it, paired on an AVX2 EPYC)."""
    for _ in range(reps):
        for i in range(x.shape[0]):
            out[i] = 1.5 / x[i]


def machine_peak(repeat: int = 3) -> tuple[float, float]:
    """(additions and multiplications per second, divisions per second) on one core:
    independent operations on 512 doubles (they stay in the L1 cache), the fastest of
    ``repeat`` timings of each probe (10-20 ms each on an AVX2 EPYC) [1/s].

    Timed in the CPU time of the calling thread (``time.thread_time``), the clock the
    kernel table charges the kernels by: on a shared machine a wall-clock timing also
    counts the time the thread waited for a core, and read a ceiling up to 3 times too
    low, which the kernel then "exceeded".  The fastest timing, not the median: a
    ceiling is the most the machine was seen to do."""
    x = np.linspace(0.05, 0.1, 512)
    out = np.empty_like(x)
    rates = []
    for probe, ops, reps in ((_add_mul_probe, ADD_MUL_PROBE_OPS, 10_000), (_div_probe, 1, 40_000)):
        probe(x, out, 1)
        times = []
        for _ in range(repeat):
            t0 = time.thread_time()
            probe(x, out, reps)
            times.append(time.thread_time() - t0)
        rates.append(ops * x.shape[0] * reps / max(min(times), 1e-9))
    return rates[0], rates[1]


def print_peak(rate: dict, peak: dict, ps: list[Parameters], repeat: int) -> None:
    """The machine's ceiling and each kernel's fraction of it, one line per kernel and mode:
    ``<kernel> <mode>: <rate> M steps/s per thread, <pct> % of the ceiling``; ``peak``: for
    each kernel and mode, the probe (:func:`machine_peak`) timed right after its rate, whose
    ceiling its fraction is of (a change of the machine's speed within the run hits both)."""
    p = ps[0]
    permanent = 1.0 - sample_index(p.tau_permanent, p.dt) / sample_index(p.tau_end, p.dt)
    add_mul, div = (sorted(v[i] for v in peak.values()) for i in (0, 1))
    print(f"machine, one core: {add_mul[0] / 1e9:.1f}-{add_mul[-1] / 1e9:.1f} G additions and "
          f"multiplications per s, {div[0] / 1e9:.2f}-{div[-1] / 1e9:.2f} G divisions per s "
          f"(independent operations, thread CPU time, fastest of {repeat}, timed beside each kernel "
          "and mode)")
    ops = lane_step_ops("rotational", "summary", permanent)
    print(f"ceilings: each kernel's operations per lane step (rotational NES, summary mode: "
          f"{ops[0]:.0f} additions and multiplications, {ops[1]:.1f} divisions; {permanent:.0%} "
          f"of the steps in the permanent regime) at the rates timed beside it")
    for kernel in KERNELS:
        for mode in MODES:
            top = ceiling(*peak[kernel, mode], lane_step_ops(kernel, mode, permanent))
            print(f"{kernel} {mode}: {rate[kernel, mode] / 1e6:.1f} M steps/s per thread, "
                  f"{100.0 * rate[kernel, mode] / top:.0f} % of the ceiling")


def run_peer(ps: list[Parameters]) -> np.ndarray:
    """:func:`peer_amplitudes` of parameter sets sharing dt, tau_end, tau_permanent."""
    p = ps[0]
    coef = np.stack([coefficients(q) for q in ps])
    y_init = np.array([q.initial_state for q in ps], dtype=np.float64)
    return peer_amplitudes(coef, y_init, p.dt, sample_index(p.tau_end, p.dt),
                           sample_index(p.tau_permanent, p.dt))


def _median_time(f, repeat: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def designs(n: int, seed: int) -> list[Parameters]:
    rng = np.random.default_rng(seed)
    m_r = rng.uniform(0.01, 0.3, n)
    r_r = rng.uniform(0.05, 0.5, n)
    return [Parameters(m_r=float(m), r_r=float(r), zeta_theta=0.1, U=U_at_Omega(1.0, m_r=float(m)))
            for m, r in zip(m_r, r_r)]


KERNELS = ("rotational", "locked", "tmd", "cubic")
MODES = ("summary", "lyapunov", "record")
N_RECORD = 64  # designs of the recording mode (memory: 8 x 6 x (n_steps + 1) bytes each)


def kernel_designs(ps: list[Parameters], kernel: str) -> tuple[list[Parameters], dict]:
    """The designs ``ps`` as rows of ``kernel`` (the TMD tuned to the cylinder, a cubic NES
    of moderate stiffness), and the keywords of :func:`simulate` that select it."""
    if kernel == "locked":
        return ps, {"locked": True}
    if kernel == "tmd":
        return [p.replace(absorber="tmd", f=1.0, zeta_a=0.05) for p in ps], {}
    if kernel == "cubic":
        return [p.replace(absorber="cubic", zeta_a=0.05, kappa=1.0) for p in ps], {}
    return ps, {}


def _cpu_time(f) -> float:
    t0 = time.process_time()
    f()
    return time.process_time() - t0


def kernel_table(ps: list[Parameters], repeat: int) -> tuple[dict, dict, dict]:
    """({(kernel, mode): steps per second per thread}, {(kernel, mode): first call [CPU s]},
    {(kernel, mode): the machine's peak, :func:`machine_peak`, timed right after its rate})
    for :data:`KERNELS` x :data:`MODES` (the locked baseline carries no shadow: its
    Lyapunov mode is its summary mode)."""
    rate, first, peak = {}, {}, {}
    for kernel in KERNELS:
        rows, kw = kernel_designs(ps, kernel)
        for mode in MODES:
            sel = rows[:N_RECORD] if mode == "record" else rows
            opts = {**kw, "lyapunov": mode == "lyapunov", "record": mode == "record"}
            first[kernel, mode] = _cpu_time(lambda: simulate(sel[:1], **opts))
            n_steps = sum(sample_index(p.tau_end, p.dt) for p in sel)
            rate[kernel, mode] = n_steps / float(np.median([_cpu_time(lambda: simulate(sel, **opts))
                                                            for _ in range(repeat)]))
            peak[kernel, mode] = machine_peak(repeat)
    return rate, first, peak


def reference_first_calls() -> dict:
    """{kernel: CPU seconds of its first call} for the reference kernels: the adaptive
    DOP853 (one kernel for every model) and the tangent-linear Lyapunov kernels along a
    DOP853 and an RK4 trajectory (compiled or loaded from the cache)."""
    p = Parameters(tau_end=2.0, tau_permanent=1.0)
    return {"DOP853": _cpu_time(lambda: simulate_dop853(p)),
            "tangent-linear (DOP853)": _cpu_time(lambda: tangent_lyapunov(p)),
            "tangent-linear (RK4)": _cpu_time(lambda: tangent_lyapunov(p, trajectory="rk4"))}


def print_kernel_table(rate: dict, first: dict, repeat: int) -> None:
    print(f"RK4 kernels: million steps per second per thread (CPU time, median of {repeat}); "
          f"first call [CPU s]")
    print(f"  {'kernel':<11}" + "".join(f"{m:>10}" for m in MODES) + "   first call: "
          + " ".join(f"{m:>8}" for m in MODES))
    for kernel in KERNELS:
        print(f"  {kernel:<11}" + "".join(f"{rate[kernel, m] / 1e6:10.1f}" for m in MODES) + "   "
              + " " * 12 + " ".join(f"{first[kernel, m]:8.2f}" for m in MODES))
    print(f"  first calls in all: {sum(first.values()):.2f} CPU s")
    ref = reference_first_calls()
    print("reference kernels, first call [CPU s]: "
          + ", ".join(f"{k} {v:.2f}" for k, v in ref.items())
          + f"; with the RK4 kernels' {sum(first.values()) + sum(ref.values()):.2f}")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m vivnes.bench", description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=1000, help="designs for the batched integrator")
    ap.add_argument("--n-ref", type=int, default=3, help="designs for solve_ivp (slow; 0: skip it)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=3, help="timings per integrator (median)")
    args = ap.parse_args(argv)
    for name, low in (("n", 1), ("n_ref", 0), ("repeat", 1)):
        if getattr(args, name) < low:
            ap.error(f"--{name.replace('_', '-')} = {getattr(args, name)}: allowed >= {low}")
    args.n_ref = min(args.n_ref, args.n)
    ps = designs(args.n, args.seed)
    table = kernel_table(ps, args.repeat)  # first: it times each kernel's first call
    t0 = time.perf_counter()
    simulate(ps[:1])
    simulate(ps[:1], lyapunov=True)
    run_peer(ps[:1])
    t_first = time.perf_counter() - t0
    # interleaved so that a change in the machine's load hits both alike
    t_batch, t_peer, t_lyap = [], [], []
    for _ in range(args.repeat):
        t, r = _median_time(lambda: simulate(ps), 1)
        t_batch.append(t)
        t, A_peer = _median_time(lambda: run_peer(ps), 1)
        t_peer.append(t)
        t_lyap.append(_median_time(lambda: simulate(ps, lyapunov=True), 1)[0])
    assert not r.blew_up.any()
    tb, tp, tl = (float(np.median(x)) for x in (t_batch, t_peer, t_lyap))
    rel = np.abs(A_peer / r.A - 1.0)
    t0 = time.perf_counter()
    for p in ps[: args.n_ref]:
        solve_ivp(numpy_rhs(p), (0.0, p.tau_end), p.initial_state, method="RK45", rtol=1e-6)
    t_ref = (time.perf_counter() - t0) / args.n_ref if args.n_ref else None
    rate, rate_peer = args.n / tb, args.n / tp
    print(f"first calls (the peer compiled or loaded; the batched kernels': see the table): {t_first:.2f} s")
    print(f"batched RK4, summary mode: {args.n} trajectories in {tb:.3f} s "
          f"= {rate:.0f} trajectories/s (median of {args.repeat})")
    print(f"  with the Lyapunov shadow (classifier on): {args.n / tl:.0f} trajectories/s")
    print(f"plain numba RK4 peer (prange per trajectory, scalar states, libm sin/cos, A only): "
          f"{tp:.3f} s = {rate_peer:.0f} trajectories/s (median of {args.repeat})")
    print(f"  batched / peer: {rate / rate_peer:.2f}x; peer A vs batched A: median relative "
          f"difference {np.median(rel):.1e} (libm vs vivnes.jit.trig sin/cos; chaotic rows diverge)")
    if t_ref is not None:
        print(f"solve_ivp RK45 rtol 1e-6, numpy rhs: {t_ref:.2f} s per trajectory "
              f"= {1 / t_ref:.3f} trajectories/s (mean of {args.n_ref})")
        print(f"batched RK4 (fixed step dtau {ps[0].dt:g}) / solve_ivp (RK45, adaptive, rtol 1e-6), "
              f"trajectories per second: {rate * t_ref:.0f}x; different methods at different "
              "accuracies, not a speed-up at equal accuracy")
    print_kernel_table(*table[:2], args.repeat)
    print_peak(table[0], table[2], ps, args.repeat)


if __name__ == "__main__":
    main()
