"""How much to trust a number: the same point by RK4 at two steps and by DOP853.

For each parameter set: A and the eta maxima (their count, mean and largest)
from RK4 at the run's Delta-tau (the paper's 0.1), from RK4 at a finer step,
and from the adaptive DOP853 integrator with tight tolerances
(:func:`vivnes.dop853.simulate_dop853`: compiled and batched, the algorithm of
``solve_ivp(method="DOP853")``, sampled on the same grid); the relative differences
against DOP853; and a flag ``integrator_dependent`` on the points whose
answer depends on the integrator: an amplitude difference above ``rel_tol``
or a positive Lyapunov exponent (chaotic motion, where no two integrators
follow the same trajectory for long; multistable points show up through the
first test, when the integrators land on different branches).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from .dop853 import simulate_dop853
from .integrate import simulate
from .params import Parameters


def _maxima_stats(peaks: np.ndarray) -> tuple[int, float, float]:
    peaks = np.asarray(peaks, float)
    if len(peaks) == 0:
        return 0, np.nan, np.nan
    return len(peaks), float(peaks.mean()), float(peaks.max())


def compare(params: list[Parameters], dt_fine: float = 0.025, rtol: float = 1e-10,
            atol: float = 1e-12, rel_tol: float = 0.01, lyapunov_min: float = 0.01,
            **sim_options) -> pd.DataFrame:
    """One row per parameter set: A, eta-maxima statistics and their relative
    differences for RK4 (dt, dt_fine) and DOP853 (rtol, atol); the Lyapunov
    exponent [1/tau]; the flag.  ``sim_options`` go to both integrators
    (``max_peaks``, ``blowup_bound``, ...)."""
    params = list(params)
    coarse = simulate(params, lyapunov=True, **sim_options)
    fine = simulate([p.replace(dt=dt_fine) for p in params], **sim_options)
    ref = simulate_dop853(params, rtol=rtol, atol=atol, **sim_options)
    if ref.blew_up.any():
        bad = [params[i] for i in np.flatnonzero(ref.blew_up)]
        raise RuntimeError(f"DOP853 failed (blow-up, step size underflow or too many steps) on {bad}")
    rows = []
    for i, p in enumerate(params):
        row = {"m_r": p.m_r, "r_r": p.r_r, "zeta_theta": p.zeta_theta, "U": p.U, "Omega": p.Omega,
               "lyapunov": float(coarse.lyapunov[i])}
        for name, A, peaks in (("rk4", coarse.A[i], coarse.peaks_of(i)),
                               ("rk4_fine", fine.A[i], fine.peaks_of(i)),
                               ("dop853", ref.A[i], ref.peaks_of(i))):
            n, mean, top = _maxima_stats(peaks)
            row.update({f"A_{name}": float(A), f"n_max_{name}": n, f"mean_max_{name}": mean,
                        f"top_max_{name}": top})
        for name in ("rk4", "rk4_fine"):
            row[f"dA_{name}"] = abs(row[f"A_{name}"] - row["A_dop853"]) / abs(row["A_dop853"])
            row[f"dmax_{name}"] = (abs(row[f"mean_max_{name}"] - row["mean_max_dop853"])
                                   / abs(row["mean_max_dop853"]))
        row["integrator_dependent"] = bool(max(row["dA_rk4"], row["dA_rk4_fine"]) > rel_tol
                                           or row["lyapunov"] > lyapunov_min)
        rows.append(row)
    return pd.DataFrame(rows)


def sample_indices(n: int, k: int) -> np.ndarray:
    """k indices spread evenly over 0..n-1 (all of them if k >= n)."""
    return np.unique(np.round(np.linspace(0, n - 1, min(k, n))).astype(int))
