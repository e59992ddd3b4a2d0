"""The code's equations against a symbolic derivation from the Lagrangian (docs/model.md §2–§3)."""
import math

import numpy as np
import pytest
import sympy as sp

from vivnes import Parameters
from vivnes.model.equations import eom_locked, eom_nes


def lagrange_accelerations():
    """Derive (y'', theta'', q'') of Eq. (1) from T, V and the generalized forces."""
    t = sp.symbols("t")
    m, m_n, r0, k, c, c_th, rho, D, C_D, C_L0, U = sp.symbols(
        "m m_n r0 k c c_theta rho D C_D C_L0 U", positive=True)
    lam, A0, St = sp.symbols("lambda A0 St", positive=True)
    y, th, q = (sp.Function(n)(t) for n in ("y", "theta", "q"))
    yd, thd = y.diff(t), th.diff(t)
    # NES point mass at (r0 sin(theta), y + r0 cos(theta))
    T = (sp.Rational(1, 2) * m * yd ** 2
         + sp.Rational(1, 2) * m_n * ((yd - r0 * thd * sp.sin(th)) ** 2 + (r0 * thd * sp.cos(th)) ** 2))
    V = sp.Rational(1, 2) * k * y ** 2
    L = T - V
    F_a = -rho * D * C_D * U / 2 * yd + rho * D * C_L0 * U ** 2 / 4 * q  # Facchinetti et al. 2004
    Q = {y: F_a - c * yd, th: -c_th * thd}
    eqs = [sp.diff(L.diff(v.diff(t)), t) - L.diff(v) - Q[v] for v in (y, th)]
    ydd, thdd = sp.symbols("ydd thdd")
    eqs = [e.subs({y.diff(t, 2): ydd, th.diff(t, 2): thdd}) for e in eqs]
    sol = sp.solve(eqs, [ydd, thdd], dict=True)[0]
    omega_f = 2 * sp.pi * St * U / D
    qd = q.diff(t)
    qdd = -lam * omega_f * (q ** 2 - 1) * qd - omega_f ** 2 * q + A0 * sol[ydd] / D
    syms = dict(m=m, m_n=m_n, r0=r0, k=k, c=c, c_th=c_th, rho=rho, D=D, C_D=C_D, C_L0=C_L0,
                U=U, lam=lam, A0=A0, St=St)
    state = sp.symbols("Y Yd TH THd Q Qd")
    sub = {y.diff(t): state[1], th.diff(t): state[3], q.diff(t): state[5]}
    sub2 = {y: state[0], th: state[2], q: state[4]}
    exprs = [e.subs(sub).subs(sub2) for e in (sol[ydd], sol[thdd], qdd)]
    return sp.lambdify(list(syms.values()) + list(state), exprs, "math")


ACC = lagrange_accelerations()


@pytest.mark.parametrize("seed", range(5))
def test_eom_nes_matches_lagrangian(seed):
    rng = np.random.default_rng(seed)
    p = Parameters(m_r=rng.uniform(0.01, 0.5), r_r=rng.uniform(0.05, 0.5),
                   zeta_theta=rng.uniform(0, 0.3), U=rng.uniform(0.8, 2.0),
                   zeta=rng.uniform(0, 0.05), D=rng.uniform(0.01, 0.1))
    w, D = p.omega, p.D
    m_n, r0 = p.m_r * p.m, p.r_r * p.D
    c = 2 * p.zeta * p.m * (1 + p.m_r) * w
    c_th = 2 * p.zeta_theta * m_n * r0 ** 2 * w
    for _ in range(20):
        eta, eta_d, th, th_d, q, q_d = rng.normal(size=6) * [0.3, 0.3, 3, 1, 2, 2]
        # dimensional state: y = D eta, y' = D w eta', theta' = w theta', q' = w q'
        ref = ACC(p.m, m_n, r0, p.k, c, c_th, p.rho, D, p.C_D, p.C_L0, p.U, p.lam, p.A0, p.St,
                  D * eta, D * w * eta_d, th, w * th_d, q, w * q_d)
        got = eom_nes(eta, eta_d, th, th_d, q, q_d, p.a, p.r_r, p.zeta, p.c_d, p.c_l,
                      p.zeta_theta, p.lam, p.Omega, p.A0)
        # back to dimensional: y'' = D w^2 eta'', theta'' = w^2 theta'', q'' = w^2 q''
        np.testing.assert_allclose([D * w ** 2 * got[0], w ** 2 * got[1], w ** 2 * got[2]],
                                   ref, rtol=1e-10, atol=1e-12)


def test_eom_locked_is_nes_with_theta_frozen():
    """With m_r = 0 (a = 0) the cylinder equation no longer sees the NES: the
    locked baseline must then give the same eta'' and q'' as Eq. (2)."""
    p = Parameters(m_r=0.0, U=1.4)
    y = (0.2, -0.1, 1.0, 0.0, 1.5, -0.7)
    nes = eom_nes(*y, p.a, p.r_r, p.zeta, p.c_d, p.c_l, p.zeta_theta, p.lam, p.Omega, p.A0)
    lo = eom_locked(y[0], y[1], y[4], y[5], p.zeta, p.c_d, p.c_l, p.lam, p.Omega, p.A0)
    assert lo == pytest.approx((nes[0], nes[2]), rel=1e-14)


def test_lift_coefficient_is_dimensionless_facchinetti_M():
    """c_l equals Facchinetti's M = C_L0 / (16 pi^2 St^2 mu) at Omega = 1 (docs/model.md §3.2)."""
    from vivnes import U_at_Omega
    base = Parameters(m_r=0.2)
    p = base.replace(U=U_at_Omega(1.0, base))
    assert p.Omega == pytest.approx(1.0)
    assert p.c_l == pytest.approx(p.C_L0 / (16 * math.pi ** 2 * p.St ** 2 * p.mu), rel=1e-12)


def translational_accelerations(spring: str):
    """Derive (y'', y_a'' - y'', q'') of the cylinder with a translational absorber (mass
    m_a at y_a, docs/model.md §16.1) from T, V, Rayleigh's dissipation and the fluid force."""
    t = sp.symbols("t")
    m, m_a, k, k_a, c, c_a, rho, D, C_D, C_L0, U = sp.symbols(
        "m m_a k k_a c c_a rho D C_D C_L0 U", positive=True)
    lam, A0, St = sp.symbols("lambda A0 St", positive=True)
    y, ya, q = (sp.Function(n)(t) for n in ("y", "y_a", "q"))
    yd, yad = y.diff(t), ya.diff(t)
    s = ya - y
    T = sp.Rational(1, 2) * m * yd ** 2 + sp.Rational(1, 2) * m_a * yad ** 2
    V = sp.Rational(1, 2) * k * y ** 2 + (sp.Rational(1, 2) * k_a * s ** 2 if spring == "linear"
                                          else sp.Rational(1, 4) * k_a * s ** 4)
    R = sp.Rational(1, 2) * c * yd ** 2 + sp.Rational(1, 2) * c_a * (yad - yd) ** 2
    F_a = -rho * D * C_D * U / 2 * yd + rho * D * C_L0 * U ** 2 / 4 * q
    L = T - V
    eqs = [sp.diff(L.diff(v.diff(t)), t) - L.diff(v) + R.diff(v.diff(t)) - (F_a if v is y else 0)
           for v in (y, ya)]
    ydd, yadd = sp.symbols("ydd yadd")
    eqs = [e.subs({y.diff(t, 2): ydd, ya.diff(t, 2): yadd}) for e in eqs]
    sol = sp.solve(eqs, [ydd, yadd], dict=True)[0]
    omega_f = 2 * sp.pi * St * U / D
    qd = q.diff(t)
    qdd = -lam * omega_f * (q ** 2 - 1) * qd - omega_f ** 2 * q + A0 * sol[ydd] / D
    params = (m, m_a, k, k_a, c, c_a, rho, D, C_D, C_L0, U, lam, A0, St)
    state = sp.symbols("Y Yd S Sd Q Qd")  # S = y_a - y
    sub = {yad: state[3] + state[1], yd: state[1], qd: state[5]}
    sub2 = {ya: state[2] + state[0], y: state[0], q: state[4]}
    exprs = [e.subs(sub).subs(sub2) for e in (sol[ydd], sol[yadd] - sol[ydd], qdd)]
    return sp.lambdify(list(params) + list(state), exprs, "math")


@pytest.mark.parametrize("absorber", ["tmd", "cubic"])
def test_translational_absorbers_match_the_lagrangian(absorber):
    from vivnes.model.equations import eom_cubic, eom_tmd
    acc = translational_accelerations("linear" if absorber == "tmd" else "cubic")
    rng = np.random.default_rng(7)
    for _ in range(5):
        p = Parameters(m_r=rng.uniform(0.01, 0.5), U=rng.uniform(0.8, 2.0), zeta=rng.uniform(0, 0.05),
                       D=rng.uniform(0.01, 0.1), absorber=absorber, f=rng.uniform(0.5, 1.5),
                       zeta_a=rng.uniform(0, 0.3), kappa=rng.uniform(0.1, 5.0))
        w, D, m_a = p.omega, p.D, p.m_r * p.m
        c = 2 * p.zeta * p.m * (1 + p.m_r) * w
        if absorber == "tmd":  # omega_a = f omega, k_a = m_a omega_a^2, c_a = 2 zeta_a m_a omega_a
            k_a, c_a = m_a * (p.f * w) ** 2, 2 * p.zeta_a * m_a * p.f * w
        else:  # k3 = kappa m_a omega^2 / D^2, c_a = 2 zeta_a m_a omega
            k_a, c_a = p.kappa * m_a * w ** 2 / D ** 2, 2 * p.zeta_a * m_a * w
        for _ in range(10):
            eta, eta_d, xi, xi_d, q, q_d = rng.normal(size=6) * [0.3, 0.3, 0.5, 0.5, 2, 2]
            ref = acc(p.m, m_a, p.k, k_a, c, c_a, p.rho, D, p.C_D, p.C_L0, p.U, p.lam, p.A0, p.St,
                      D * eta, D * w * eta_d, D * xi, D * w * xi_d, q, w * q_d)
            common = (eta, eta_d, xi, xi_d, q, q_d, p.a, p.zeta, p.c_d, p.c_l)
            got = (eom_tmd(*common, p.f, p.zeta_a, p.lam, p.Omega, p.A0) if absorber == "tmd"
                   else eom_cubic(*common, p.zeta_a, p.kappa, p.lam, p.Omega, p.A0))
            np.testing.assert_allclose([D * w ** 2 * got[0], D * w ** 2 * got[1], w ** 2 * got[2]],
                                       ref, rtol=1e-10, atol=1e-12)
