"""tools/bench_pair.py: the bench's output read back, and the pairing arithmetic."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
from bench_pair import paired, parse  # noqa: E402

OUTPUT = """first calls (the peer compiled or loaded; the batched kernels': see the table): 0.03 s
batched RK4, summary mode: 1000 trajectories in 0.281 s = 3564 trajectories/s (median of 3)
  batched / peer: 4.43x; peer A vs batched A: median relative difference 3.8e-12
RK4 kernels: million steps per second per thread (CPU time, median of 3); first call [CPU s]
  kernel        summary  lyapunov    record   first call:  summary lyapunov   record
  rotational       39.1      18.7      16.5                   0.31     0.01     0.01
  locked          151.6     128.3      23.4                   0.00     0.00     0.00
"""


def test_the_kernel_table_and_the_peer_ratio_are_read():
    r = parse(OUTPUT)
    assert r["peer"] == 4.43
    assert r["rotational", "summary"] == 39.1 and r["rotational", "record"] == 16.5
    assert r["locked", "lyapunov"] == 128.3
    assert ("rotational", "first call") not in r and len(r) == 7


def test_output_without_the_table_is_refused():
    with pytest.raises(ValueError, match="not the output"):
        parse("Traceback (most recent call last): ...")


def test_medians_and_the_median_of_the_paired_ratios():
    base = [{"peer": 4.0}, {"peer": 5.0}, {"peer": 2.0}]
    head = [{"peer": 6.0}, {"peer": 5.0}, {"peer": 4.0}]
    (key, a, b, r), = paired(base, head)
    assert (key, a, b) == ("peer", 4.0, 5.0)
    assert r == 1.5  # ratios 1.5, 1.0, 2.0: the median of the ratios, not the ratio of medians
