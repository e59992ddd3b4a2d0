"""Job-seconds per rule from a Snakemake log (where a run's time goes).

    python tools/job_seconds.py [.snakemake/log/LATEST.snakemake.log]

Reads the "[timestamp] rule NAME: ... output: ... jobid: N" and "[timestamp] Finished
jobid: N" blocks Snakemake writes and prints a Markdown table: jobs, job-seconds and
share per rule, largest first.  A job's time is taken from the start and end times
Snakemake records for its first output in ``.snakemake/metadata`` (to the hundredth of
a second) where that record belongs to this run (it ends within 2 s of the log's
"Finished"), else from the log's own stamps (to the second).  Without an argument it
reads the newest log under .snakemake/log/.
"""
import base64
import json
import os
import re
import sys
from collections import defaultdict
from datetime import datetime
from pathlib import Path

STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
START = re.compile(r"^(?:local)?rule (\w+):$")
OUTPUT = re.compile(r"^\s+output: ([^,\s]+)")
JOBID = re.compile(r"^\s+jobid: (\d+)$")
DONE = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)$")


def record_path(metadata: Path, output: str) -> Path:
    """Where Snakemake keeps the record of ``output``: its URL-safe base64 name, cut into
    directories ``@part/.../last`` where longer than a file name may be (Snakemake 9,
    ``persistence/file.py``)."""
    max_len = (os.pathconf(metadata, "PC_NAME_MAX") if os.name == "posix" and metadata.is_dir()
               else 255) or 255
    name = base64.urlsafe_b64encode(output.encode()).decode()
    parts = [name[i:i + max_len - 1] for i in range(0, len(name), max_len - 1)]
    return metadata.joinpath(*["@" + p for p in parts[:-1]], parts[-1])


def recorded_span(metadata: Path, output: str | None, finished: datetime):
    """(start, end) [s since the epoch] Snakemake recorded for ``output``, or None when
    there is no record or it is another run's (its end is not within 2 s of ``finished``)."""
    if output is None:
        return None
    f = record_path(metadata, output)
    try:
        rec = json.loads(f.read_text())
        start, end = float(rec["starttime"]), float(rec["endtime"])
    except (OSError, ValueError, KeyError, TypeError):
        return None
    return (start, end) if abs(end - finished.timestamp()) <= 2.0 else None


def job_seconds(lines, metadata: Path | None = None):
    """{rule: [job durations in s]} from the lines of a Snakemake log (and, where it
    has this run's record, Snakemake's metadata directory ``metadata``)."""
    now, pending, output, started, out = None, None, None, {}, defaultdict(list)
    for line in lines:
        line = line.rstrip("\n")
        if m := STAMP.match(line):
            now = datetime.strptime(m.group(1), "%a %b %d %H:%M:%S %Y")
        elif m := START.match(line):
            pending, output = m.group(1), None
        elif (m := OUTPUT.match(line)) and pending:
            output = m.group(1)
        elif (m := JOBID.match(line)) and pending:
            started[m.group(1)] = (pending, now, output)
            pending = None
        elif m := DONE.match(line):
            rule, t0, first_output = started.pop(m.group(1), (m.group(2), now, None))
            span = recorded_span(metadata, first_output, now) if metadata else None
            out[rule].append(span[1] - span[0] if span else (now - t0).total_seconds())
    return out


def main(argv):
    logs = [Path(argv[1])] if len(argv) > 1 else sorted(Path(".snakemake/log").glob("*.snakemake.log"))
    for path in reversed(logs):
        metadata = path.resolve().parent.parent / "metadata"
        per_rule = job_seconds(path.read_text().splitlines(), metadata)
        if per_rule:
            break
    else:
        sys.exit("no Snakemake log with a finished job (.snakemake/log/)")
    total = sum(sum(v) for v in per_rule.values())
    print("| rule | jobs | job-seconds | share |\n|---|---|---|---|")
    for rule, secs in sorted(per_rule.items(), key=lambda kv: -sum(kv[1])):
        print(f"| {rule} | {len(secs)} | {sum(secs):.1f} | {100 * sum(secs) / total:.0f} % |")
    print(f"| **all** | {sum(map(len, per_rule.values()))} | {total:.1f} | 100 % |")


if __name__ == "__main__":
    main(sys.argv)
