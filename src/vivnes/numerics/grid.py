"""The Delta-tau sample grid shared by every integrator and by the metrics (no numba here).

Samples sit at tau_k = k dt, k = 0, 1, ...; a time tau is reached at the first
sample index k with k dt >= tau, up to ``GRID_EPS`` steps of rounding slack so
that tau_end / dt = 20000.000000000004 does not add a step.
"""
from __future__ import annotations

import math

GRID_EPS = 1e-9  # [steps] rounding slack of :func:`sample_index`


def sample_index(tau: float, dt: float) -> int:
    """The first sample index k with k dt >= tau (up to ``GRID_EPS`` steps); tau >= 0 [-], dt > 0 [-]."""
    return math.ceil(tau / dt - GRID_EPS)
