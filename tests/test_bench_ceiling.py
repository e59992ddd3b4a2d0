"""The machine's ceiling in vivnes.bench is timed on the clock the kernels are charged by."""
import itertools
import re

import numpy as np
from numba import njit

from vivnes import bench


def test_the_ceiling_ignores_time_spent_waiting_for_a_core(monkeypatch):
    """A wall clock that runs on while the thread waits (here: 100 s per reading) must not
    lower the ceiling: the kernel table charges CPU time, so a wall-clock ceiling could be
    'exceeded' (151 % printed on a loaded machine)."""
    ticks = itertools.count(0.0, 100.0)
    monkeypatch.setattr(bench.time, "perf_counter", lambda: next(ticks))
    add_mul, div = bench.machine_peak(repeat=1)
    assert add_mul > 1e9 and div > 1e8  # any CPU of the last decade; the fake clock gives 4e6


def test_one_line_per_kernel_and_mode_in_the_fixed_form(monkeypatch, capsys):
    """``<kernel> <mode>: <rate> M steps/s per thread, <pct> % of the ceiling`` for every
    kernel and mode, the percentage the rate over the ceiling of that kernel's and mode's
    operation count (issue 37)."""
    import re

    from vivnes.model.params import Parameters

    rate = {(k, m): 10e6 for k in bench.KERNELS for m in bench.MODES}
    peak = {(k, m): (20e9, 0.5e9) for k in bench.KERNELS for m in bench.MODES}
    peak["rotational", "lyapunov"] = (10e9, 0.5e9)  # the machine at half speed beside that one
    bench.print_peak(rate, peak, [Parameters()], 1)
    out = capsys.readouterr().out
    lines = [ln for ln in out.splitlines()
             if re.fullmatch(r"\w+ \w+: [\d.]+ M steps/s per thread, \d+ % of the ceiling", ln)]
    assert [tuple(ln.split(":")[0].split()) for ln in lines] == [(k, m) for k in bench.KERNELS
                                                                for m in bench.MODES]
    p = Parameters()
    permanent = 1.0 - bench.sample_index(p.tau_permanent, p.dt) / bench.sample_index(p.tau_end, p.dt)
    for line, mode, add_mul in ((lines[0], "summary", 20e9), (lines[1], "lyapunov", 10e9)):
        ops = bench.lane_step_ops("rotational", mode, permanent)
        pct = round(100 * 10e6 / min(add_mul / ops[0], 0.5e9 / ops[1]))
        assert line == f"rotational {mode}: 10.0 M steps/s per thread, {pct} % of the ceiling"
    assert "10.0-20.0 G additions and multiplications per s" in out


def test_the_probe_is_timed_beside_each_kernel_and_mode(monkeypatch):
    """Each rate's ceiling is the probe timed right after it: a machine whose speed changes
    within the run (the project's VMs do, by 1.5x within seconds) changes both alike."""
    from vivnes.model.params import Parameters

    calls = []
    monkeypatch.setattr(bench, "simulate", lambda sel, **kw: calls.append("kernel"))
    monkeypatch.setattr(bench, "machine_peak",
                        lambda repeat: calls.append("probe") or (float(len(calls)), 1.0))
    rate, first, peak = bench.kernel_table([Parameters(tau_end=2.0, tau_permanent=1.0)] * 2, 1)
    assert set(peak) == set(rate) == {(k, m) for k in bench.KERNELS for m in bench.MODES}
    assert calls[:3] == ["kernel", "kernel", "probe"]  # first call, one timing, the probe
    assert sorted(v[0] for v in peak.values()) == [3.0 * (i + 1) for i in range(len(peak))]


def test_the_operation_counts_add_up_by_mode():
    """The shadow doubles the steps of every kernel but the locked baseline's (which has
    none); recording adds no arithmetic; the permanent regime adds the sample's."""
    for k in bench.KERNELS:
        s, ly, rec = (bench.lane_step_ops(k, m, 0.5) for m in bench.MODES)
        assert rec == s
        assert ly == s if k == "locked" else ly[0] > 1.8 * s[0]
        assert bench.lane_step_ops(k, "summary", 1.0)[0] > bench.lane_step_ops(k, "summary", 0.0)[0]
    assert bench.lane_step_ops("rotational", "summary", 0.5) == (427.0, 8.5)


def test_the_probes_compile_to_vector_arithmetic_as_the_kernels_do():
    """Compiled under the options they are declared with, both probes' loops are vectorised,
    as the kernels' are.  The division probe once had Python's error model, which checks each
    divisor for zero: its loop stayed scalar, and the ceiling's divisions read 4 times too
    low."""
    x = np.linspace(0.05, 0.1, 64)
    for probe, op in ((bench._div_probe, "fdiv"), (bench._add_mul_probe, "fmul"),
                      (bench._add_mul_probe, "fadd")):
        options = {k: v for k, v in probe.targetoptions.items() if k not in ("cache", "nopython")}
        fresh = njit(**options)(probe.py_func)
        fresh(x, np.empty_like(x), 1)
        assert re.search(rf"= {op} <\d+ x double>", "".join(fresh.inspect_llvm().values())), probe
