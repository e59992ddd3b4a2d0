"""Equations of motion: the paper's Eq. (2) and the locked-NES baseline.

State, in this order everywhere in vivnes::

    (eta, eta', theta, theta', q, q')      ' = d/dtau,  tau = omega t

with eta = y/D, theta the NES angle [rad] and q = 2 C_L / C_L0 the wake variable.

The two functions below are the only place the equations are written.  They
are compiled with numba and called by the batched integrator; they are also
plain Python callables (scalar arguments), used by the reference solver and
by the tests against the symbolic derivation.
"""
from __future__ import annotations

from .target import njit
from .trig import sincos


@njit(cache=True, inline="always", error_model="numpy")
def eom_nes(eta, eta_d, theta, theta_d, q, q_d,
            a, r_r, zeta, c_d, c_l, zeta_theta, lam, Omega, A0):
    """Accelerations of the cylinder + wake + rotational NES, paper Eq. (2).

    Eq. (2), with the lift term made dimensionless (docs/model.md §3.2)::

        eta'' + (2 zeta + c_d) eta' + eta - c_l q = a r_r (theta'' sin(theta) + theta'^2 cos(theta))
        theta'' + 2 zeta_theta theta'           = (1 / r_r) eta'' sin(theta)
        q'' + lam Omega (q^2 - 1) q' + Omega^2 q = A0 eta''

    The first two lines couple eta'' and theta'' through the mass matrix
    ``[[1, -a r_r s], [-s / r_r, 1]]`` (s = sin theta), whose determinant
    ``1 - a s^2`` is >= 1 - a > 0; it is inverted in closed form.

    Parameters (all dimensionless): ``a = m_r/(1+m_r)``, ``r_r = r_0/D``,
    ``zeta`` structural damping ratio, ``c_d`` fluid damping, ``c_l`` lift
    coupling, ``zeta_theta`` NES damping ratio, ``lam`` van der Pol lambda,
    ``Omega = omega_f/omega``, ``A0`` acceleration coupling.

    Returns ``(eta'', theta'', q'')``.
    """
    s, c = sincos(theta)
    f_eta = -(2.0 * zeta + c_d) * eta_d - eta + c_l * q + a * r_r * theta_d * theta_d * c
    f_theta = -2.0 * zeta_theta * theta_d
    eta_dd = (f_eta + a * r_r * s * f_theta) / (1.0 - a * s * s)
    theta_dd = f_theta + s * eta_dd / r_r
    q_dd = -lam * Omega * (q * q - 1.0) * q_d - Omega * Omega * q + A0 * eta_dd
    return eta_dd, theta_dd, q_dd


@njit(cache=True, inline="always", error_model="numpy")
def eom_locked(eta, eta_d, q, q_d, zeta, c_d, c_l, lam, Omega, A0):
    """Accelerations of the baseline "LO": the NES attached but unable to rotate.

    Paper Sec. 3 ("compared to the system with the absorber attached but
    unable to rotate"): the same total mass m + m_n and the same omega, theta
    frozen, so the right-hand side of Eq. (2)'s first line vanishes and its
    second line drops out::

        eta'' + (2 zeta + c_d) eta' + eta - c_l q = 0
        q'' + lam Omega (q^2 - 1) q' + Omega^2 q  = A0 eta''

    Returns ``(eta'', q'')``.
    """
    eta_dd = -(2.0 * zeta + c_d) * eta_d - eta + c_l * q
    q_dd = -lam * Omega * (q * q - 1.0) * q_d - Omega * Omega * q + A0 * eta_dd
    return eta_dd, q_dd


@njit(cache=True, inline="always", error_model="numpy")
def energies(eta, eta_d, sin_theta, cos_theta, theta_d, a, r_r):
    """Mechanical energies made dimensionless by k D^2 (docs/model.md §8.3).

    ``E_LO = (1 - a) eta'^2 / 2 + eta^2 / 2`` (cylinder kinetic + spring),
    ``E_NES = a [(eta' - r_r theta' sin theta)^2 + (r_r theta' cos theta)^2] / 2``
    (NES point-mass kinetic energy; the pendulum is horizontal, so no potential).
    Takes sin and cos of theta so that callers share them; arithmetic only, so
    it works on scalars and on numpy arrays alike.

    Returns ``(E_LO, E_NES)``.
    """
    e_lo = 0.5 * (1.0 - a) * eta_d * eta_d + 0.5 * eta * eta
    vx = eta_d - r_r * theta_d * sin_theta
    vy = r_r * theta_d * cos_theta
    e_nes = 0.5 * a * (vx * vx + vy * vy)
    return e_lo, e_nes
