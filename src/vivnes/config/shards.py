"""How the point set of a regime map or a basin of attraction is cut into the chunks of
its jobs: how many chunks, and which rows each holds.

Apart from :mod:`vivnes.study.maps`, which evaluates a chunk, so that the workflow's job count
(:mod:`vivnes.config.limits`, run in Snakemake's own process) uses the same rule without loading
the integrators.
"""
from __future__ import annotations

import math

import numpy as np


def n_shards(n_points: int, size: int) -> int:
    """How many chunks of ``size`` points a point set of ``n_points`` makes (at least one)."""
    return max(1, math.ceil(n_points / size))


def shard_rows(n_points: int, size: int, k: int) -> np.ndarray:
    """Row numbers of chunk k (0-based) of a point set of ``n_points`` rows."""
    if not 0 <= k < n_shards(n_points, size):
        raise IndexError(f"shard {k} of {n_shards(n_points, size)}")
    return np.arange(k * size, min(n_points, (k + 1) * size), dtype=np.int64)
