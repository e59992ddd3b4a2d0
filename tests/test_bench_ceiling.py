"""The machine's ceiling in vivnes.bench is timed on the clock the kernels are charged by."""
import itertools

from vivnes import bench


def test_the_ceiling_ignores_time_spent_waiting_for_a_core(monkeypatch):
    """A wall clock that runs on while the thread waits (here: 100 s per reading) must not
    lower the ceiling: the kernel table charges CPU time, so a wall-clock ceiling could be
    'exceeded' (151 % printed on a loaded machine)."""
    ticks = itertools.count(0.0, 100.0)
    monkeypatch.setattr(bench.time, "perf_counter", lambda: next(ticks))
    add_mul, div = bench.machine_peak(repeat=1)
    assert add_mul > 1e9 and div > 1e8  # any CPU of the last decade; the fake clock gives 4e6
