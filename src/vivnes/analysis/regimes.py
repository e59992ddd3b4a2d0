"""Regime classifier: locked / periodic oscillatory / SMR / constant-speed rotation / chaotic.

The paper (Sec. 4.1) names five responses and describes each in words; this
module turns the words into tests on the permanent regime (tau >= tau_permanent).
The tests are applied in this order, the first that holds wins:

1. ``diverged``  - the integration blew up (not one of the paper's five).
2. ``locked``    - "the NES stops its movement in a stable position": its
   angular excursion max(theta) - min(theta) < ``locked_theta_range_max`` [rad].
3. ``rotation``  - "full rotation with a near constant speed": at least
   ``rotation_min_revolutions`` net turns and std(theta') / |mean theta'| <
   ``rotation_cv_max``.
4. ``SMR``       - "alternates cyclically between constant-speed movement and
   zero-speed regions", which modulates the cylinder's envelope strongly: the
   envelope modulation of the eta maxima (see :func:`modulation`) exceeds
   ``smr_modulation_min``, and theta's range covers at least
   ``smr_min_revolutions`` full turns.  SMR is tested *before* chaos: a
   strongly modulated response is often chaotic in the Lyapunov sense (its
   bursts come at irregular times), while the paper's "chaotic" response is
   the disorganised one with little modulation and little mitigation.  The
   Lyapunov exponent is reported beside every verdict, so a chaotic SMR can
   be told from a regular one.
5. ``chaotic``   - the largest Lyapunov exponent (two nearby trajectories,
   renormalised, see :mod:`vivnes.numerics.integrate`) exceeds ``lyapunov_min``
   [1/tau].  A periodic or quasi-periodic response of this autonomous system
   has exponent 0; a finite-time estimate of 0 is O(1/T), well below the default.
6. ``periodic``  - everything else: a regular response with the NES moving
   but neither rotating steadily nor modulating the envelope.

A locked NES or a steady rotation with a positive exponent would be reported
by 2 or 3; on the paper's parameter sets these rows have exponents near 0.

The translational absorbers (the linear TMD and the cubic NES, docs/model.md §16.6)
have no angle: tests 2 and 3 (theta's range, revolutions) apply to the rotational
NES only, and SMR is the envelope test alone.  Their rows are ``diverged``,
``locked`` (the locked baseline only), ``SMR`` (envelope modulation above
``smr_modulation_min``), ``chaotic`` (exponent above ``lyapunov_min``) or
``periodic``; never ``rotation``.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

DIVERGED = "diverged"


@dataclass(frozen=True)
class RegimeThresholds:
    """Thresholds of the classifier (all configurable; see the module docstring)."""

    lyapunov_min: float = 0.01          # [1/tau]
    locked_theta_range_max: float = 0.1  # [rad]
    rotation_min_revolutions: float = 1.0
    rotation_cv_max: float = 0.25
    smr_modulation_min: float = 0.2
    smr_min_revolutions: float = 1.0

    def asdict(self) -> dict[str, float]:
        return asdict(self)


def modulation(peak_min, peak_max):
    """Envelope modulation of the eta maxima, in [0, 1]: (max - min) / (max + min)
    when the smallest maximum is positive, 1 when it is not (the envelope
    reaches zero), 0 when there are no maxima."""
    pmin, pmax = np.asarray(peak_min, float), np.asarray(peak_max, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        m = np.where(pmin > 0.0, (pmax - pmin) / (pmax + pmin), 1.0)
    return np.where(np.isfinite(pmin) & np.isfinite(pmax), np.clip(m, 0.0, 1.0), 0.0)


def classify(r, thr: RegimeThresholds = RegimeThresholds(), absorber=None) -> np.ndarray:
    """Regime of every row of ``r`` (an array of str, see the module docstring).

    ``absorber``: each row's absorber name (or one for all; default ``"rotational"``):
    the angle's tests apply to ``"rotational"`` rows only.

    ``r`` is a :class:`~vivnes.numerics.summary.BatchResult` from
    ``simulate(..., lyapunov=True)``, or any object or mapping with its
    fields ``lyapunov, theta_min, theta_max, theta_dot_mean, theta_dot_std,
    revolutions, peak_min, peak_max, blew_up, locked`` as arrays (for
    example :func:`vivnes.study.metrics.summarize` of recorded trajectories).
    Locked-baseline rows are always ``locked``.
    """
    get = (lambda k: np.atleast_1d(np.asarray(r[k]))) if isinstance(r, dict) else \
        (lambda k: np.atleast_1d(np.asarray(getattr(r, k))))
    blew_up, locked, lyap = get("blew_up").astype(bool), get("locked").astype(bool), get("lyapunov")
    if np.isnan(lyap[~locked & ~blew_up]).any():
        raise ValueError("classify: the result has no Lyapunov exponent; "
                         "simulate with lyapunov=True")
    th_range = get("theta_max") - get("theta_min")
    with np.errstate(invalid="ignore", divide="ignore"):
        cv = get("theta_dot_std") / np.abs(get("theta_dot_mean"))
    rev = get("revolutions")
    mod = modulation(get("peak_min"), get("peak_max"))
    rot = np.broadcast_to(np.asarray("rotational" if absorber is None else absorber) == "rotational",
                          lyap.shape)
    rows = zip(blew_up, locked, rot, th_range, rev, cv, mod, lyap)
    return np.array([_regime(thr, *row) for row in rows], dtype=object).astype(str)


def _regime(thr: RegimeThresholds, blew_up, locked, rot, th_range, rev, cv, mod, lyap) -> str:
    """The regime of one row of :func:`classify`, by the module's rules in their order."""
    if blew_up:
        return DIVERGED
    if locked or (rot and th_range < thr.locked_theta_range_max):
        return "locked"
    if rot and abs(rev) >= thr.rotation_min_revolutions and cv < thr.rotation_cv_max:
        return "rotation"
    if mod > thr.smr_modulation_min and (not rot or th_range >= 2 * np.pi * thr.smr_min_revolutions):
        return "SMR"
    if lyap > thr.lyapunov_min:
        return "chaotic"
    return "periodic"
