"""How much to trust a number: the same point by RK4 at two steps and by DOP853.

For each parameter set: A and the eta maxima (their count, mean and largest)
from RK4 at the run's Delta-tau (the paper's 0.1), from RK4 at a finer step,
and from the adaptive DOP853 integrator with tight tolerances
(:func:`vivnes.numerics.dop853.simulate_dop853`: compiled and batched, the algorithm of
``solve_ivp(method="DOP853")``, sampled on the same grid); the relative differences
against DOP853; where RK4 and DOP853 disagree, the ``outcome`` of
:func:`vivnes.study.attractors.crosscheck` (integrator error, coexisting attractors, a long
transient, or chaotic with statistics that agree or not); and a flag
``integrator_dependent`` on the points whose RK4 number should not be trusted (the
outcomes :data:`vivnes.study.attractors.DEPENDENT`).

Where to look: :func:`lockin_sample` picks a curve's points inside its lock-in band
(where the NES acts) as well as a few over the whole grid; :func:`optimum_points` and
:func:`compare_optima` re-integrate every PSO optimum, with its locked baselines, at each
flow point at which it was judged, and :func:`vivnes.analysis.survival.optima_survival` says whether its band
suppression S = 1 - mean A / mean A_LO holds under the converged integrator.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from vivnes.analysis.regimes import classify
from vivnes.study.attractors import DEPENDENT, crosscheck
from vivnes.numerics.dop853 import simulate_dop853
from vivnes.numerics.integrate import simulate
from vivnes.model.params import Parameters
from vivnes.analysis.survival import INTEGRATORS, REFERENCE


def _maxima_stats(peaks: np.ndarray) -> tuple[int, float, float]:
    peaks = np.asarray(peaks, float)
    if len(peaks) == 0:
        return 0, np.nan, np.nan
    return len(peaks), float(peaks.mean()), float(peaks.max())


def integrate_three(params: list[Parameters], *, locked: bool = False, dt_fine: float = 0.025,
                    rtol: float = 1e-10, atol: float = 1e-12, **sim_options) -> dict:
    """The same parameter sets by the three integrators, each in one batched call.

    Parameters
    ----------
    params : the parameter sets (their own ``dt`` is the coarse RK4 step Delta-tau)
    locked : integrate the locked-NES baselines instead of the designs
    dt_fine : the finer RK4 step [tau]
    rtol, atol : DOP853 tolerances [-]
    **sim_options : to both integrators (``max_peaks``, ``blowup_bound``, ...)

    Returns
    -------
    dict
        ``{"rk4": ..., "rk4_fine": ..., "dop853": ..., "dop853_fine": ...}`` of
        :class:`vivnes.numerics.summary.BatchResult`: ``dop853`` is the reference sampled on the
        Delta-tau grid, ``dop853_fine`` the same reference sampled on the ``dt_fine`` grid
        (each RK4 run is measured against the reference on its own sampling grid, so that
        a difference is the integrator's error, not a sampling one); the coarse RK4
        designs carry the Lyapunov exponent [1/tau] (locked rows never do).

    Raises
    ------
    RuntimeError
        if DOP853 fails on any row (blow-up, step-size underflow, too many steps).
    """
    params = list(params)
    coarse = simulate(params, locked=locked, lyapunov=not locked, **sim_options)
    fine = simulate([p.replace(dt=dt_fine) for p in params], locked=locked, **sim_options)
    ref = simulate_dop853(params, locked=locked, rtol=rtol, atol=atol, **sim_options)
    ref_fine = simulate_dop853([p.replace(dt=dt_fine) for p in params], locked=locked, rtol=rtol,
                               atol=atol, **sim_options)
    failed = ref.blew_up | ref_fine.blew_up
    if failed.any():
        bad = [params[i] for i in np.flatnonzero(failed)]
        raise RuntimeError(f"DOP853 failed (blow-up, step size underflow or too many steps) on {bad}")
    return {"rk4": coarse, "rk4_fine": fine, "dop853": ref, "dop853_fine": ref_fine}


def compare(params: list[Parameters], dt_fine: float = 0.025, rtol: float = 1e-10,
            atol: float = 1e-12, rel_tol: float = 0.01, lyapunov_min: float = 0.01,
            perturbed_starts: int = 4, perturbation: float = 1e-3,
            **sim_options) -> pd.DataFrame:
    """One row per parameter set: A, eta-maxima statistics and their relative
    differences for RK4 (dt, dt_fine) and DOP853 (rtol, atol); the Lyapunov
    exponent [1/tau]; the :func:`vivnes.study.attractors.crosscheck` columns (``outcome``;
    ``perturbed_starts`` starts at absolute distance ``perturbation``); the flag.
    ``sim_options`` go to both integrators (``max_peaks``, ``blowup_bound``, ...).

    ``A_dop853`` etc. are the reference sampled on the run's Delta-tau grid, against which
    ``dA_rk4``, ``dmax_rk4`` are measured; ``dA_rk4_fine``, ``dmax_rk4_fine`` are measured
    against the reference sampled on the dt_fine grid (``A_dop853_fine``, ...), so that
    they are RK4's error at dt_fine and not the O(dt) change of the sampled statistics.
    """
    params = list(params)
    res = integrate_three(params, dt_fine=dt_fine, rtol=rtol, atol=atol, **sim_options)
    rows = []
    for i, p in enumerate(params):
        row = {"m_r": p.m_r, "r_r": p.r_r, "zeta_theta": p.zeta_theta, "U": p.U, "Omega": p.Omega,
               "lyapunov": float(res["rk4"].lyapunov[i])}
        for name in (*INTEGRATORS, "dop853_fine"):
            n, mean, top = _maxima_stats(res[name].peaks_of(i))
            row.update({f"A_{name}": float(res[name].A[i]), f"n_max_{name}": n,
                        f"mean_max_{name}": mean, f"top_max_{name}": top})
        for name, ref in REFERENCE.items():
            row[f"dA_{name}"] = abs(row[f"A_{name}"] - row[f"A_{ref}"]) / abs(row[f"A_{ref}"])
            row[f"dmax_{name}"] = (abs(row[f"mean_max_{name}"] - row[f"mean_max_{ref}"])
                                   / abs(row[f"mean_max_{ref}"]))
        rows.append(row)
    table = pd.DataFrame(rows)
    cross = crosscheck(
        params, res["rk4"].A, res["dop853"].A, res["rk4"].final_state, res["dop853"].final_state,
        res["rk4"].lyapunov, rel_tol=rel_tol, lyapunov_min=lyapunov_min,
        perturbed_starts=perturbed_starts, perturbation=perturbation,
        run_rk4=lambda p, y0: simulate(p, initial_states=y0, **sim_options),
        run_ref=lambda p, y0: simulate_dop853(p, rtol=rtol, atol=atol, initial_states=y0, **sim_options))
    table = pd.concat([table, cross], axis=1)
    table["integrator_dependent"] = table.outcome.isin(DEPENDENT)
    return table


def sample_indices(n: int, k: int) -> np.ndarray:
    """k indices spread evenly over 0..n-1 (all of them if k >= n)."""
    return np.unique(np.round(np.linspace(0, n - 1, min(k, n))).astype(int))


def lockin_sample(curve: pd.DataFrame, A_LO_min: float, in_lockin: int = 8,
                  over_grid: int = 4) -> pd.DataFrame:
    """The points of one bifurcation curve to re-integrate: spread over its lock-in band,
    and a few over the whole U grid.

    Parameters
    ----------
    curve : a sweep table (:meth:`vivnes.study.cases.CaseResults.table` rows, columns U [m/s]
        and A_LO [-]; a continuation sweep's repeated U are taken once, the first row)
    A_LO_min : a U is inside the lock-in band when its locked baseline has A_LO >= this [-]
    in_lockin : how many points spread evenly (by index, both ends included) over the
        curve's rows inside the band (all of them if the band has fewer)
    over_grid : how many points spread evenly over the whole grid (0: none)

    Returns
    -------
    pandas.DataFrame
        The chosen rows in increasing U, with a column ``in_lockin`` (bool).  Rows whose
        design or baseline blew up under RK4 are never chosen.
    """
    c = curve.drop_duplicates("U").sort_values("U", kind="stable").reset_index(drop=True)
    ok = np.ones(len(c), bool)
    for col in ("blew_up", "lo_blew_up"):
        if col in c:
            ok &= ~c[col].to_numpy(bool)
    c = c[ok].reset_index(drop=True)
    band = np.flatnonzero(c.A_LO.to_numpy(float) >= A_LO_min)
    pick = set(sample_indices(len(c), over_grid).tolist()) if over_grid > 0 else set()
    if in_lockin > 0 and len(band):
        pick |= set(band[sample_indices(len(band), in_lockin)].tolist())
    rows = c.iloc[sorted(pick)].copy()
    rows["in_lockin"] = rows.A_LO.to_numpy(float) >= A_LO_min
    return rows


def optimum_points(optima: pd.DataFrame, base: Parameters, zeta_theta: float,
                   flows: dict) -> pd.DataFrame:
    """Every flow point at which each PSO optimum was judged.

    Parameters
    ----------
    optima : the optima table (``results/tables/pso_optima.csv``: criterion, flow, m_r,
        r_r and the band S it reports)
    base : the physics and run settings (its m_r, r_r, zeta_theta, U are replaced)
    zeta_theta : the NES damping ratio of every optimum (``pso.zeta_theta``) [-]
    flows : the flow readings by name, :class:`vivnes.study.objective.Flow`

    Returns
    -------
    pandas.DataFrame
        One row per optimum and flow point: criterion, flow, point (0..n_flow-1), m_r,
        r_r, zeta_theta, U [m/s] (from :meth:`vivnes.study.objective.Flow.speeds`, as the swarm
        judged it) and S_table (the optima table's band S).
    """
    rows = []
    for r in optima.itertuples():
        for k, u in enumerate(flows[r.flow].speeds(base, float(r.m_r))):
            rows.append({"criterion": r.criterion, "flow": r.flow, "point": k, "m_r": float(r.m_r),
                         "r_r": float(r.r_r), "zeta_theta": float(zeta_theta), "U": float(u),
                         "S_table": float(r.S)})
    return pd.DataFrame(rows)


def compare_optima(points: pd.DataFrame, base: Parameters, *, dt_fine: float = 0.025,
                   rtol: float = 1e-10, atol: float = 1e-12, rel_tol: float = 0.01,
                   lyapunov_min: float = 0.01, perturbed_starts: int = 4, perturbation: float = 1e-3,
                   **sim_options) -> pd.DataFrame:
    """The optima's flow points and their locked baselines, each by the three integrators.

    Parameters
    ----------
    points : :func:`optimum_points`
    base : the physics and run settings
    dt_fine, rtol, atol, rel_tol, lyapunov_min, perturbed_starts, perturbation, **sim_options :
        as :func:`compare`

    Returns
    -------
    pandas.DataFrame
        ``points``' identifying columns (criterion, flow, point, S_table), then the
        :func:`compare` columns of each design, then its baseline's amplitude under each
        integrator, ``A_LO_rk4``, ``A_LO_rk4_fine``, ``A_LO_dop853`` (and ``A_LO_dop853_fine``,
        sampled on the dt_fine grid) [-], and their relative differences against DOP853 on
        the same grid, ``dA_LO_rk4``, ``dA_LO_rk4_fine``.  A baseline depends
        on (m_r, U) only and, as in :class:`vivnes.study.objective.Objective`, is
        ``base.replace(m_r=m_r, U=U)`` integrated with the NES locked; each distinct one is
        integrated once.
    """
    designs = [base.replace(m_r=r.m_r, r_r=r.r_r, zeta_theta=r.zeta_theta, U=r.U)
               for r in points.itertuples()]
    table = compare(designs, dt_fine=dt_fine, rtol=rtol, atol=atol, rel_tol=rel_tol,
                    lyapunov_min=lyapunov_min, perturbed_starts=perturbed_starts,
                    perturbation=perturbation, **sim_options)
    keys = [(float(m), float(u)) for m, u in zip(points.m_r, points.U)]
    distinct = list(dict.fromkeys(keys))
    where = {k: j for j, k in enumerate(distinct)}
    lo = integrate_three([base.replace(m_r=m, U=u) for m, u in distinct], locked=True,
                         dt_fine=dt_fine, rtol=rtol, atol=atol, **sim_options)
    idx = np.array([where[k] for k in keys])
    for name in (*INTEGRATORS, "dop853_fine"):
        table[f"A_LO_{name}"] = lo[name].A[idx]
    for name, ref in REFERENCE.items():
        table[f"dA_LO_{name}"] = (np.abs(table[f"A_LO_{name}"] - table[f"A_LO_{ref}"])
                                  / np.abs(table[f"A_LO_{ref}"]))
    ident = points[["criterion", "flow", "point", "S_table"]].reset_index(drop=True)
    return pd.concat([ident, table], axis=1)


#: the BatchResult fields :func:`vivnes.analysis.regimes.classify` reads
_CLASSIFY_FIELDS = ("lyapunov", "theta_min", "theta_max", "theta_dot_mean", "theta_dot_std",
                    "revolutions", "peak_min", "peak_max", "blew_up", "locked")


def reference_regimes(params: list[Parameters], thresholds, *, dt_fine: float = 0.025,
                      rtol: float = 1e-10, atol: float = 1e-12, **sim_options) -> pd.DataFrame:
    """The regime of each design under the converged integrators.

    The classifier (:func:`vivnes.analysis.regimes.classify`) reads the DOP853 trajectory's summary
    (theta's range and turns, theta' statistics, the envelope of the eta maxima) for every
    test; DOP853 computes no Lyapunov exponent, so the one test that needs it, chaotic
    against periodic, takes the exponent of RK4 at ``dt_fine`` (the same equations at a
    converged step, Benettin shadow trajectory as in the run).  A point is then *confirmed*
    in a regime when RK4 at the run's step and this reference name the same one.

    Parameters
    ----------
    params : the designs (their own ``dt`` is the run's step; never locked baselines)
    thresholds : :class:`vivnes.analysis.regimes.RegimeThresholds`
    dt_fine : the RK4 step of the exponent [tau]
    rtol, atol : DOP853 tolerances [-]
    **sim_options : to both integrators (``max_peaks``, ``blowup_bound``, ``lyap_d0``, ...)

    Returns
    -------
    pandas.DataFrame
        One row per design: U [m/s], ``regime_ref`` (``diverged`` where DOP853 or the fine
        RK4 run failed),
        ``lyapunov_fine`` [1/tau] (RK4 at dt_fine) and ``A_dop853`` [-].
    """
    params = list(params)
    ref = simulate_dop853(params, rtol=rtol, atol=atol, **sim_options)
    fine = simulate([p.replace(dt=dt_fine) for p in params], lyapunov=True, **sim_options)
    summary = {k: np.asarray(getattr(ref, k)) for k in _CLASSIFY_FIELDS}
    summary["blew_up"] = ref.blew_up | fine.blew_up  # either failing: diverged
    summary["lyapunov"] = np.where(summary["blew_up"], 0.0, fine.lyapunov)
    return pd.DataFrame({"U": [p.U for p in params], "regime_ref": classify(summary, thresholds),
                         "lyapunov_fine": fine.lyapunov, "A_dop853": ref.A})


def confirmed_speeds(U_found, reference: pd.DataFrame, expected: str) -> list[float]:
    """The flow speeds [m/s] of ``U_found`` (where RK4 at the run's step finds ``expected``)
    at which the reference (:func:`reference_regimes`) finds it too, in increasing order."""
    ref = dict(zip(np.round(reference.U.to_numpy(float), 12), reference.regime_ref))
    return sorted(float(u) for u in U_found if ref.get(round(float(u), 12)) == expected)


def confirmed_at_U(U: float, expected: str, regime: str, regime_ref: str, scan_U,
                   confirmed: list[float]) -> bool:
    """Is the regime ``expected`` confirmed at the configured flow speed U [m/s]?

    Both integrators must name it there: ``regime`` (RK4 at the run's step) and
    ``regime_ref`` (the reference, :func:`reference_regimes`).  If the scan grid
    ``scan_U`` [m/s] has a point at U (within 1e-9 m/s), that scan point must also be
    among the ``confirmed`` speeds (:func:`confirmed_speeds`): a regime that flips
    between the two, a rounding error of U apart, is not robust.
    """
    here = regime == expected and regime_ref == expected
    if np.isclose(np.asarray(scan_U, float), U, rtol=0.0, atol=1e-9).any():
        here = here and bool(np.isclose(np.asarray(confirmed, float), U, rtol=0.0, atol=1e-9).any())
    return bool(here)

