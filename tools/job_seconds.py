"""Job-seconds per rule from a Snakemake log (where a run's time goes).

    python tools/job_seconds.py [.snakemake/log/LATEST.snakemake.log]

Reads the "[timestamp] rule NAME: ... jobid: N" and "[timestamp] Finished jobid: N"
blocks Snakemake writes (one-second resolution) and prints a Markdown table:
jobs, job-seconds and share per rule, largest first.  Without an argument it reads
the newest log under .snakemake/log/.
"""
import re
import sys
from collections import defaultdict
from datetime import datetime
from pathlib import Path

STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
START = re.compile(r"^(?:local)?rule (\w+):$")
JOBID = re.compile(r"^\s+jobid: (\d+)$")
DONE = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)$")


def job_seconds(lines):
    """{rule: [job durations in s]} from the lines of a Snakemake log."""
    now, pending, started, out = None, None, {}, defaultdict(list)
    for line in lines:
        line = line.rstrip("\n")
        if m := STAMP.match(line):
            now = datetime.strptime(m.group(1), "%a %b %d %H:%M:%S %Y")
        elif m := START.match(line):
            pending = m.group(1)
        elif (m := JOBID.match(line)) and pending:
            started[m.group(1)] = (pending, now)
            pending = None
        elif m := DONE.match(line):
            rule, t0 = started.pop(m.group(1), (m.group(2), now))
            out[rule].append((now - t0).total_seconds())
    return out


def main(argv):
    logs = [Path(argv[1])] if len(argv) > 1 else sorted(Path(".snakemake/log").glob("*.snakemake.log"))
    for path in reversed(logs):
        per_rule = job_seconds(path.read_text().splitlines())
        if per_rule:
            break
    else:
        sys.exit("no Snakemake log with a finished job (.snakemake/log/)")
    total = sum(sum(v) for v in per_rule.values())
    print("| rule | jobs | job-seconds | share |\n|---|---|---|---|")
    for rule, secs in sorted(per_rule.items(), key=lambda kv: -sum(kv[1])):
        print(f"| {rule} | {len(secs)} | {sum(secs):.0f} | {100 * sum(secs) / total:.0f} % |")
    print(f"| **all** | {sum(map(len, per_rule.values()))} | {total:.0f} | 100 % |")


if __name__ == "__main__":
    main(sys.argv)
