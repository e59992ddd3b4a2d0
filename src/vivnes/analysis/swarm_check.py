"""The swarm against the grid: each PSO optimum's best cost beside the best of the dense
landscape of its flow reading (docs/model.md §11.2)."""
from __future__ import annotations

import numpy as np
import pandas as pd


def swarm_check(runs: list[dict], landscapes: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """One row per run: the swarm's best cost and design, the grid's, the grid's spacing, and
    whether the swarm is at least as good.

    ``runs`` are the metadata of :func:`vivnes.study.swarm.run_pso` outputs (criterion, flow,
    best_m_r, best_r_r, best_cost); ``landscapes`` the
    :func:`vivnes.study.objective.landscape` tables by flow name.  Costs as the swarm minimises
    them [-]."""
    checks = []
    for r in runs:
        land = landscapes[r["flow"]]
        k = int(np.argmin(land[f"cost_{r['criterion']}"].to_numpy()))
        gm, gr = np.unique(land.m_r), np.unique(land.r_r)
        checks.append({"criterion": r["criterion"], "flow": r["flow"], "pso_cost": r["best_cost"],
                       "grid_cost": float(land[f"cost_{r['criterion']}"].iloc[k]),
                       "pso_m_r": r["best_m_r"], "pso_r_r": r["best_r_r"],
                       "grid_m_r": float(land.m_r.iloc[k]), "grid_r_r": float(land.r_r.iloc[k]),
                       "dm_r": float(gm[1] - gm[0]), "dr_r": float(gr[1] - gr[0]),
                       "pso_at_least_as_good": r["best_cost"]
                       <= float(land[f"cost_{r['criterion']}"].iloc[k])})
    return pd.DataFrame(checks)
