"""Where a run's CPU went, process by process: Snakemake's own and every job's.

    VIVNES_PROCESS_TIMES=times.jsonl PYTHONPATH=src:tools/process_times snakemake -j2 all
    python tools/process_times.py times.jsonl

``tools/process_times/sitecustomize.py`` appends one line per Python process as it exits
(Snakemake's own process and each job's script).  Snakemake's benchmark files
(``tools/job_seconds.py``) have neither Snakemake's own process nor the local plot and
Markdown jobs, and their CPU column undercounts a job whose kernel runs in a worker
thread.  Prints a Markdown table by script, largest CPU first: processes, CPU seconds
(user + system), wall seconds and their ratio (below 1: the process waited, for the disk
or for a core), then the span of the run and how many of its seconds had fewer than two
jobs running.
"""
import json
import math
import sys
from collections import defaultdict
from pathlib import Path, PurePath


def script_name(argv0: str) -> str:
    """A job's script by name (Snakemake runs ``.snakemake/scripts/tmpXXXX.<name>.py``), a
    package run with ``-m`` by the package's name (``python -m snakemake``), or the
    program's own name (``snakemake``)."""
    path = PurePath(argv0)
    if path.parent.name == "scripts" and path.name.startswith("tmp") and path.name.count(".") >= 2:
        return path.name.split(".", 1)[1].rsplit(".", 1)[0]
    if path.name == "__main__.py":
        return path.parent.name
    return path.name or "?"


def read_times(path: Path) -> list[dict]:
    """The rows of a times file, each with its ``name`` (:func:`script_name`)."""
    rows = []
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if line.strip():
            try:
                row = json.loads(line)
            except json.JSONDecodeError as exc:
                raise ValueError(f"{path}:{n}: not a JSON line ({exc.msg})") from None
            rows.append({**row, "name": script_name(row["script"])})
    return rows


def per_script(rows: list[dict]) -> list[tuple[str, int, float, float]]:
    """(name, processes, CPU s, wall s) per script, largest CPU first."""
    acc = defaultdict(lambda: [0, 0.0, 0.0])
    for r in rows:
        a = acc[r["name"]]
        a[0] += 1
        a[1] += r["user"] + r["system"]
        a[2] += r["wall"]
    return sorted(((k, n, cpu, wall) for k, (n, cpu, wall) in acc.items()),
                  key=lambda row: (-row[2], row[0]))


def seconds_below_two_jobs(rows: list[dict], main: str = "snakemake") -> tuple[int, int]:
    """(span of the run, seconds in which fewer than two job processes ran), to the second;
    the span runs from the first process's start to the last one's exit."""
    t0 = min(r["start"] for r in rows)
    span = math.ceil(max(r["start"] + r["wall"] for r in rows) - t0)
    busy = [0] * span
    for r in rows:
        if r["name"] != main:
            for s in range(int(r["start"] - t0), int(r["start"] + r["wall"] - t0)):
                busy[s] += 1
    return span, sum(b < 2 for b in busy)


def table(rows: list[dict]) -> str:
    lines = ["| process | n | CPU s | wall s | CPU / wall |", "|---|---|---|---|---|"]
    total_cpu = 0.0
    for name, n, cpu, wall in per_script(rows):
        total_cpu += cpu
        lines.append(f"| {name} | {n} | {cpu:.1f} | {wall:.1f} | {cpu / wall if wall else 0:.2f} |")
    lines.append(f"| **all** | {len(rows)} | {total_cpu:.1f} | | |")
    span, thin = seconds_below_two_jobs(rows)
    lines.append("")
    lines.append(f"span {span} s; {thin} s with fewer than two jobs running")
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    rows = read_times(Path(argv[0]))
    if not rows:
        print(f"{argv[0]}: no process recorded", file=sys.stderr)
        return 1
    print(table(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
