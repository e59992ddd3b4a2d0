"""Regime maps and basins of attraction: large point sets, evaluated in shards.

A point set is a table whose columns are :class:`~vivnes.model.params.Parameters`
fields (U, m_r, r_r, zeta_theta, theta0, theta_dot0, ...), in a fixed order.
:func:`shard` cuts it into chunks of ``size`` rows; :func:`evaluate` runs
one chunk (designs and their locked baselines in one batched call).  Because
each trajectory's arithmetic does not depend on its batch, gathering the
chunks gives the same table, bit for bit, whatever the chunk size.
:func:`map_shard` and :func:`basin_shard` build one chunk's rows straight from
the grid specifications (O(chunk), never the whole grid): a shard job of a
map of millions of points costs what its own points cost.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from vivnes.study.cases import run_with_baseline
from vivnes.model.params import Parameters
from vivnes.config.shards import shard_rows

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


def linspace_at(start: float, stop: float, n: int, idx: np.ndarray) -> np.ndarray:
    """``np.linspace(start, stop, n)[idx]``, bit for bit, without building the grid."""
    idx = np.asarray(idx, dtype=np.int64)
    start, stop = float(start), float(stop)
    if n == 1:
        return np.full(idx.shape, start)
    step = (stop - start) / (n - 1)
    if step == 0:
        y = idx / (n - 1) * (stop - start)
    else:
        y = idx * step
    y = y + start
    return np.where(idx == n - 1, stop, y)


def map_shard(U: dict, vary: str, values: dict, fixed: dict, size: int, k: int) -> pd.DataFrame:
    """Chunk k of :func:`map_points` on the grids ``U`` and ``values`` ({start, stop, n}),
    computed from the grid specifications: O(size), whatever the map's size."""
    nU = int(U["n"])
    rows = shard_rows(int(values["n"]) * nU, size, k)
    df = pd.DataFrame({"U": linspace_at(U["start"], U["stop"], nU, rows % nU),
                       vary: linspace_at(values["start"], values["stop"], int(values["n"]), rows // nU)})
    for key, v in fixed.items():
        df[key] = float(v)
    return df.set_axis(rows)


def basin_shard(theta0_n: int, theta_dot0: dict, design: dict, size: int, k: int) -> pd.DataFrame:
    """Chunk k of :func:`basin_points` with theta(0) on ``theta0_n`` even steps of
    [0, 2 pi) and theta'(0) on the grid ``theta_dot0``: O(size)."""
    nd = int(theta_dot0["n"])
    rows = shard_rows(int(theta0_n) * nd, size, k)
    df = pd.DataFrame({"theta0": (rows // nd) * (2 * np.pi / theta0_n),
                       "theta_dot0": linspace_at(theta_dot0["start"], theta_dot0["stop"], nd, rows % nd)})
    for key, v in design.items():
        df[key] = float(v)
    return df.set_axis(rows)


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


def evaluate_part(part: pd.DataFrame, k: int, n_total: int, base: Parameters, log=None,
                  thresholds=None, **kw) -> pd.DataFrame:
    """:func:`evaluate` of ``part``, chunk k of a point set of ``n_total`` points (from
    :func:`map_shard` or :func:`basin_shard`); blown-up points are named in ``log``."""
    table = evaluate(part, base, thresholds, **kw)
    if log is not None:
        log.info("shard %d: %d of %d points", k, len(part), n_total)
        for row in table[table.blew_up].itertuples(index=False):
            log.warning("blow-up: %s", {c: getattr(row, c) for c in part.columns})
        log.info("done: %d blown up", int(table.blew_up.sum()))
    return table
