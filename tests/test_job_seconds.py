"""tools/job_seconds.py: time, CPU time and memory per rule from the jobs' benchmark files."""
import subprocess
import sys
from pathlib import Path

import pytest

TOOLS = Path(__file__).resolve().parents[1] / "tools"
sys.path.insert(0, str(TOOLS))
from job_seconds import per_rule, per_variant, read_benchmark, table  # noqa: E402

HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def bench(path: Path, s: float, rss: float, cpu: float, rows: int = 1) -> None:
    """A benchmark file as Snakemake 9 writes it (``rows`` rows: a repeated benchmark)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    row = f"{s}\t0:00:{int(s):02d}\t{rss}\t1600.0\t110.0\t140.0\t0.00\t0.02\t20.0\t{cpu}\n"
    path.write_text(HEADER + row * rows)


@pytest.fixture
def results(tmp_path):
    r = tmp_path / "results"
    bench(r / "benchmarks/sweep_curve/fig07/r_r=0.05.tsv", 3.5, 300.5, 1.25)
    bench(r / "benchmarks/sweep_curve/fig08/m_r=0.01.tsv", 2.5, 410.0, 0.75)
    bench(r / "benchmarks/pso_optima/pso_optima.tsv", 4.0, 280.0, 2.0)
    bench(r / "variants/dt_0.05/benchmarks/pso_optima/pso_optima.tsv", 2.0, 900.0, 1.0)
    (r / "logs/sweep_curve").mkdir(parents=True)
    (r / "logs/sweep_curve/x.tsv").write_text(HEADER)  # not a benchmark: not under benchmarks/
    return r


def test_every_job_counted_under_its_rule_variants_included(results):
    rules = per_rule(results)
    assert sorted(rules) == ["pso_optima", "sweep_curve"]
    assert sorted(r["s"] for r in rules["sweep_curve"]) == [2.5, 3.5]
    assert sorted(r["max_rss"] for r in rules["pso_optima"]) == [280.0, 900.0]


def test_table_sums_time_and_cpu_and_takes_the_largest_rss(results):
    lines = table(per_rule(results)).splitlines()
    assert lines[0] == "| rule | jobs | job-seconds | share | CPU seconds | max RSS [MB] |"
    assert lines[2] == "| pso_optima | 2 | 6.0 | 50 % | 3.0 | 900 |"  # largest first
    assert lines[3] == "| sweep_curve | 2 | 6.0 | 50 % | 2.0 | 410 |"
    assert lines[4] == "| **all** | 4 | 12.0 | 100 % | 5.0 | 900 |"


def test_by_variant_the_main_run_apart_from_each_variant(results):
    runs = per_variant(results)
    assert sorted(runs) == ["dt_0.05", "main"]
    assert sorted(r["s"] for r in runs["main"]) == [2.5, 3.5, 4.0]
    lines = table(runs, "variant").splitlines()
    assert lines[0].startswith("| variant | jobs |")
    assert lines[2:] == ["| main | 3 | 10.0 | 83 % | 4.0 | 410 |",
                         "| dt_0.05 | 1 | 2.0 | 17 % | 1.0 | 900 |",
                         "| **all** | 4 | 12.0 | 100 % | 5.0 | 900 |"]
    out = subprocess.run([sys.executable, str(TOOLS / "job_seconds.py"), "--by-variant", str(results)],
                         capture_output=True, text=True, check=True).stdout
    assert out.splitlines() == lines


def test_a_repeated_benchmark_counts_its_last_row_and_na_reads_as_zero(tmp_path):
    f = tmp_path / "b.tsv"
    bench(f, 5.0, 100.0, 1.0, rows=3)
    assert read_benchmark(f)["s"] == 5.0
    f.write_text(HEADER + "1.5\t0:00:01\t-\t-\t-\t-\t-\t-\t-\tNA\n")
    row = read_benchmark(f)
    assert row["s"] == 1.5 and row["max_rss"] == 0.0 and row["cpu_time"] == 0.0


def test_without_benchmarks_one_line_and_failure(tmp_path):
    r = subprocess.run([sys.executable, str(TOOLS / "job_seconds.py"), str(tmp_path)],
                       capture_output=True, text=True)
    assert r.returncode == 1 and r.stderr.count("\n") == 1 and "benchmark" in r.stderr
