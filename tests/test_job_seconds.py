"""tools/job_seconds.py: job-seconds per rule, to the hundredth of a second where
Snakemake's metadata has this run's record, else to the second from the log."""
import base64
import json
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
    metadata.mkdir(exist_ok=True)
    name = base64.b64encode(output.encode()).decode()
    (metadata / name).write_text(json.dumps({"rule": "x", "starttime": start, "endtime": end}))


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
