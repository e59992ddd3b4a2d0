"""What the running ``snakemake`` command asks for, read from its command line.

The one module of the library that reads Snakemake's command line (with Snakemake's own
argument parser).  The Snakefile asks it two things: the targets named, so that a target
the configuration does not make is refused before any job (:mod:`vivnes.config.checks`); and
whether the command can need nothing but the main workflow, so that it need not build
the variants' modules (four more copies of every rule, about a fifth of a no-op rerun,
docs/performance.md).  When it cannot tell (a job of a cluster run, started with
``--target-jobs``; Snakemake's Python API; a command line it cannot parse; a profile
other than the workflow's own, whose options it does not read), the answers are the safe
ones: no targets known, and every module needed.
"""
from __future__ import annotations

import argparse
import functools
import os
import sys
from typing import Callable

#: Options that act on every rule of the workflow, not on the jobs of the targets: with
#: any of them the variants' rules are needed whatever the targets.
WHOLE_WORKFLOW = (
    "archive", "cleanup_metadata", "containerize", "delete_all_output", "edit_notebook",
    "export_cwl", "generate_unit_tests", "lint", "list_rules", "list_target_rules",
    "list_untracked", "print_compilation", "target_jobs",
)


@functools.lru_cache(maxsize=4)
def _parsed(argv: tuple[str, ...], profile_env: str | None) -> argparse.Namespace | None:
    """Snakemake's parser on ``argv``; its defaults read ``$SNAKEMAKE_PROFILE``, which is
    therefore part of the cache's key."""
    if "--target-jobs" in argv:  # a job of a cluster run: its rules are named by job
        return None
    try:
        from snakemake.cli import get_argument_parser

        args, _ = get_argument_parser().parse_known_args(list(argv))
    except (Exception, SystemExit):  # not Snakemake's command line
        return None
    return args


def _is_snakemake_command(argv0: str) -> bool:
    """Whether this process was started as ``snakemake`` or ``python -m snakemake`` (not
    a script of its own that calls Snakemake's API)."""
    return os.path.basename(argv0) == "snakemake" or argv0.endswith(os.path.join("snakemake", "__main__.py"))


def parsed(argv: list[str] | None = None) -> argparse.Namespace | None:
    """Snakemake's reading of the command line ``argv`` (by default this process's, if it
    is a ``snakemake`` command), or None when it is not a ``snakemake`` command that names
    its own targets."""
    if argv is None:
        if not _is_snakemake_command(sys.argv[0]):
            return None
        argv = sys.argv[1:]
    return _parsed(tuple(argv), os.environ.get("SNAKEMAKE_PROFILE"))


def command_line_targets(argv: list[str] | None = None) -> list[str]:
    """The targets given to the ``snakemake`` command that is running (empty when it
    cannot tell, or when none is given: the default target)."""
    args = parsed(argv)
    return [str(t) for t in (getattr(args, "targets", None) or [])] if args else []


#: Options whose values Snakemake takes as rules or files of the workflow, like targets.
NAMING = ("forcerun", "until", "omit_from", "prioritize")


def asks_only_for(is_known: Callable[[str], bool], argv: list[str] | None = None) -> bool:
    """True if the command certainly needs only what ``is_known`` accepts: it can be read,
    uses no profile but the workflow's own (``profiles/default``: a profile's options are
    not on the command line), names no option of :data:`WHOLE_WORKFLOW` and no ``--batch``,
    and every target it names (none: the default target) and every value of the options of
    :data:`NAMING` passes ``is_known``."""
    args = parsed(argv)
    if args is None or any(getattr(args, k, None) for k in (*WHOLE_WORKFLOW, "batch")):
        return False
    if args.profile or args.workflow_profile not in (None, "none"):  # --profile's default: $SNAKEMAKE_PROFILE
        return False
    named = [str(v) for k in NAMING for v in (getattr(args, k, None) or [])]
    return all(is_known(t) for t in [*command_line_targets(argv), *named])
