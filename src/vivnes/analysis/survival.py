"""Does an optimum's band suppression survive a converged integrator?  Table arithmetic
on :func:`vivnes.study.accuracy.compare_optima`'s rows, apart from the integrators (the table
job that reads those rows runs none).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from vivnes.analysis.efficiency import suppression

#: the three integrators, in the order of the table's columns
INTEGRATORS = ("rk4", "rk4_fine", "dop853")
#: each RK4 run's reference: DOP853 sampled on the same grid (Delta-tau, or dt_fine)
REFERENCE = {"rk4": "dop853", "rk4_fine": "dop853_fine"}


def band_suppression(A: np.ndarray, A_LO: np.ndarray) -> float:
    """A design's band suppression S = 1 - mean A / mean A_LO [-] over its flow points
    (the quantity the PSO criterion ``S`` maximises, :func:`vivnes.study.objective.cost_S`)."""
    return float(suppression(np.mean(np.asarray(A, float)), np.mean(np.asarray(A_LO, float))))


def optima_survival(points: pd.DataFrame, S_tol: float) -> pd.DataFrame:
    """Does each optimum's band S hold under the converged integrator?

    Parameters
    ----------
    points : :func:`vivnes.study.accuracy.compare_optima` (one row per optimum and flow point)
    S_tol : the largest |S_dop853 - S_rk4| [-] for which the optimum's band S holds

    Returns
    -------
    pandas.DataFrame
        One row per optimum (criterion, flow; the optima table's order): m_r, r_r, n_flow,
        S_table (the optima table's S), the band S under each integrator ``S_rk4``,
        ``S_rk4_fine``, ``S_dop853`` (:func:`band_suppression` of that integrator's A and
        A_LO; the reference sampled on the Delta-tau grid), ``dS_rk4`` = |S_dop853 - S_rk4|,
        ``dS_rk4_fine`` (against the reference on the dt_fine grid, ``S_dop853_fine``, when
        ``points`` has it, else against ``S_dop853``), ``n_dependent`` (flow points flagged
        ``integrator_dependent``) and ``S_holds`` (dS_rk4 <= S_tol).
    """
    rows = []
    for (criterion, flow), g in points.groupby(["criterion", "flow"], sort=False):
        row = {"criterion": criterion, "flow": flow, "m_r": float(g.m_r.iloc[0]),
               "r_r": float(g.r_r.iloc[0]), "n_flow": len(g), "S_table": float(g.S_table.iloc[0])}
        names = [*INTEGRATORS, *(["dop853_fine"] if "A_dop853_fine" in g else [])]
        for name in names:
            row[f"S_{name}"] = band_suppression(g[f"A_{name}"], g[f"A_LO_{name}"])
        for name, ref in REFERENCE.items():
            ref = ref if f"S_{ref}" in row else "dop853"
            row[f"dS_{name}"] = abs(row[f"S_{ref}"] - row[f"S_{name}"])
        row["n_dependent"] = int(g.integrator_dependent.astype(bool).sum())
        row["S_holds"] = bool(row["dS_rk4"] <= S_tol)
        rows.append(row)
    return pd.DataFrame(rows)
