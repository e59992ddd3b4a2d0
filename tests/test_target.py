"""vivnes.jit.target's scoped LLVM options for the RK4 kernels: their lane loops' calls inlined by
LLVM, two vectors per operation (512-bit on AVX-512, 256-bit on AVX2), nothing else compiled
in the process touched, LLVM's remarks kept off stderr."""
from __future__ import annotations

import os

import numpy as np
import pytest

from vivnes.jit.target import FORCED_WIDTH, njit, rk4_compile_options

needs_forced_width = pytest.mark.skipif(FORCED_WIDTH is None, reason="no forced width on this host")


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_a_job_that_inherits_the_features_compiles_at_the_forced_width_too():
    """A process that inherits NUMBA_CPU_FEATURES from a parent which imported vivnes (and
    set it) compiles its kernels at the same width as a process that sets the features
    itself."""
    import subprocess
    import sys

    from vivnes.jit.target import FEATURES, forced_width

    code = "from vivnes.jit.target import FORCED_WIDTH; print(FORCED_WIDTH)"
    env = {**os.environ}
    if FEATURES is not None:
        env["NUMBA_CPU_FEATURES"] = FEATURES
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.split() == [str(FORCED_WIDTH)]
    assert forced_width("+avx512f,+avx2,-prefer-256-bit") == 16
    assert forced_width("+avx512f,+avx2") is None and forced_width("+avx2,-prefer-256-bit") is None
    assert forced_width(None) is None
    # AVX2 without AVX-512, numba compiling for the host's own features: two 256-bit vectors
    assert forced_width(None, "+avx,+avx2,+fma") == 8
    assert forced_width(None, "+avx2,+avx512f") is None  # AVX-512 keeping the 256-bit preference
    assert forced_width("+avx,+avx2,+fma", "+avx,+avx2,+fma") is None  # features the user set
    assert forced_width(None, "+avx,-avx2") is None and forced_width(None, "+neon") is None


def _scale():
    """A fresh (uncompiled) vectorisable loop."""

    def scale(x, out):
        for i in range(x.shape[0]):
            out[i] = 2.0 * x[i] + 1.0

    return njit(scale)


def _ir(fn) -> str:
    x = np.arange(64.0)
    fn(x, np.empty_like(x))
    return "".join(fn.inspect_llvm().values())


@needs_forced_width
@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_the_width_is_forced_inside_the_block_and_reset_after_it():
    inside, before, after = _scale(), _scale(), _scale()
    ir_before = _ir(before)
    with rk4_compile_options():
        ir_inside = _ir(inside)
    ir_after = _ir(after)
    assert f"<{FORCED_WIDTH} x double>" in ir_inside
    for ir in (ir_before, ir_after):  # LLVM's own choice: one vector (8 doubles, or 4 on AVX2)
        assert f"<{FORCED_WIDTH} x double>" not in ir and f"<{FORCED_WIDTH // 2} x double>" in ir


@needs_forced_width
def test_loops_compiled_at_the_forced_width_give_the_same_numbers():
    x = np.random.default_rng(0).normal(size=1001)
    wide, own = _scale(), _scale()
    with rk4_compile_options():
        a = np.empty_like(x)
        wide(x, a)
    b = np.empty_like(x)
    own(x, b)
    np.testing.assert_array_equal(a, b)


@needs_forced_width
def test_a_sum_compiled_at_the_forced_width_keeps_its_order():
    """A floating-point sum is not reordered (vectorised) at the forced width: the same
    number as adding the terms one by one (with reordering allowed, this sum differs)."""

    def total(x):
        s = 0.0
        for i in range(x.shape[0]):
            s += x[i]
        return s

    x = np.random.default_rng(1).normal(size=1001)
    in_order = 0.0
    for v in x.tolist():
        in_order += v
    with rk4_compile_options():
        assert njit(total)(x) == in_order


def test_llvm_remarks_are_dropped_and_other_output_is_kept(capfd):
    def branchy(x):  # a loop LLVM cannot vectorise (an early exit): a remark at a forced width
        s = 0.0
        for i in range(x.shape[0]):
            if x[i] > 5.0:
                break
            s += x[i]
        return s

    with rk4_compile_options():
        assert njit(branchy)(np.arange(10.0)) == 15.0
        os.write(2, b"a line of our own\n")
    err = capfd.readouterr().err
    assert "loop not vectorized" not in err
    assert "a line of our own" in err


def test_an_error_inside_the_block_propagates_and_restores_stderr(capfd):
    with pytest.raises(ZeroDivisionError):
        with rk4_compile_options():
            1 / 0
    os.write(2, b"after the block\n")
    assert "after the block" in capfd.readouterr().err


@needs_forced_width
@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_simulate_compiles_its_kernels_at_the_forced_width():
    """vivnes.numerics.integrate.compiled, which simulate() calls before running a kernel, compiles
    it inside the block (checked on a fresh kernel: a cached one keeps no IR to inspect)."""
    from vivnes.numerics.integrate import compiled

    def kernel(x, out, first, stride):
        for i in range(x.shape[0]):
            out[i] = 2.0 * x[i] + 1.0

    k = njit(kernel)
    x = np.arange(64.0)
    compiled(k, (x, np.empty_like(x)))
    assert f"<{FORCED_WIDTH} x double>" in "".join(k.inspect_llvm().values())
    compiled(k, (x, np.empty_like(x)))  # compiled already: nothing to do
    assert len(k.signatures) == 1
    x32 = np.arange(64.0, dtype=np.float32)  # a new specialisation: compiled in the block too
    compiled(k, (x32, np.empty_like(x32)))
    assert len(k.signatures) == 2
    assert f"<{FORCED_WIDTH} x float>" in k.inspect_llvm(k.signatures[1])


def _lane_loop():
    """A fresh (uncompiled) loop over lanes that calls a pure function too large for LLVM's
    default inlining threshold (a chain of 120 multiply-adds, as the equations of motion are
    for the RK4 kernels), and that callee."""
    terms = "\n".join(f"    x = x * {1.0 + 1e-3 * k!r} + {1e-4 * k!r}" for k in range(120))
    scope = {}
    exec(f"def big(x):\n{terms}\n    return x\n", scope)
    big = njit(scope["big"])

    def loop(x, out):
        for i in range(x.shape[0]):
            out[i] = big(x[i])

    return njit(loop), big


def _calls_of(fn, callee) -> int:
    """How many calls of ``callee`` the LLVM IR of ``fn`` (compiled by :func:`_ir`) makes."""
    name = callee.py_func.__name__
    return sum(1 for line in _ir(fn).splitlines() if " call " in line and f"{len(name)}{name}B" in line)


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_the_lane_loop_calls_are_inlined_inside_the_block_only():
    """Inside the block LLVM inlines a large callee of a lane loop (so the loop can vectorise);
    before and after it, its default threshold leaves it a call: the option is reset."""
    before, big_b = _lane_loop()
    n_before = _calls_of(before, big_b)
    inside, big_i = _lane_loop()
    with rk4_compile_options():
        n_inside = _calls_of(inside, big_i)
    after, big_a = _lane_loop()
    n_after = _calls_of(after, big_a)
    assert n_inside == 0
    assert n_before > 0 and n_after > 0


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_the_threshold_is_reset_after_an_error_and_kept_through_a_nested_block():
    nested, big_n = _lane_loop()
    with rk4_compile_options():
        with rk4_compile_options():
            pass
        n_nested = _calls_of(nested, big_n)  # compiled after the inner block closed
    with pytest.raises(ZeroDivisionError):
        with rk4_compile_options():
            1 / 0
    after, big_a = _lane_loop()
    assert n_nested == 0 and _calls_of(after, big_a) > 0


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_the_rk4_kernels_call_none_of_their_helpers():
    """Compiled from an empty cache (in a child process: cached code cannot be inspected),
    the paper's RK4 kernel holds every function its lane loops call inlined, the rotational
    NES's right-hand side (``_f_nes``, the one LLVM's default threshold leaves a call)
    included: its LLVM IR calls no vivnes function but itself, and its loops are vectorised
    (at the forced width where vivnes forces one, 8 doubles on AVX2 and 16 on AVX-512;
    elsewhere at any width)."""
    import subprocess
    import sys
    import tempfile

    code = """
import re
from vivnes.numerics.integrate import _integrate_blocks as k, simulate
from vivnes.model.params import Parameters
simulate([Parameters(tau_end=2.0, tau_permanent=1.0)])
ir = "".join(k.inspect_llvm().values())
called = set(re.findall(r' call [^@]*@"?([\\w.$]+)', ir))
print(sorted(c for c in called if "vivnes" in c and "_integrate_blocks" not in c))
from vivnes.jit.target import FORCED_WIDTH
widths = set(map(int, re.findall(r"<(\\d+) x double>", ir)))
print(FORCED_WIDTH in widths if FORCED_WIDTH else max(widths, default=1) > 1)
"""
    with tempfile.TemporaryDirectory() as cache:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env={**os.environ, "NUMBA_CACHE_DIR": cache}, check=True)
    assert out.stdout.split() == ["[]", "True"]


def test_the_scheduling_options_are_set_inside_the_block_and_reset_after_it(monkeypatch):
    """The machine scheduler's options of the RK4 kernels (vivnes.jit.target.KERNEL_SCHEDULING)
    hold inside the outermost block only: LLVM's defaults come back after it, after an error
    too, and a nested block neither sets nor resets them."""
    from llvmlite import binding

    from vivnes.jit import target

    calls = []
    real = binding.set_option
    monkeypatch.setattr(binding, "set_option", lambda name, opt: (calls.append(opt), real(name, opt)))
    with rk4_compile_options():
        inside = list(calls)
        with rk4_compile_options():
            pass
        assert calls == inside  # nested: nothing set, nothing reset
    after = calls[len(inside):]
    assert set(target.KERNEL_SCHEDULING) <= set(inside) and set(target.DEFAULT_SCHEDULING) <= set(after)
    calls.clear()
    with pytest.raises(ZeroDivisionError):
        with rk4_compile_options():
            n_set = len(calls)
            1 / 0
    assert set(target.DEFAULT_SCHEDULING) <= set(calls[n_set:])
    # each option set is reset, to LLVM's default for that option
    names = {opt.split("=")[0] for opt in target.KERNEL_SCHEDULING}
    assert names == {opt.split("=")[0] for opt in target.DEFAULT_SCHEDULING}


_LLVM_SCHEDULING = """
from vivnes.jit import target
target.KERNEL_SCHEDULING = target.DEFAULT_SCHEDULING  # LLVM's own scheduling
"""
_SCHEDULE_PROBE = """
import json
import numpy as np
from vivnes.model.params import Parameters
from vivnes.numerics.integrate import simulate
ps = [Parameters(m_r=0.1, r_r=0.1, zeta_theta=0.0, U=u, tau_end=300.0, tau_permanent=150.0)
      for u in np.linspace(1.2, 1.7, 20)]
out = {}
for name, kw in (("rot", {}), ("locked", {"locked": True}),
                 ("tmd", {"absorber": "tmd", "f": 1.0, "zeta_a": 0.05})):
    rows = ps if name != "tmd" else [p.replace(**kw) for p in ps]
    r = simulate(rows, lyapunov=True, locked=kw.get("locked", False))
    out[name] = [r.A.tolist(), r.lyapunov.tolist(), r.final_state.tolist(), r.E.tolist(),
                 r.peaks.tolist(), r.dissipated.tolist()]
"""


@pytest.mark.slow  # compiles the kernels afresh in another process (about 20 s of CPU)
def test_the_scheduling_never_changes_the_numbers(tmp_path):
    """The RK4 kernels compiled with LLVM's own scheduling (in a process of its own, from an
    empty numba cache) and with KERNEL_SCHEDULING (this process's, compiled at the session's
    start by the compile jobs' calls) give the same numbers, bit for bit, chaotic points
    included: the option reorders instructions, never an operation."""
    import json
    import subprocess
    import sys

    from vivnes.jit import target

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "default")}
    code = _LLVM_SCHEDULING + _SCHEDULE_PROBE + "print(json.dumps(out))\n"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    default = json.loads(out.stdout.splitlines()[-1])
    here = {}
    exec(_SCHEDULE_PROBE, here)  # the same runs, by this process's kernels
    assert target.KERNEL_SCHEDULING != target.DEFAULT_SCHEDULING
    assert default == json.loads(json.dumps(here["out"]))
