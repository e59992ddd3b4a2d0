"""Equations of motion: the paper's Eq. (2), the locked-NES baseline and the two
translational absorbers (linear TMD, cubic NES; docs/model.md §16).

State, in this order everywhere in vivnes::

    (eta, eta', x, x', q, q')      ' = d/dtau,  tau = omega t

with eta = y/D, x the absorber's coordinate (theta, the NES angle [rad], for the
rotational NES; xi = (y_a - y)/D for the TMD and the cubic NES) and
q = 2 C_L / C_L0 the wake variable.

The functions below are the only place the equations are written.  They
are compiled with numba and called by the batched integrator; they are also
plain Python callables (scalar arguments), used by the reference solver and
by the tests against the symbolic derivation.
"""
from __future__ import annotations

from vivnes.jit.target import njit
from vivnes.jit.trig import sincos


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


@njit(cache=True, error_model="numpy")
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


@njit(cache=True, inline="always", error_model="numpy")
def eom_translational(eta, eta_d, xi, xi_d, q, q_d, a, zeta, c_d, c_l, d_a, k_1, k_3, lam, Omega, A0):
    """Accelerations of the cylinder + wake + a translational absorber (docs/model.md §16.1).

    The absorber, mass m_a = m_r m, moves along y; xi = (y_a - y)/D.  Newton's law for
    the cylinder and for the absorber, divided by (m + m_a) omega^2 D and m_a omega^2 D::

        eta'' + a xi''  = F1 = -(2 zeta + c_d) eta' - eta + c_l q
        eta'' + xi''    = F2 = -d_a xi' - k_1 xi - k_3 xi^3
        q'' + lam Omega (q^2 - 1) q' + Omega^2 q = A0 eta''

    so ``xi'' = (F2 - F1) / (1 - a)`` and ``eta'' = F1 - a xi''``.  The linear TMD is
    ``d_a = 2 zeta_a f, k_1 = f^2, k_3 = 0`` (:func:`eom_tmd`), the cubic NES
    ``d_a = 2 zeta_a, k_1 = 0, k_3 = kappa`` (:func:`eom_cubic`): one compiled
    right-hand side serves both.  All arguments dimensionless.

    Returns ``(eta'', xi'', q'')``.
    """
    f1 = -(2.0 * zeta + c_d) * eta_d - eta + c_l * q
    f2 = -d_a * xi_d - k_1 * xi - k_3 * xi * xi * xi
    xi_dd = (f2 - f1) / (1.0 - a)
    eta_dd = f1 - a * xi_dd
    q_dd = -lam * Omega * (q * q - 1.0) * q_d - Omega * Omega * q + A0 * eta_dd
    return eta_dd, xi_dd, q_dd


def translational_coefficients(absorber: str, f: float, zeta_a: float,
                               kappa: float) -> tuple[float, float, float]:
    """``(d_a, k_1, k_3)`` of :func:`eom_translational` for ``absorber`` "tmd" or "cubic"
    (docs/model.md §16.2): the dashpot, linear and cubic spring coefficients [-]."""
    if absorber == "tmd":
        return 2.0 * zeta_a * f, f * f, 0.0
    if absorber == "cubic":
        return 2.0 * zeta_a, 0.0, kappa
    raise ValueError(f"translational_coefficients: {absorber!r} is not a translational absorber")


def eom_tmd(eta, eta_d, xi, xi_d, q, q_d, a, zeta, c_d, c_l, f, zeta_a, lam, Omega, A0):
    """Linear tuned mass damper: F2 = -2 zeta_a f xi' - f^2 xi, f = omega_a / omega,
    zeta_a = c_a / (2 m_a omega_a) (docs/model.md §16.2).  Returns ``(eta'', xi'', q'')``."""
    d_a, k_1, k_3 = translational_coefficients("tmd", f, zeta_a, 0.0)
    return eom_translational(eta, eta_d, xi, xi_d, q, q_d, a, zeta, c_d, c_l, d_a, k_1, k_3,
                             lam, Omega, A0)


def eom_cubic(eta, eta_d, xi, xi_d, q, q_d, a, zeta, c_d, c_l, zeta_a, kappa, lam, Omega, A0):
    """Cubic translational NES: F2 = -2 zeta_a xi' - kappa xi^3, kappa = k3 D^2 / (m_a omega^2),
    zeta_a = c_a / (2 m_a omega) (docs/model.md §16.2).  Returns ``(eta'', xi'', q'')``."""
    d_a, k_1, k_3 = translational_coefficients("cubic", 0.0, zeta_a, kappa)
    return eom_translational(eta, eta_d, xi, xi_d, q, q_d, a, zeta, c_d, c_l, d_a, k_1, k_3,
                             lam, Omega, A0)


@njit(cache=True, error_model="numpy")
def energies_translational(eta, eta_d, xi, xi_d, a, k_1, k_3):
    """Mechanical energies of a translational absorber by k D^2 (docs/model.md §16.3).

    ``E_LO = (1 - a) eta'^2 / 2 + eta^2 / 2`` as for the NES, and the absorber's
    kinetic plus spring energy ``E_abs = a (eta' + xi')^2 / 2 + a (k_1 xi^2 / 2 + k_3 xi^4 / 4)``
    (TMD: a f^2 xi^2 / 2; cubic NES: a kappa xi^4 / 4).  Arithmetic only (scalars
    or numpy arrays).

    Returns ``(E_LO, E_abs)``.
    """
    e_lo = 0.5 * (1.0 - a) * eta_d * eta_d + 0.5 * eta * eta
    v = eta_d + xi_d
    x2 = xi * xi
    e_abs = 0.5 * a * v * v + a * (0.5 * k_1 * x2 + 0.25 * k_3 * x2 * x2)
    return e_lo, e_abs


@njit(cache=True, error_model="numpy")
def fluid_power(eta_d, q, c_d, c_l):
    """Power of the fluid force on the cylinder, by k D^2 omega (docs/model.md §16.4):
    ``(c_l q - c_d eta') eta'``, the lift's work less the fluid (drag) damping's."""
    return (c_l * q - c_d * eta_d) * eta_d


@njit(cache=True, error_model="numpy")
def damper_power(x_d, d):
    """Power dissipated by the absorber's damper, by k D^2 omega (docs/model.md §16.4):
    ``d x'^2`` with ``d`` = 2 zeta_theta a r_r^2 (rotational NES, x = theta),
    2 zeta_a f a (TMD) or 2 zeta_a a (cubic NES, x = xi)."""
    return d * x_d * x_d
