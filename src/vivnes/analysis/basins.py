"""What a basin grid says: which starts sit on the invariant set theta = 0, pi, and whether
the design is chaotic from almost every other start (docs/model.md §13, "Basins").

On theta(0) = 0 or pi with theta'(0) = 0 the NES stays where it is for good: theta'' =
-2 zeta_theta theta' + sin(theta) eta'' / r_r vanishes there whatever the cylinder does, so
sin(theta) = 0 and theta' = 0 hold for all tau (the NES rests along the flow, a symmetry of
the equations, not a regime the motion settles into).  The largest Lyapunov exponent of such
a start measures how unstable that set is to a push off it, not chaos on it; a basin
figure draws these starts as their own class.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

#: the class of the starts on the invariant set
INVARIANT = "invariant set"
#: "chaotic from almost every start": at least this fraction of the starts off the set
ALMOST_EVERY = 0.99


def on_invariant_set(theta0, theta_dot0) -> np.ndarray:
    """Is each start (theta(0) [rad], theta'(0) [rad per unit tau]) on the invariant set
    theta = 0, pi (mod 2 pi) with theta' = 0?  theta(0) within 1e-9 rad of a multiple of pi."""
    theta0, theta_dot0 = np.asarray(theta0, float), np.asarray(theta_dot0, float)
    k = np.round(theta0 / np.pi)
    return (np.abs(theta0 - k * np.pi) <= 1e-9) & (theta_dot0 == 0.0)


def basin_classes(df: pd.DataFrame) -> np.ndarray:
    """The class of each start: :data:`INVARIANT` on the invariant set, else its regime."""
    return np.where(on_invariant_set(df.theta0, df.theta_dot0), INVARIANT, df.regime.astype(str))


def chaos_summary(df: pd.DataFrame, lyapunov_min: float) -> dict:
    """Over the starts off the invariant set: ``n`` of them, ``n_chaotic`` with a largest
    Lyapunov exponent above ``lyapunov_min`` [1/tau], and ``almost_every`` (at least
    :data:`ALMOST_EVERY` of them chaotic)."""
    off = ~on_invariant_set(df.theta0, df.theta_dot0)
    n = int(off.sum())
    n_chaotic = int((np.asarray(df.lyapunov, float)[off] > lyapunov_min).sum())
    return {"n": n, "n_chaotic": n_chaotic, "almost_every": bool(n and n_chaotic >= ALMOST_EVERY * n)}
