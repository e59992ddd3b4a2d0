"""The outputs a run replaces, kept until it succeeds.

Snakemake deletes a job's outputs when the job starts, so a job that then fails (a swarm
whose every particle blew up, a clock-skew error, a cluster executor that cannot submit)
leaves nothing where a good file was.  Before any job starts, the main workflow links
every existing output of the jobs it is about to run into ``results/.previous/``
(:func:`keep_previous`; a hard link, so nothing is copied, and a killed run keeps them
too).  A run that succeeds drops the copies of the files it rebuilt (:func:`drop_previous`),
and keeps those of an earlier failed run's jobs that it did not run; one that fails leaves
them and says where (:func:`previous_note`).  They are not put back in place: an old file
where Snakemake has no record of it would look up to date.  The folder is hidden, so
nothing in it is a result (:func:`vivnes.pipeline.archive.is_result`).
"""
from __future__ import annotations

import os
import shutil

PREVIOUS = os.path.join("results", ".previous")


def keep_previous(outputs, root: str = ".") -> int:
    """Link (or copy, across file systems) each existing file of ``outputs`` into
    ``results/.previous/<its path>``, replacing an older copy of it; the number kept."""
    kept = 0
    for out in outputs:
        src = os.path.join(root, out)
        if not os.path.isfile(src) or os.path.isabs(out) or out.startswith(".."):
            continue
        dst = os.path.join(root, PREVIOUS, os.path.normpath(out))
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        if os.path.lexists(dst):
            os.remove(dst)
        try:
            os.link(src, dst)
        except OSError:
            shutil.copy2(src, dst)
        kept += 1
    return kept


def drop_previous(outputs, root: str = ".") -> int:
    """Drop the kept copy of each file of ``outputs`` (a successful run's, rebuilt), and the
    folders that leaves empty; the number of kept copies that remain (other jobs' outputs,
    which an earlier run failed to rebuild)."""
    folder = os.path.join(root, PREVIOUS)
    for out in outputs:
        kept = os.path.join(folder, os.path.normpath(out))
        if not (os.path.isabs(out) or out.startswith("..")) and os.path.lexists(kept):
            os.remove(kept)
    for sub, _, _ in sorted(os.walk(folder), reverse=True):  # deepest first
        if not os.listdir(sub):
            os.rmdir(sub)
    return _kept_count(folder)


def _kept_count(folder: str) -> int:
    return sum(len(files) for _, _, files in os.walk(folder)) if os.path.isdir(folder) else 0


def previous_note(root: str = ".") -> str | None:
    """The line a failed run prints: how many replaced outputs are kept, and where."""
    n = _kept_count(os.path.join(root, PREVIOUS))
    if not n:
        return None
    return (f"vivnes: the {n} output files the run was replacing are kept in {PREVIOUS}/ (under "
            f"their own paths) until a run rebuilds them; a failed job's outputs are not put back "
            f"in place, since an old file there would look up to date")


def kept_note(n: int) -> str | None:
    """The line a successful run prints when copies kept by an earlier failed run remain."""
    if not n:
        return None
    return (f"vivnes: {n} output files an earlier run failed to rebuild are still kept in {PREVIOUS}/ "
            f"(under their own paths), until a run rebuilds them")
