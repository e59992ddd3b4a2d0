"""Regime maps and basins of attraction: large point sets, evaluated in shards.

A point set is a table whose columns are :class:`~vivnes.params.Parameters`
fields (U, m_r, r_r, zeta_theta, theta0, theta_dot0, ...), in a fixed order.
:func:`shard` cuts it into chunks of ``size`` rows; :func:`evaluate` runs
one chunk (designs and their locked baselines in one batched call).  Because
each trajectory's arithmetic does not depend on its batch, gathering the
chunks gives the same table, bit for bit, whatever the chunk size.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .cases import run_with_baseline
from .params import Parameters

#: Columns of an evaluated point (after the point set's own columns).
RESULT_COLUMNS = ("Omega", "A", "A_LO", "S", "regime", "lyapunov", "nes_share", "blew_up")


def map_points(U: np.ndarray, vary: str, values: np.ndarray, fixed: dict) -> pd.DataFrame:
    """The (U, vary) grid at the ``fixed`` design fields; rows: ``vary`` outer, U inner."""
    V, UU = np.meshgrid(np.asarray(values, float), np.asarray(U, float), indexing="ij")
    df = pd.DataFrame({"U": UU.ravel(), vary: V.ravel()})
    for k, v in fixed.items():
        df[k] = float(v)
    return df


def basin_points(theta0: np.ndarray, theta_dot0: np.ndarray, design: dict) -> pd.DataFrame:
    """The (theta(0), theta'(0)) grid for one design; rows: theta0 outer."""
    T, TD = np.meshgrid(np.asarray(theta0, float), np.asarray(theta_dot0, float), indexing="ij")
    df = pd.DataFrame({"theta0": T.ravel(), "theta_dot0": TD.ravel()})
    for k, v in design.items():
        df[k] = float(v)
    return df


def n_shards(n_points: int, size: int) -> int:
    return max(1, math.ceil(n_points / size))


def shard(points: pd.DataFrame, size: int, k: int) -> pd.DataFrame:
    """Chunk k (0-based) of ``points``, ``size`` rows each (the last may be shorter)."""
    if not 0 <= k < n_shards(len(points), size):
        raise IndexError(f"shard {k} of {n_shards(len(points), size)}")
    return points.iloc[k * size:(k + 1) * size]


def evaluate(points: pd.DataFrame, base: Parameters, thresholds=None, **kw) -> pd.DataFrame:
    """Every point of ``points`` (fields replacing those of ``base``): A, A_LO, S,
    the regime and the chaos indicator (largest Lyapunov exponent), blow-up flag."""
    cols = list(points.columns)
    params = [base.replace(**{c: float(v) for c, v in zip(cols, row)})
              for row in points.itertuples(index=False)]
    table = run_with_baseline(params, thresholds=thresholds, **kw).table()
    out = points.reset_index(drop=True).copy()
    for c in RESULT_COLUMNS:
        out[c] = table[c].to_numpy()
    return out


def evaluate_shard(points: pd.DataFrame, size: int, k: int, base: Parameters, log=None,
                   thresholds=None, **kw) -> pd.DataFrame:
    """:func:`evaluate` of chunk k of ``points``; blown-up points are named in ``log``."""
    part = shard(points, size, k)
    table = evaluate(part, base, thresholds, **kw)
    if log is not None:
        log.info("shard %d: %d of %d points", k, len(part), len(points))
        for row in table[table.blew_up].itertuples(index=False):
            log.warning("blow-up: %s", {c: getattr(row, c) for c in points.columns})
        log.info("done: %d blown up", int(table.blew_up.sum()))
    return table
