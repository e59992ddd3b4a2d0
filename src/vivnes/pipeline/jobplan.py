"""The jobs a target needs, read from the rules themselves: which rule makes each file
it requests (the rule's own output pattern, as Snakemake matches it), and, from that
rule's inputs, the jobs upstream.

Nothing here lists a rule or a path: the job count of the size check
(``limits.jobs``) and the explanation of a target the configuration does not make
(:mod:`vivnes.pipeline.refused_targets`) both come from the parsed workflow.  The count is
that of a build from scratch; ``tests/test_jobplan.py`` holds it to Snakemake's own
dry run.
"""
from __future__ import annotations

from collections import Counter

from snakemake.io import apply_wildcards


def producer(rules, path: str):
    """(rule, wildcards) of the first rule whose output pattern matches ``path``, in the
    workflow's order; None if no rule makes it."""
    for rule in rules:
        if rule.is_producer(path):
            return rule, dict(rule.get_wildcards(path))
    return None


def made_for(rules, files) -> list[str]:
    """Every output of every job that building ``files`` from scratch runs, sorted: the
    jobs that make them (:func:`producer`) and theirs upstream, each with all its outputs
    (a figure's PNG beside the PDF a target names, the Parquet files a table is made from).
    A file no rule makes is kept as given."""
    out, start = {str(f) for f in files}, []
    for f in sorted(out):
        found = producer(rules, f)
        if found is not None:
            start.append(found)
    for rule, wildcards in _jobs_upstream(rules, start):
        out.update(_filled(rule, o, wildcards) for o in rule.output)
    return sorted(out)


def _filled(rule, pattern, wildcards: dict) -> str:
    """One of the rule's file patterns with the job's wildcards filled in."""
    return apply_wildcards(str(pattern), wildcards) if rule.wildcard_names else str(pattern)


def _static_inputs(rule, wildcards: dict) -> list[str]:
    """The rule's input files that are written out (not input functions), with the job's
    wildcards filled in.  Input functions only name files ``all`` requests too."""
    out = []
    for f in rule.input:
        if callable(f):
            continue
        out.append(_filled(rule, f, wildcards))
    return out


def _jobs_upstream(rules, start) -> list[tuple]:
    """The jobs ``start`` ((rule, wildcards) each) and, recursively, the job that makes each
    of their static inputs: every job of building them from scratch, once each."""
    seen: dict[tuple[str, tuple], tuple] = {}
    todo = list(start)
    by_path: dict[str, tuple | None] = {}
    while todo:
        rule, wildcards = todo.pop()
        key = (rule.name, tuple(sorted(wildcards.items())))
        if key in seen:
            continue
        seen[key] = (rule, wildcards)
        for path in _static_inputs(rule, wildcards):
            if path not in by_path:
                by_path[path] = producer(rules, path)
            if by_path[path] is not None:
                todo.append(by_path[path])
    return list(seen.values())


def runs_rule(rules, targets, name: str, default: str) -> bool:
    """Whether building ``targets`` (rule names or files, as on the command line; none: the
    rule ``default``) from scratch runs a job of the rule ``name`` (the TeX check: whether the
    article is compiled)."""
    by_name = {r.name: r for r in rules}
    start = []
    for t in targets or [default]:
        if t in by_name:
            if not by_name[t].has_wildcards():
                start.append((by_name[t], {}))
        elif (found := producer(rules, t)) is not None:
            start.append(found)
    return any(rule.name == name for rule, _ in _jobs_upstream(rules, start))


def planned_jobs(rules, target) -> dict[str, int]:
    """{rule: jobs} of building ``target`` (a rule) from scratch: the target's job, the
    job that makes each file it requests, and theirs upstream."""
    return dict(Counter(rule.name for rule, _ in _jobs_upstream(rules, [(target, {})])))


def job_count_problem(rules, target, limit: int, worst_grid: tuple | None) -> str | None:
    """The refusal when building ``target`` from scratch would run more than ``limit``
    jobs (``limits.jobs``), naming the grid that makes most of them; None otherwise."""
    total = sum(planned_jobs(rules, target).values())
    if total <= limit:
        return None
    grid = f" ({worst_grid[0]}: {worst_grid[2]:,} jobs from {worst_grid[3]})" if worst_grid else ""
    return (f"the workflow would run {total:,} jobs{grid}; allowed: at most {limit:,} jobs "
            f"(limits.jobs); raise the points per job or shrink the grid")
