"""Logging for batch jobs: one log file per job, the parameters it runs, and its failure.

:func:`job_logger` also routes an uncaught exception, with its traceback, into the
job's log file before the process exits non-zero, so a failed job's log says why.
"""
from __future__ import annotations

import json
import logging
import sys


def job_logger(path: str | None, name: str = "vivnes") -> logging.Logger:
    """A logger writing to ``path`` (and to stderr), with timestamps.

    From here on an uncaught exception is logged (traceback included) before Python's
    own handler runs, so the job still fails with a non-zero exit status.
    """
    log = logging.getLogger(name)
    log.setLevel(logging.INFO)
    log.handlers.clear()
    log.propagate = False
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(message)s")
    for h in ([logging.FileHandler(path, mode="w")] if path else []) + [logging.StreamHandler(sys.stderr)]:
        h.setFormatter(fmt)
        log.addHandler(h)
    if path:
        sys.excepthook = _logging_excepthook(log, sys.__excepthook__)
    return log


def _logging_excepthook(log: logging.Logger, previous):
    def hook(kind, value, tb):
        if not issubclass(kind, KeyboardInterrupt):
            # to the file handlers only: Python's own handler prints it to stderr next
            for h in log.handlers:
                if isinstance(h, logging.FileHandler):
                    h.handle(log.makeRecord(log.name, logging.ERROR, "", 0, "job failed",
                                            None, (kind, value, tb)))
                    h.flush()
        previous(kind, value, tb)

    return hook


def describe(**params) -> str:
    """The parameters of a job as one JSON line (for its log)."""
    return json.dumps(params, sort_keys=True, default=str)
