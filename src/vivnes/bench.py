"""Benchmark: ``python -m vivnes.bench [--n 1000] [--n-ref 3] [--seed 0]``.

Integrates ``n`` random (m_r, r_r) designs at the paper's settings (tau 2000,
Delta-tau 0.1, zeta_theta 0.1, U at Omega = 1 for each m_r) in summary mode
with the batched RK4 integrator, and a sample of ``n_ref`` of them with
``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6) and a plain numpy right-hand
side, the way a researcher would write it; prints trajectories per second
for both and their ratio.  Compile time (first call) is reported apart.
"""
from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.integrate import solve_ivp

from .integrate import simulate
from .params import Parameters, U_at_Omega


def numpy_rhs(p: Parameters):
    """Eq. (2) written directly with numpy, as a first script would have it."""
    a, r_r, zeta, c_d, c_l = p.a, p.r_r, p.zeta, p.c_d, p.c_l
    zt, lam, Om, A0 = p.zeta_theta, p.lam, p.Omega, p.A0

    def f(tau, y):
        eta, eta_d, th, th_d, q, q_d = y
        s, c = np.sin(th), np.cos(th)
        M = np.array([[1.0, -a * r_r * s], [-s / r_r, 1.0]])
        F = np.array([-(2 * zeta + c_d) * eta_d - eta + c_l * q + a * r_r * th_d ** 2 * c,
                      -2 * zt * th_d])
        eta_dd, th_dd = np.linalg.solve(M, F)
        q_dd = -lam * Om * (q ** 2 - 1) * q_d - Om ** 2 * q + A0 * eta_dd
        return np.array([eta_d, eta_dd, th_d, th_dd, q_d, q_dd])

    return f


def designs(n: int, seed: int) -> list[Parameters]:
    rng = np.random.default_rng(seed)
    m_r = rng.uniform(0.01, 0.3, n)
    r_r = rng.uniform(0.05, 0.5, n)
    return [Parameters(m_r=float(m), r_r=float(r), zeta_theta=0.1, U=U_at_Omega(1.0, m_r=float(m)))
            for m, r in zip(m_r, r_r)]


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m vivnes.bench", description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, default=1000, help="designs for the batched integrator")
    ap.add_argument("--n-ref", type=int, default=3, help="designs for solve_ivp (slow)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    ps = designs(args.n, args.seed)
    t0 = time.perf_counter()
    simulate(ps[:1])
    t_first = time.perf_counter() - t0
    results = {}
    for lyap in (False, True):
        t0 = time.perf_counter()
        r = simulate(ps, lyapunov=lyap)
        results[lyap] = time.perf_counter() - t0
    assert not r.blew_up.any()
    t0 = time.perf_counter()
    for p in ps[: args.n_ref]:
        solve_ivp(numpy_rhs(p), (0.0, p.tau_end), p.initial_state, method="RK45", rtol=1e-6)
    t_ref = (time.perf_counter() - t0) / args.n_ref
    rate = args.n / results[False]
    print(f"first call (compile or load from cache): {t_first:.2f} s")
    print(f"batched RK4, summary mode: {args.n} trajectories in {results[False]:.3f} s "
          f"= {rate:.0f} trajectories/s")
    print(f"  with the Lyapunov shadow (classifier on): {args.n / results[True]:.0f} trajectories/s")
    print(f"solve_ivp RK45 rtol 1e-6, numpy rhs: {t_ref:.2f} s per trajectory "
          f"= {1 / t_ref:.3f} trajectories/s (mean of {args.n_ref})")
    print(f"speed-up: {rate * t_ref:.0f}x")


if __name__ == "__main__":
    main()
