"""tools/job_seconds.py: job-seconds per rule, to the hundredth of a second where
Snakemake's metadata has this run's record, else to the second from the log."""
import base64
import json
import os
import sys
from datetime import datetime
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
from job_seconds import job_seconds  # noqa: E402

LOG = """\
[Tue Dec 15 02:00:01 2026]
localrule sweep_curve:
    input: results/logs/compile_kernels.done
    output: results/data/sweeps/fig07/r_r_0.05.parquet
    log: results/logs/sweeps/fig07/r_r_0.05.log
    jobid: 7
    reason: Missing output files
[Tue Dec 15 02:00:02 2026]
localrule claims:
    output: results/claims.md, results/tables/claims.csv
    jobid: 3
[Tue Dec 15 02:00:04 2026]
Finished jobid: 7 (Rule: sweep_curve)
[Tue Dec 15 02:00:05 2026]
Finished jobid: 3 (Rule: claims)
"""


def stamp(text):
    return datetime.strptime(text, "%Y-%m-%d %H:%M:%S").timestamp()


def record(metadata, output, start, end):
    """A record where Snakemake 9 writes it: the output's URL-safe base64 name (cut into
    ``@`` directories of NAME_MAX - 1 characters where longer)."""
    name = base64.urlsafe_b64encode(output.encode()).decode()
    n = os.pathconf(metadata.parent, "PC_NAME_MAX") - 1
    parts = [name[i:i + n] for i in range(0, len(name), n)]
    path = metadata.joinpath(*["@" + p for p in parts[:-1]], parts[-1])
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"rule": "x", "starttime": start, "endtime": end}))


def test_recorded_times_where_they_are_this_runs(tmp_path):
    md = tmp_path / "metadata"
    record(md, "results/data/sweeps/fig07/r_r_0.05.parquet",
           stamp("2026-12-15 02:00:01") + 0.25, stamp("2026-12-15 02:00:03") + 0.75)
    # claims: a record from an earlier run (ends an hour before this run's Finished)
    record(md, "results/claims.md", stamp("2026-12-15 01:00:00"), stamp("2026-12-15 01:00:09"))
    out = job_seconds(LOG.splitlines(), md)
    assert out["sweep_curve"] == [2.5]  # the record, to the hundredth
    assert out["claims"] == [3.0]  # the log's stamps: the record is another run's


def test_without_metadata_the_log_stamps(tmp_path):
    out = job_seconds(LOG.splitlines(), tmp_path / "absent")
    assert out == {"sweep_curve": [3.0], "claims": [3.0]}


def test_names_plain_base64_would_miss(tmp_path):
    """'~' and '?' encode differently in URL-safe base64, and a long path's record is
    split into directories: both found."""
    md = tmp_path / "metadata"
    md.mkdir()
    odd = "results/data/a~b?c.parquet"
    assert base64.b64encode(odd.encode()) != base64.urlsafe_b64encode(odd.encode())
    long = "results/data/" + "x" * 300 + ".parquet"
    log = LOG.replace("results/data/sweeps/fig07/r_r_0.05.parquet", odd).replace(
        "results/claims.md", long)
    record(md, odd, stamp("2026-12-15 02:00:01") + 0.5, stamp("2026-12-15 02:00:04"))
    record(md, long, stamp("2026-12-15 02:00:02") + 0.25, stamp("2026-12-15 02:00:05"))
    assert any(p.name.startswith("@") for p in md.iterdir())  # the long one was split
    out = job_seconds(log.splitlines(), md)
    assert out == {"sweep_curve": [2.5], "claims": [2.75]}
