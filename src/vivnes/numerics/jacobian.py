"""``fj``: the right-hand side of Eq. (2) and its Jacobian, one compiled function.

Generated from :func:`vivnes.numerics.symbolic.equations` (sympy) by
``python tools/generate_jacobian.py``; do not edit (``tests/test_lyapunov.py`` checks that
it is what sympy generates now).  ``fj(x0..x5, c0..c8)`` takes the state (eta, eta',
theta, theta', q, q') and the values of ``vivnes.numerics.symbolic.COEFFICIENTS`` and
returns 42 floats: dx/dtau (6) and J = df/dx row by row (36).
"""
from math import cos, sin

from vivnes.jit.target import njit


@njit(cache=True, error_model="numpy")
def fj(eta, eta_d, theta, theta_d, q, q_d, a, r_r, zeta, c_d, c_l, zeta_theta, lam, Omega, A0):
    x0 = sin(theta)
    x1 = x0**2
    x2 = a*x1
    x3 = x2 - 1
    x4 = 1/x3
    x5 = c_d*x4
    x6 = c_l*x4
    x7 = 2*zeta
    x8 = x4*x7
    x9 = theta_d*x4
    x10 = r_r*x0
    x11 = 2*zeta_theta
    x12 = a*x11
    x13 = cos(theta)
    x14 = r_r*x13
    x15 = theta_d**2
    x16 = a*x15
    x17 = x16*x4
    x18 = eta*x4 + eta_d*x5 + eta_d*x8 - q*x6 + x10*x12*x9 - x14*x17
    x19 = r_r*x2
    x20 = -r_r + x19
    x21 = 1/x20
    x22 = x0*x21
    x23 = c_d*x22
    x24 = r_r*x21
    x25 = c_l*x22
    x26 = x22*x7
    x27 = x14*x22
    x28 = Omega**2
    x29 = Omega*lam
    x30 = x29*(q**2 - 1)
    x31 = x5 + x8
    x32 = eta*x13
    x33 = 2*a
    x34 = x3**(-2)
    x35 = x0*x34
    x36 = x33*x35
    x37 = x14*x9
    x38 = eta_d*x13
    x39 = c_d*x38
    x40 = c_l*q
    x41 = x13*x40
    x42 = 4*a
    x43 = x38*zeta
    x44 = a**2
    x45 = x34*x44
    x46 = theta_d*zeta_theta
    x47 = x13**2
    x48 = 2*x15*x47
    x49 = -4*x1*x14*x45*x46 + x10*x17 + x10*x45*x48 + x12*x37 - x32*x36 - x35*x42*x43 - x36*x39 + x36*x41
    x50 = 2*a*r_r*x0*x4*zeta_theta - x33*x37
    x51 = x13*x21
    x52 = eta_d*x51
    x53 = x20**(-2)
    x54 = x19*x53
    x55 = 2*x54
    x56 = r_r**2*x53
    return (eta_d, x18, theta_d, eta*x22 + eta_d*x23 + eta_d*x26 - q*x25 + theta_d*x11*x24 - x16*x27, q_d, A0*x18 - q*x28 - q_d*x30, 0.0, 1.00000000000000, 0.0, 0.0, 0.0, 0.0, x4, x31, x49, x50, -x6, 0.0, 0.0, 0.0, 0.0, 1.00000000000000, 0.0, 0.0, x22, x23 + x26, c_d*x52 + eta*x51 - x0*x13*x42*x46*x56 + x1*x44*x48*x56 + x15*x19*x21 - x16*x24*x47 - x32*x55 - x39*x55 - x40*x51 + x41*x55 - 4*x43*x54 + x52*x7, 2*r_r*x21*zeta_theta - theta_d*x27*x33, -x25, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.00000000000000, A0*x4, A0*x31, A0*x49, A0*x50, -A0*x6 - 2*q*q_d*x29 - x28, -x30,)
