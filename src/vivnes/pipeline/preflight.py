"""Faults of the machine and the checkout that would fail a job after Snakemake deleted
the outputs it was replacing, found before any job, each one line naming what to fix.

* :func:`environment_problems`: numba's environment variables the integrator cannot run
  under (``NUMBA_DISABLE_JIT=1``: the kernels are compiled ``cfunc``/``njit`` batches that
  pure Python cannot run; ``NUMBA_NUM_THREADS`` not a whole number >= 1);
* :func:`results_problem`: ``results`` that is not a directory (a regular file, a dangling
  symbolic link);
* :func:`future_mtime_problems`: a code input or result file whose modification time is in
  the future (copied from a machine with a fast clock, ``touch -d``): every job that reads
  it fails Snakemake's clock-skew check *after* running, and its outputs are lost;
* :func:`executor_problem`: the SLURM executor (``--executor slurm``, or a profile that
  names it) without ``sbatch``, or without both ``sacct`` and ``squeue``, on PATH: every job
  would fail on submission.

Knows nothing of Snakemake's objects: the Snakefile passes the paths and the parsed command
line (:func:`vivnes.pipeline.cmdline.parsed`).
"""
from __future__ import annotations

import os
import shutil
import time
from pathlib import Path
from typing import Callable, Iterable

#: A file this many seconds in the future is refused (the clocks of a file server and its
#: clients agree to well within this).
FUTURE_SLACK_S = 2.0


def environment_problems(environ=None) -> list[str]:
    """numba's environment variables that the integrator cannot run under."""
    env = os.environ if environ is None else environ
    problems = []
    if env.get("NUMBA_DISABLE_JIT", "0").strip() not in ("", "0"):
        problems.append(f"NUMBA_DISABLE_JIT={env['NUMBA_DISABLE_JIT']} is set: the integrator's kernels are "
                        "compiled batches (numba njit and cfunc) that cannot run as plain Python; unset it "
                        "(or set NUMBA_DISABLE_JIT=0)")
    threads = env.get("NUMBA_NUM_THREADS")
    if threads is not None and threads.strip() != "":
        try:
            ok = int(threads) >= 1
        except ValueError:
            ok = False
        if not ok:
            problems.append(f"NUMBA_NUM_THREADS={threads!r} is out of range; allowed: a whole number >= 1 "
                            "(or unset it: numba then uses every core)")
    return problems


def results_problem(path: str | os.PathLike = "results") -> str | None:
    """Why ``path`` cannot hold the results (None if it is a directory or absent)."""
    p = Path(path)
    if p.is_dir() or not os.path.lexists(p):
        return None
    if p.is_symlink():
        return (f"{path} is a symbolic link to {os.readlink(p)}, which does not exist (or is not a "
                f"directory); create that directory or remove the link")
    return f"{path} is a file, not a directory; move it away (the results are written into {path}/)"


def _files(roots: Iterable[str | os.PathLike]) -> Iterable[Path]:
    for root in roots:
        root = Path(root)
        if root.is_file():
            yield root
        elif root.is_dir():
            for dirpath, dirnames, filenames in os.walk(root):
                dirnames[:] = [d for d in dirnames if d != "__pycache__"]
                for name in filenames:
                    yield Path(dirpath) / name


def future_mtime_problems(roots: Iterable[str | os.PathLike], now: float | None = None,
                          most: int = 5) -> list[str]:
    """Files under ``roots`` modified more than :data:`FUTURE_SLACK_S` after ``now`` (default:
    the clock), each named with its time and the fix (at most ``most``, then a count)."""
    now = time.time() if now is None else now
    late = []
    for f in _files(roots):
        try:
            m = os.stat(f).st_mtime
        except OSError:
            continue
        if m > now + FUTURE_SLACK_S:
            late.append((f, m))

    def when(t):
        return time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(t))

    out = [f"{f}: modified {m - now:.0f} s in the future ({when(m)}, now {when(now)}); every job that "
           f"reads it would fail Snakemake's clock-skew check after running; `touch {f}` (or fix the "
           "clock) and run again" for f, m in late[:most]]
    if len(late) > most:
        out.append(f"... and {len(late) - most} more files modified in the future")
    return out


def _profiles(args) -> list[str]:
    """The ``--profile`` values of ``args`` (a list in Snakemake 9, one path before)."""
    p = getattr(args, "profile", None)
    return [] if not p else [str(x) for x in (p if isinstance(p, (list, tuple)) else [p])]


def _profile_executor(profile: str, workflow_dir: str | os.PathLike) -> str | None:
    """The ``executor:`` of a Snakemake profile given by path or by name (looked up here and
    in the workflow's ``profiles/``), or None."""
    import yaml

    for d in (Path(profile), Path(workflow_dir) / "profiles" / profile):
        cfg = d / "config.yaml"
        if cfg.is_file():
            try:
                data = yaml.safe_load(cfg.read_text()) or {}
            except (OSError, yaml.YAMLError):
                return None
            return data.get("executor") if isinstance(data, dict) else None
    return None


#: The programs each cluster executor calls, as groups of which it needs one program each
#: (snakemake-executor-plugin-slurm: sbatch to submit; sacct for the jobs' states, or squeue
#: where sacct is missing, which the plugin falls back on by itself).
EXECUTOR_PROGRAMS = {"slurm": (("sbatch",), ("sacct", "squeue"))}


def executor_problem(args, workflow_dir: str | os.PathLike,
                     which: Callable[[str], str | None] = shutil.which) -> str | None:
    """Why the executor that ``args`` (Snakemake's parsed command line, or None) asks for
    cannot submit a job here: a program it needs is not on PATH."""
    if args is None:
        return None
    executor, how = getattr(args, "executor", None), None
    if executor:
        how = f"--executor {executor}"
    else:  # a later profile overrides an earlier one
        for profile in _profiles(args):
            named = _profile_executor(profile, workflow_dir)
            if named:
                executor, how = named, f"--profile {profile}"
    missing = [g for g in EXECUTOR_PROGRAMS.get(str(executor), ()) if all(which(p) is None for p in g)]
    if not missing:
        return None
    parts = [f"{g[0]} is not on PATH" if len(g) == 1 else f"neither {' nor '.join(g)} is on PATH"
             for g in missing]
    return (f"{how} submits every job through {executor}, but {' and '.join(parts)}; run on a machine "
            f"with {executor}'s commands, or locally without {how}")


def workflow_problems(workflow_dir: str | os.PathLike, args, results: str = "results") -> list[str]:
    """Every check of this module for a run of the workflow whose checkout is ``workflow_dir``
    (holding ``workflow/``, ``src/`` and ``profiles/``), from the current directory (holding
    ``config/`` and ``results``); ``args``: :func:`vivnes.pipeline.cmdline.parsed`."""
    problems = environment_problems()
    bad_results = results_problem(results)
    problems += [bad_results] if bad_results else []
    executor = executor_problem(args, workflow_dir)
    problems += [executor] if executor else []
    base = Path(os.path.relpath(workflow_dir))
    code = [Path("config"), base / "workflow", base / "src" / "vivnes"]
    return problems + future_mtime_problems(code + ([] if bad_results else [Path(results)]))
