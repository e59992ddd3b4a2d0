"""Reference path: the same equations through scipy's adaptive DOP853.

The anchor of the tests: a trajectory from :func:`solve_reference` is sampled
on the same Delta-tau grid as the RK4 integrator, so
:func:`vivnes.study.metrics.summarize` treats both alike.  The accuracy table uses
the compiled, batched :func:`vivnes.numerics.dop853.simulate_dop853` instead (same
algorithm, seconds instead of minutes), which the tests hold against this one.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from vivnes.numerics.integrate import steps
from vivnes.model.equations import eom_locked, eom_nes, eom_translational, translational_coefficients
from vivnes.model.params import Parameters


def rhs(p: Parameters, locked: bool = False):
    """The right-hand side f(tau, y) of Eq. (2), of a translational absorber (docs/model.md
    §16) or of the locked baseline, for solve_ivp."""
    a, r_r, zeta, c_d, c_l = p.a, p.r_r, p.zeta, p.c_d, p.c_l
    zt, lam, Om, A0 = p.zeta_theta, p.lam, p.Omega, p.A0

    def f_nes(tau, y):
        eta_dd, theta_dd, q_dd = eom_nes(y[0], y[1], y[2], y[3], y[4], y[5],
                                         a, r_r, zeta, c_d, c_l, zt, lam, Om, A0)
        return [y[1], eta_dd, y[3], theta_dd, y[5], q_dd]

    def f_locked(tau, y):
        eta_dd, q_dd = eom_locked(y[0], y[1], y[4], y[5], zeta, c_d, c_l, lam, Om, A0)
        return [y[1], eta_dd, 0.0, 0.0, y[5], q_dd]

    if locked:
        return f_locked
    if p.absorber == "rotational":
        return f_nes
    d_a, k_1, k_3 = translational_coefficients(p.absorber, p.f, p.zeta_a, p.kappa)

    def f_translational(tau, y):
        eta_dd, xi_dd, q_dd = eom_translational(y[0], y[1], y[2], y[3], y[4], y[5], a, zeta, c_d,
                                                c_l, d_a, k_1, k_3, lam, Om, A0)
        return [y[1], eta_dd, y[3], xi_dd, y[5], q_dd]

    return f_translational


def solve_reference(p: Parameters, locked: bool = False, method: str = "DOP853",
                    rtol: float = 1e-10, atol: float = 1e-12) -> tuple[np.ndarray, np.ndarray]:
    """Integrate with ``solve_ivp``; returns ``(tau, states)`` on the RK4 grid.

    Raises ``RuntimeError`` if the solver fails.
    """
    n_steps, _ = steps(p)
    tau = np.arange(n_steps + 1) * p.dt
    sol = solve_ivp(rhs(p, locked), (0.0, tau[-1]), np.array(p.initial_state), method=method,
                    t_eval=tau, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"solve_ivp({method}) failed: {sol.message}")
    return tau, sol.y.T.copy()
