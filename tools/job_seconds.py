"""Where a build's time and memory go, per rule, from the `benchmark:` files of its jobs.

    python tools/job_seconds.py [--by-variant] [RESULTS_DIR]      (default: results)

Every computing rule writes a Snakemake benchmark file per job,
``results/benchmarks/<rule>/<wildcards>.tsv`` (a variant's under
``results/variants/<name>/benchmarks/``, counted with the main run's rule): wall-clock
seconds ``s``, ``cpu_time`` [s] and ``max_rss`` [MB, as Snakemake writes it: bytes / 2^20].
A file holds its job's last run, so the table is the cost of the results as they stand.
Prints a Markdown table, largest first: jobs, job-seconds, share, CPU seconds, and the
largest max RSS of the rule's jobs (what a cluster's ``mem_mb`` is set from;
``profiles/slurm/config.yaml``).  The local one-second rules (plots, Markdown) have no
benchmark file.  ``--by-variant``: the same columns per variant instead (``main``: the
main run's jobs; what `snakemake robustness` adds, variant by variant).
"""
import csv
import sys
from collections import defaultdict
from pathlib import Path


def read_benchmark(path: Path) -> dict[str, float]:
    """The last row of one benchmark file: {column: value} (``-`` and NA read as 0)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f, delimiter="\t"))
    if not rows:
        raise ValueError(f"{path}: no benchmark row")

    def number(text):
        try:
            return float(text)
        except (TypeError, ValueError):
            return 0.0

    return {k: number(v) for k, v in rows[-1].items()}


def _benchmarks(results: Path):
    """(variant, rule, benchmark row) of every ``benchmarks/<rule>/**.tsv`` under ``results``
    (variant ``main`` for the main run's, else its name: ``variants/<name>/benchmarks/``)."""
    for path in sorted(results.rglob("benchmarks/*/**/*.tsv")):
        parts = path.relative_to(results).parts
        i = parts.index("benchmarks")
        variant = parts[i - 1] if i >= 2 and parts[i - 2] == "variants" else "main"
        yield variant, parts[i + 1], read_benchmark(path)


def per_rule(results: Path) -> dict[str, list[dict[str, float]]]:
    """{rule: [one benchmark row per job]} from every ``benchmarks/<rule>/**.tsv`` under
    ``results`` (the main run's and every variant's)."""
    out = defaultdict(list)
    for _, rule, row in _benchmarks(results):
        out[rule].append(row)
    return dict(out)


def per_variant(results: Path) -> dict[str, list[dict[str, float]]]:
    """{variant: [one benchmark row per job]}, as :func:`per_rule` by variant (``main``
    for the main run's jobs)."""
    out = defaultdict(list)
    for variant, _, row in _benchmarks(results):
        out[variant].append(row)
    return dict(out)


def table(rules: dict[str, list[dict[str, float]]], what: str = "rule") -> str:
    """The Markdown table of :func:`per_rule`'s rows (or :func:`per_variant`'s: ``what`` names
    the first column)."""
    total = sum(r["s"] for rows in rules.values() for r in rows) or 1.0
    lines = [f"| {what} | jobs | job-seconds | share | CPU seconds | max RSS [MB] |",
             "|---|---|---|---|---|---|"]
    for rule, rows in sorted(rules.items(), key=lambda kv: -sum(r["s"] for r in kv[1])):
        secs = sum(r["s"] for r in rows)
        lines.append(f"| {rule} | {len(rows)} | {secs:.1f} | {100 * secs / total:.0f} % | "
                     f"{sum(r['cpu_time'] for r in rows):.1f} | {max(r['max_rss'] for r in rows):.0f} |")
    n = sum(map(len, rules.values()))
    cpu = sum(r["cpu_time"] for rows in rules.values() for r in rows)
    rss = max((r["max_rss"] for rows in rules.values() for r in rows), default=0.0)
    lines.append(f"| **all** | {n} | {total:.1f} | 100 % | {cpu:.1f} | {rss:.0f} |")
    return "\n".join(lines)


def main(argv):
    by_variant = "--by-variant" in argv[1:]
    args = [a for a in argv[1:] if a != "--by-variant"]
    results = Path(args[0] if args else "results")
    rules = per_variant(results) if by_variant else per_rule(results)
    if not rules:
        sys.exit(f"no benchmark file under {results}/benchmarks/ (build something first)")
    print(table(rules, "variant" if by_variant else "rule"))


if __name__ == "__main__":
    main(sys.argv)
