"""The largest RK4 step the configured physics lets the integrator take (docs/model.md §7.5).

Classical RK4 advances ``y' = s y`` by the factor ``R(s dtau) = 1 + z + z^2/2 + z^3/6 +
z^4/24`` (``z = s dtau``).  On an oscillation ``s = ±i w`` it is stable up to ``w dtau =
2 sqrt 2`` (:data:`RK4_IMAG_LIMIT`), and below that it adds a numerical damping ratio
``zeta_num(y) = -ln|R(iy)| / y ≈ y^5 / 144`` and a relative frequency error
``|arg R(iy) - y| / y ≈ y^4 / 120`` (``y = w dtau``); on a decay ``s = -r`` it is stable up
to ``r dtau = 2.785`` (:data:`RK4_REAL_LIMIT`).  :func:`time_scales` lists the linear time
scales of a design, which do not depend on the state: the structure's frequency (at most
``sqrt(1 + m_r)``, the mass matrix's largest stiffening), the wake's ``Omega``, a TMD's
``f sqrt(1 + m_r)``, each with its own damping ratio, and the absorbers' decay rates.
:func:`dt_bound` is the largest step at which, at every one of them,

* the numerical damping is at most ``rel_tol`` x the oscillator's own damping ratio (a
  resonant amplitude goes as 1 / damping, so its relative error stays near ``rel_tol``),
* the frequency error is at most ``rel_tol`` (the lock-in is a frequency ratio), and
* a decay rate stays inside the stability interval.

The scales that grow with the state (the NES's rotation rate theta', its pendulum
frequency ``sqrt(|eta''| / r_r)`` in the structure's acceleration, a cubic NES's
``sqrt(3 kappa) |xi|``) are not known before a run; the review judges them after it
(RK4 at ``review.accuracy.dt_fine`` and DOP853), and ``vivnes simulate --check`` does for
one design.
"""
from __future__ import annotations

import math

from vivnes.model.params import Parameters

#: |R(iy)| = 1 at y = 2 sqrt 2: RK4's stability limit on the imaginary axis.
RK4_IMAG_LIMIT = 2.0 * math.sqrt(2.0)
#: R(-x) = 1 again at x = 2.785... (R > 0 on the real axis): RK4's stability limit on the negative real axis.
RK4_REAL_LIMIT = 2.785293563405282
#: The accuracy a step must keep when no configuration names one (``vivnes simulate``):
#: the default of ``review.accuracy.rel_tol``.
DEFAULT_REL_TOL = 0.01


def _R(z: complex) -> complex:
    return 1 + z + z * z / 2 + z ** 3 / 6 + z ** 4 / 24


def numerical_damping(y: float) -> float:
    """The damping ratio RK4 adds to an undamped oscillation at ``y`` = frequency x step."""
    return -math.log(abs(_R(1j * y))) / y


def frequency_error(y: float) -> float:
    """RK4's relative frequency error on an oscillation at ``y`` = frequency x step."""
    return abs(math.atan2(_R(1j * y).imag, _R(1j * y).real) - y) / y


def _largest_y(error, most: float) -> float:
    """The largest y in (0, RK4_IMAG_LIMIT) with ``error(y) <= most`` (both errors rise
    monotonically on (0, 2); bisection to 1e-12)."""
    lo, hi = 0.0, 2.0
    if error(hi) <= most:
        return hi
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if error(mid) <= most else (lo, mid)
    return lo


def time_scales(p: Parameters) -> list[tuple[str, str, float, float]]:
    """The linear time scales of design ``p``: (name, ``oscillation`` or ``decay``, its
    rate [1/tau], the oscillator's own damping ratio, NaN for a decay)."""
    grow = math.sqrt(1.0 + p.m_r)
    out = [(f"the structure (sqrt(1 + m_r) = {grow:.4g})", "oscillation", grow, p.zeta + p.c_d / 2),
           (f"the wake (Omega = {p.Omega:.4g})", "oscillation", p.Omega, p.lam / 2)]
    if p.absorber == "rotational":
        out.append((f"the NES damping (2 zeta_theta = {2 * p.zeta_theta:.4g})", "decay", 2 * p.zeta_theta,
                    math.nan))
    elif p.absorber == "tmd":
        out.append((f"the TMD (f sqrt(1 + m_r) = {p.f * grow:.4g})", "oscillation", p.f * grow, p.zeta_a))
    else:
        out.append((f"the cubic NES damping (2 zeta_a = {2 * p.zeta_a:.4g})", "decay", 2 * p.zeta_a,
                    math.nan))
    return out


def within_bound(p: Parameters, dt: float, rel_tol: float = DEFAULT_REL_TOL) -> bool:
    """Does step ``dt`` keep design ``p`` within :func:`dt_bound` (without computing it)?"""
    for _, kind, rate, zeta in time_scales(p):
        y = rate * dt
        if not y > 0:
            continue
        if kind == "decay":
            if y > RK4_REAL_LIMIT:
                return False
        elif y >= 2.0 or frequency_error(y) > rel_tol or (zeta > 0 and numerical_damping(y) > rel_tol * zeta):
            return False
    return True


def dt_bound(p: Parameters, rel_tol: float = DEFAULT_REL_TOL) -> tuple[float, str]:
    """(the largest step [tau] design ``p`` allows at accuracy ``rel_tol``, the time scale
    that sets it)."""
    best, why = math.inf, ""
    for name, kind, rate, zeta in time_scales(p):
        if not rate > 0:
            continue
        if kind == "decay":
            dt = RK4_REAL_LIMIT / rate
        else:
            y = _largest_y(frequency_error, rel_tol)
            if zeta > 0:
                y = min(y, _largest_y(numerical_damping, rel_tol * zeta))
            dt = y / rate
        if dt < best:
            best, why = dt, name
    return best, why


#: The config key that lets a run take a step past the bound.
OVERRIDE_KEY = "run.dt_override"


def override_note(run: dict) -> str:
    """The sentence the claims report carries under ``run.dt_override: true`` ("" without)."""
    if not run.get("dt_override", False):
        return ""
    return (f"**This run took run.dt = {run['dt']:g} under {OVERRIDE_KEY}: true**, past the step the "
            "configured physics allows at review.accuracy.rel_tol (docs/model.md §7.5); read its "
            "verdicts as those of an integrator that may not resolve the dynamics.")
