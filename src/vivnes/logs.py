"""Logging for batch jobs: one log file per job, and the parameters it runs."""
from __future__ import annotations

import json
import logging
import sys


def job_logger(path: str | None, name: str = "vivnes") -> logging.Logger:
    """A logger writing to ``path`` (and to stderr), with timestamps."""
    log = logging.getLogger(name)
    log.setLevel(logging.INFO)
    log.handlers.clear()
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(message)s")
    for h in ([logging.FileHandler(path, mode="w")] if path else []) + [logging.StreamHandler(sys.stderr)]:
        h.setFormatter(fmt)
        log.addHandler(h)
    return log


def describe(**params) -> str:
    """The parameters of a job as one JSON line (for its log)."""
    return json.dumps(params, sort_keys=True, default=str)
