"""Poincaré sections of a sampled trajectory: the states where a signal crosses zero upwards.

For the phase portraits (``results/fig_phase.pdf``) the section is taken at the wake's
zero up-crossings (``q`` crosses 0 from below), once per wake cycle: a periodic response
gives one point, a response on a torus or an SMR cycle a closed curve or a family of
points, a chaotic one a cloud.
"""
from __future__ import annotations

import numpy as np


def up_crossings(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Where the samples ``q`` cross 0 upwards: the index ``k`` of the sample before each
    crossing (``q[k] < 0 <= q[k + 1]``) and the fraction ``s`` in [0, 1] of the step at
    which the straight line between the two samples reaches 0."""
    q = np.asarray(q, float)
    k = np.flatnonzero((q[:-1] < 0.0) & (q[1:] >= 0.0))
    s = -q[k] / (q[k + 1] - q[k])
    return k, s


def poincare_section(tau: np.ndarray, q: np.ndarray, *states: np.ndarray) -> tuple[np.ndarray, ...]:
    """The section at the zero up-crossings of ``q`` (sampled at the times ``tau``),
    each quantity interpolated linearly between the two samples around the crossing.

    Returns ``(tau_c, *states_c)``: the crossing times (in the unit of ``tau``) and each of
    ``states`` there (in its own unit), one entry per crossing, in time order.  A sample
    exactly at 0 after a negative one is a crossing; one at 0 between two negative samples
    (a touch) is one too, as the samples cannot tell it from a crossing.
    """
    k, s = up_crossings(q)

    def at(x):
        x = np.asarray(x, float)
        return x[k] + s * (x[k + 1] - x[k])

    return (at(tau), *(at(x) for x in states))
