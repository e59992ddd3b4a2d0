"""The machine numba compiles vivnes's kernels for: full-width vectors on AVX-512 CPUs,
and two vectors per operation in the RK4 kernels (on AVX-512 and on AVX2).

Every module of vivnes that compiles code takes ``njit`` from here, so that this
module runs before numba builds its code generator.  What it changes: on a CPU with
AVX-512, LLVM's tuning for that CPU prefers 256-bit vectors (a guard against the
clock drop of early AVX-512 chips), so the RK4 lane loop would run 4 lanes per
instruction where the CPU holds 8.  Turning that preference off (the LLVM feature
``-prefer-256-bit``, passed to numba as ``NUMBA_CPU_FEATURES`` = the host's features
plus that one) puts 8 lanes in each vector instruction; the kernel spends its time in
those instructions, so it runs faster on CPUs whose 512-bit units keep their clock
(compare ``python -m vivnes.bench`` with ``VIVNES_PREFER_256=1 python -m vivnes.bench``).

Results do not change: the arithmetic is plain IEEE (no fast-math, no FMA
contraction), and a wider vector only puts more lanes in one instruction, each lane
doing the same operations in the same order; ``tests/test_integrator.py`` checks
batched against one-at-a-time, bit for bit.  numba's cache key holds the feature
string, so kernels cached under one setting are never loaded under the other.

Left alone: a CPU without AVX-512 (or whose features LLVM cannot read); a
``NUMBA_CPU_FEATURES`` or ``NUMBA_CPU_NAME`` the user set (e.g. ``generic`` for portable
code); ``NUMBA_ENABLE_AVX=0``; and ``VIVNES_PREFER_256=1`` keeps LLVM's default.  The
variable set here is inherited by child processes, which then keep it (so a child's
``VIVNES_PREFER_256`` has no effect: set it before the parent starts).  If numba compiled
anything before this module ran, its code generator is fixed already and this changes
nothing (``tests/test_integrator.py`` checks what the code generator really uses).

The RK4 kernels are then compiled 16 lanes wide, two 512-bit instructions per operation
(:func:`rk4_compile_options`, LLVM options set only while they compile, which also let
LLVM inline the calls of their lane loops).  On a CPU with AVX2 but not AVX-512, where
numba compiles for the host's own features (nothing is set here), they are compiled 8
lanes wide, two 256-bit instructions per operation (:func:`forced_width`): the same
numbers, and a little faster (docs/performance.md).  There is no switch for that width:
numba's cache key (the host's CPU and features) is the same with and without it, so a
switch would load kernels compiled under the other setting.
"""
from __future__ import annotations

import os
import sys
import tempfile
from contextlib import contextmanager

_VAR = "NUMBA_CPU_FEATURES"
_AVX_OFF = os.environ.get("NUMBA_ENABLE_AVX") == "0"  # the user turned numba's AVX off


def host_features() -> str | None:
    """The host CPU's LLVM feature string, or None where LLVM cannot read it."""
    from llvmlite import binding

    try:
        return binding.get_host_cpu_features().flatten()
    except RuntimeError:
        return None


def wide_vector_features() -> str | None:
    """The host's LLVM feature string with 256-bit preference off, or None where it
    does not apply (no AVX-512, or ``VIVNES_PREFER_256`` set)."""
    if os.environ.get("VIVNES_PREFER_256", "") not in ("", "0") or _AVX_OFF:
        return None
    features = host_features()
    if features is None or "+avx512f" not in features.split(","):  # none: numba then uses none
        return None
    return features + ",-prefer-256-bit"


_USER_SET = _VAR in os.environ or "NUMBA_CPU_NAME" in os.environ
FEATURES = None if _USER_SET else wide_vector_features()  # what this module set, if anything
if FEATURES is not None:
    os.environ[_VAR] = FEATURES  # numba reads it when imported

import numba  # noqa: E402  (after the environment is set)
from numba import njit, prange  # noqa: E402, F401

from vivnes.jit import startup  # noqa: E402

if FEATURES is not None and numba.config.CPU_FEATURES is None:  # numba was imported before us
    numba.config.CPU_FEATURES = FEATURES


startup.install()  # numba's registries: not refreshed to load vivnes's kernels; no scipy when they are


def njit_as(name: str, **options):
    """``njit(**options)`` under the qualified name ``name``: for the kernels a factory
    makes (one per model or right-hand side), which would otherwise all carry the
    factory's ``<locals>`` name.

    numba names a function's machine code after its qualified name plus a counter that
    restarts in every process, and a cached kernel holds the code of the functions it
    calls.  Two kernels of one factory compiled in different processes (the paper's by
    the compile job, a TMD's by a later run) can thus hold functions of the same symbol;
    a process that loads both from the cache links one model's stepper into the other's
    kernel and integrates the wrong equations, silently.  A name per kernel rules that
    out (``tests/test_kernel_names.py``)."""

    def compile_as(fn):
        fn.__name__ = fn.__qualname__ = name
        return njit(**options)(fn)

    return compile_as


def forced_width(features: str | None, host: str | None = None) -> int | None:
    """The vector width (doubles) the RK4 kernels are compiled with, two vectors per
    operation (:func:`rk4_compile_options`), under numba's CPU features ``features`` on a
    host whose own features are ``host``:

    - 16, two 512-bit vectors, where ``features`` hold AVX-512 with the 256-bit preference
      off (set by this module, in this process or in a parent process that imported
      vivnes before it started this one, whose ``NUMBA_CPU_FEATURES`` it inherits; a
      Snakemake job sets them itself: Snakemake's own process does not import this module);
    - 8, two 256-bit vectors, where numba compiles for the host's own features (none set)
      and the host has AVX2 but not AVX-512;
    - otherwise None, LLVM's own choice (an AVX-512 host that keeps the 256-bit preference,
      ``VIVNES_PREFER_256``; features the user set; a CPU without AVX2)."""
    flags = (features or "").split(",")
    if "+avx512f" in flags and "-prefer-256-bit" in flags:
        return 16
    own = (host or "").split(",")
    if features is None and "+avx2" in own and "+avx512f" not in own:
        return 8
    return None


#: :func:`forced_width` of the features numba compiles for in this process.
FORCED_WIDTH = (None if "NUMBA_CPU_NAME" in os.environ or _AVX_OFF
                else forced_width(numba.config.CPU_FEATURES, host_features()))


#: LLVM's inlining threshold while the RK4 kernels compile (:func:`rk4_compile_options`).
KERNEL_INLINE_THRESHOLD = 100_000
#: LLVM's machine-scheduler options while the RK4 kernels compile, and LLVM's defaults that
#: replace them after (:func:`rk4_compile_options`): schedule for latency, not register pressure.
KERNEL_SCHEDULING = ("-misched-regpressure=false",)
DEFAULT_SCHEDULING = ("-misched-regpressure=true",)
_depth = 0  # blocks of rk4_compile_options open in this process (nested ones change nothing)


def default_inline_threshold() -> int:
    """The threshold LLVM's inliner uses for numba's code when no option overrides it: 250
    at numba's default optimisation level 3 (LLVM's ``-O3``), 225 below."""
    return 250 if int(numba.config.OPT) > 2 else 225


@contextmanager
def rk4_compile_options(width: int | None = None):
    """Compile, inside this block, with the LLVM options of the RK4 kernels: every call
    their lane loops make inlined by LLVM, and (on AVX-512 and AVX2) every vectorised loop
    ``width`` lanes wide, two vectors per operation (:data:`FORCED_WIDTH` if None; no width is
    forced if that is None too).  Each option is reset after the block, so that no other
    code compiled in the process is affected; numba's cache stores the machine code, so
    loading a cached kernel needs none of them.

    **Inlining.**  The lane loop of an RK4 step calls the model's right-hand side four
    times (``vivnes.numerics.integrate._f_nes``: Eq. (2) with :func:`vivnes.jit.trig.sincos`, which
    numba inlines into it once), and the sample's energies and powers; the loop vectorises
    only if every call in it is inlined.  numba's own inlining (``inline="always"``)
    copies and types the callee's IR again at every call site, about a third of the
    kernels' compile time; LLVM's inliner does it in the compiled code, but its default
    threshold (:func:`default_inline_threshold`) leaves the rotational NES's right-hand
    side a call, and the loop runs lane by lane, about 8 times slower.
    ``-inline-threshold`` = :data:`KERNEL_INLINE_THRESHOLD` lets it inline them, and with
    them every function of the kernel (steppers, accumulation, block loop) into the one
    compiled entry point.  Inlining changes no arithmetic: the numbers are the same, bit
    for bit (tested against one-at-a-time runs and at the other width; the whole paper
    was compared byte for byte when this came in, docs/performance.md).  Helpers that
    write arrays (:func:`vivnes.numerics.summary.add_sample`, the per-lane sample ``add_lane``)
    stay numba-inlined: through a call LLVM sees more arrays that may overlap and
    vectorised those loops worse (the locked baseline 0.6 times as fast, measured).

    **Scheduling.**  LLVM's machine scheduler orders each basic block's instructions; by
    default it weighs register pressure first and so keeps one chain of dependent arithmetic
    together, which leaves the CPU waiting on each result (one lane step of the rotational
    NES is about 1,500 vector instructions in one basic block, four chained RK4 stages).
    ``-misched-regpressure=false`` (:data:`KERNEL_SCHEDULING`) lets it order them for latency
    instead: it interleaves independent chains (the stages' sin and cos, the two vectors of
    an operation, the six states), with about as many spills, and the rotational NES
    runs 1.1-1.3 times as fast on the AVX2 EPYC (docs/performance.md; the other kernels
    within the noise).  numba's ``inspect_asm()`` emits the assembly again when called, with
    the options of that moment: call it inside this block to see the kernels' real code.
    Only the order of instructions changes, never an operation or its operands: the numbers
    are the same, bit for bit (tested, and the tiny workflow's result files compared byte
    for byte).

    One block at a time: the block holds numba's compiler lock, and a block opened inside
    another keeps the outer block's options.

    **Width.**  One lane step of the RK4 kernel is a chain of about 500 cycles of dependent
    arithmetic; with one 8-lane vector per operation the CPU's scheduler fills with
    operations waiting on their inputs, and the kernel runs far below the machine's
    arithmetic throughput (docs/performance.md).  At 16 lanes, LLVM writes each operation
    as two independent 512-bit instructions side by side (at 8 lanes on AVX2, two 256-bit
    ones), and the CPU works on both chains at once.  Each lane still does the same
    operations in the same order: results do not change, bit for bit (tested).  LLVM's
    option ``-force-vector-width``; a forced width would also let LLVM reorder a
    floating-point sum (a reduction loop: a different result), so
    ``-hints-allow-reordering=false`` is set and reset with it and keeps every sum in its
    written order.  With the width forced, LLVM writes a remark on the standard
    error for every loop it cannot vectorise (``remark: ... loop not vectorized``); those
    lines are dropped, and anything else written there meanwhile is passed on.
    """
    global _depth
    from llvmlite import binding
    from numba.core.compiler_lock import global_compiler_lock

    width = FORCED_WIDTH if width is None else width
    # LLVM's options hold for the whole process: numba's compiler lock (re-entrant) keeps any
    # other thread's compile out of the block, and only the outermost block sets and resets
    # them, so that no nested block resets them under a kernel compiling
    with global_compiler_lock:
        outermost = _depth == 0
        _depth += 1
        try:
            if outermost:
                binding.set_option("vivnes", f"-inline-threshold={KERNEL_INLINE_THRESHOLD}")
                for option in KERNEL_SCHEDULING:
                    binding.set_option("vivnes", option)
            if width is None or not outermost:
                yield
            else:
                with _forced_width(binding, int(width)):
                    yield
        finally:
            _depth -= 1
            if outermost:
                binding.set_option("vivnes", f"-inline-threshold={default_inline_threshold()}")
                for option in DEFAULT_SCHEDULING:
                    binding.set_option("vivnes", option)


@contextmanager
def _forced_width(binding, width: int):
    """LLVM's ``-force-vector-width`` = ``width`` (with sums kept in order) for the block,
    its remarks about loops it cannot vectorise kept off the standard error."""
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as err:
        os.dup2(err.fileno(), 2)
        try:
            binding.set_option("vivnes", f"-force-vector-width={width}")
            binding.set_option("vivnes", "-hints-allow-reordering=false")
            yield
        finally:
            binding.set_option("vivnes", "-force-vector-width=0")
            binding.set_option("vivnes", "-hints-allow-reordering=true")
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            err.seek(0)
            kept = [line for line in err.read().decode(errors="replace").splitlines(keepends=True)
                    if not (line.startswith("remark: ") and "loop not vectorized" in line)]
            if kept:
                sys.stderr.write("".join(kept))


__all__ = ["DEFAULT_SCHEDULING", "FEATURES", "FORCED_WIDTH", "KERNEL_INLINE_THRESHOLD",
           "KERNEL_SCHEDULING", "default_inline_threshold", "njit",
           "njit_as", "prange", "rk4_compile_options", "wide_vector_features"]
