"""tools/compile_costs.py: the exclusive charge of nested compiles, and its tables."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
from compile_costs import GROUPS, exclusive, report  # noqa: E402


def test_each_function_is_charged_its_own_time_not_its_callees():
    # outer compiles 0-10 s, during which inner compiles 2-5 and again 6-7: outer's own is 6
    events = [("s", "outer", 0.0), ("s", "inner", 2.0), ("e", "inner", 5.0),
              ("s", "inner", 6.0), ("e", "inner", 7.0), ("e", "outer", 10.0), ("s", "alone", 11.0),
              ("e", "alone", 11.5)]
    assert exclusive(events) == {"outer": 6.0, "inner": 4.0, "alone": 0.5}


def test_events_that_do_not_nest_are_refused():
    with pytest.raises(ValueError, match="never ended"):
        exclusive([("s", "outer", 0.0), ("s", "inner", 1.0), ("e", "inner", 2.0)])


def _run(scale):
    return {"import": 0.3, "groups": {g: scale * (i + 1) for i, g in enumerate(GROUPS)},
            "functions": {"run_block": 2.0 * scale, "step": 1.0 * scale}}


def test_the_paired_table_gives_the_median_of_the_ratios_and_the_total():
    text = report([_run(1.0), _run(1.5), _run(0.5)], [_run(2.0), _run(2.0), _run(2.0)], top=1)
    rows = {line.split("|")[1].strip(): line for line in text.splitlines() if line.startswith("| ")}
    # rk4: this 1.0, 1.5, 0.5 against 2.0 each: median 1.0 against 2.0, ratios' median 0.5
    assert rows["rk4"] == "| rk4 | 2.00 | 1.00 | 0.50 |"
    assert rows["all"].endswith("| 0.50 |") and "| 30.00 | 15.00 |" in rows["all"]
    assert "run_block" in rows and "step" not in rows  # only the top function is listed
