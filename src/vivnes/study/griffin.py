"""The bare cylinder over a grid of mass ratios and mass-damping (docs/model.md §20): the
model's side of the Griffin plot.

:func:`cells` lays out the cylinders: for every m* of the grid and every alpha =
(m* + C_A) zeta of a log-spaced grid, zeta = alpha / (m* + C_A), the fluid by m* (water below
a threshold, air from it on), m = m* rho pi D^2 / 4; and the paper's own cylinder
(``cell = "paper"``).  :func:`sweep` integrates each cylinder without absorber (m_r = 0, the
locked model: no absorber mass) over one reduced-velocity grid under one wake
(lambda, A0), from the run's initial state at every point, and tabulates per cylinder the
peak of A/D, where it lies, the lock-in band (:func:`vivnes.analysis.griffin.lockin_band`)
and the dominant frequency of eta at the peak (the peak point integrated again, recorded;
:func:`vivnes.study.frequency.dominant_frequency`).

The model's equations depend on m and rho only through mu = m / (rho D^2) (docs/model.md
§3.1), so a cylinder in water and one in air of the same m* and zeta respond identically in
U_r; the fluid enters only the Reynolds number, hence Govardhan & Williamson's fit.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from vivnes.analysis.griffin import grid_cylinder, lockin_band, mass_damping, mass_ratio, reynolds
from vivnes.model.params import Parameters
from vivnes.numerics.integrate import simulate, steps
from vivnes.study.frequency import RECORD_BUDGET_BYTES, dominant_frequency, f_over_f_n
from vivnes.study.objective import Flow


def alpha_grid(spec: dict) -> np.ndarray:
    """``{start, stop, n}`` evenly spaced in log10 alpha, both ends included."""
    return np.geomspace(float(spec["start"]), float(spec["stop"]), int(spec["n"]))


def cells(
    base: Parameters, m_stars, alphas, C_A: float, fluids: dict, water_below_m_star: float
) -> pd.DataFrame:
    """One row per cylinder: cell name, fluid, m_star, zeta, alpha, rho [kg/m^3], m [kg/m],
    D [m], nu [m^2/s]; the grid's cells (m* by alpha), then the paper's (``base``'s m, rho,
    zeta, in air)."""
    rows = []
    for ms in m_stars:
        for a in alphas:
            c = grid_cylinder(ms, a, C_A, fluids, water_below_m_star, base.D)
            rows.append(
                {
                    "cell": f"m*={float(ms):g} alpha={float(a):.4g}",
                    "fluid": c["fluid"],
                    "m_star": float(ms),
                    "zeta": c["zeta"],
                    "alpha": float(a),
                    "rho": c["rho"],
                    "m": c["m"],
                    "D": base.D,
                    "nu": c["nu"],
                }
            )
    ms = float(mass_ratio(base.m, base.rho, base.D))
    rows.append(
        {
            "cell": "paper",
            "fluid": "air",
            "m_star": ms,
            "zeta": base.zeta,
            "alpha": float(mass_damping(ms, base.zeta, C_A)),
            "rho": base.rho,
            "m": base.m,
            "D": base.D,
            "nu": float(fluids["air"]["nu"]),
        }
    )
    return pd.DataFrame(rows)


def _peak_frequencies(params: list[Parameters], **sim_options) -> np.ndarray:
    """f / f_n of eta over the permanent regime of each of ``params`` (bare cylinders), recorded
    in batches of at most :data:`~vivnes.study.frequency.RECORD_BUDGET_BYTES`."""
    out = np.full(len(params), math.nan)
    if not params:
        return out
    n_steps, i_perm = steps(params[0])
    size = max(1, RECORD_BUDGET_BYTES // ((n_steps + 1) * 6 * 8))
    for i in range(0, len(params), size):
        part = params[i : i + size]
        res = simulate(part, locked=True, record=True, **sim_options)
        nu = [dominant_frequency(s[i_perm:, 0], p.dt) for s, p in zip(res.states, part)]
        out[i : i + len(part)] = np.where(res.blew_up, math.nan, f_over_f_n(nu))
    return out


def sweep(
    table: pd.DataFrame,
    base: Parameters,
    U_r: np.ndarray,
    U_per_U_r: float,
    wake: str,
    lam: float,
    A0: float,
    lockin_fraction: float,
    **sim_options,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Every cylinder of ``table`` (:func:`cells`) at every reduced velocity of ``U_r``
    (U = U_r x ``U_per_U_r`` m/s, f0 D) under the wake (``lam``, ``A0``) named ``wake``.

    Returns ``(summary, curves)``: per cylinder its ``table`` row with wake, lam, A0,
    peak_A_over_D, U_r_peak, the lock-in band (lockin_lo_U_r, lockin_hi_U_r,
    lockin_width_U_r, lockin_at_grid_end; A >= ``lockin_fraction`` x peak), f_over_f_n at the
    peak (f_n = omega0 / 2 pi, no absorber), Re at the peak (U D / nu) and blew_up (any point);
    and every point: cell, wake, U_r, U, A, blew_up.  Keywords go to
    :func:`vivnes.numerics.integrate.simulate`."""
    U_r = np.asarray(U_r, float)
    table = table.reset_index(drop=True)
    designs = [
        base.replace(
            m=float(c.m),
            rho=float(c.rho),
            zeta=float(c.zeta),
            lam=float(lam),
            A0=float(A0),
            m_r=0.0,
            U=float(u) * U_per_U_r,
        )
        for c in table.itertuples()
        for u in U_r
    ]
    res = simulate(designs, locked=True, **sim_options)
    A = res.A.reshape(len(table), len(U_r))
    blew = res.blew_up.reshape(len(table), len(U_r))
    summary = table.copy()
    summary.insert(1, "wake", wake)
    summary.insert(2, "lam", float(lam))
    summary.insert(3, "A0", float(A0))
    A_safe = np.where(blew, np.nan, A)
    k = np.array([int(np.nanargmax(a)) if np.isfinite(a).any() else 0 for a in A_safe])
    bands = [lockin_band(U_r, a, lockin_fraction) for a in A_safe]
    summary["peak_A_over_D"] = A_safe[np.arange(len(table)), k]
    summary["U_r_peak"] = U_r[k]
    for j, name in enumerate(("lockin_lo_U_r", "lockin_hi_U_r", "lockin_width_U_r", "lockin_at_grid_end")):
        summary[name] = [b[j] for b in bands]
    summary["Re"] = reynolds(U_r[k] * U_per_U_r, table.D.to_numpy(float), table.nu.to_numpy(float))
    peaks = [designs[i * len(U_r) + int(k[i])] for i in range(len(table))]
    summary["f_over_f_n"] = _peak_frequencies(peaks, **sim_options)
    summary["blew_up"] = blew.any(1)
    curves = pd.DataFrame(
        {
            "cell": np.repeat(table.cell.to_numpy(), len(U_r)),
            "wake": wake,
            "m_star": np.repeat(table.m_star.to_numpy(float), len(U_r)),
            "alpha": np.repeat(table.alpha.to_numpy(float), len(U_r)),
            "U_r": np.tile(U_r, len(table)),
            "U": np.tile(U_r * U_per_U_r, len(table)),
            "A": A.ravel(),
            "blew_up": blew.ravel(),
        }
    )
    return summary, curves


def lockin_flow(row, St: float, n: int, min_width_U_r: float = 0.0) -> Flow:
    """The flow band that follows a cylinder's own lock-in (issue 35's design chart; docs/model.md
    §20.7): ``n`` evenly spaced Omega over the bare cylinder's lock-in band of :func:`sweep`'s
    ``row`` (its ``lockin_lo_U_r``, ``lockin_hi_U_r``).  For the bare cylinder Omega = St U_r
    (U_r by f0, no absorber mass), so the band is Omega from St lo to St hi; a design of mass
    ratio m_r is then judged over the same Omega around its own resonance, as the paper's band
    (:class:`~vivnes.study.objective.Flow`, mode ``band``).  A band narrower than
    ``min_width_U_r`` (a lock-in of one grid point: the design chart passes two grid steps) is
    widened to it about its middle: its true ends lie between the grid points."""
    lo, hi = float(row.lockin_lo_U_r), float(row.lockin_hi_U_r)
    if not (math.isfinite(lo) and math.isfinite(hi) and hi >= lo):
        raise ValueError(f"cell {row.cell!r}: no lock-in band to judge over (U_r {lo:g} to {hi:g})")
    if hi - lo < min_width_U_r:
        mid = 0.5 * (lo + hi)
        lo, hi = mid - 0.5 * min_width_U_r, mid + 0.5 * min_width_U_r
    if not hi > lo:
        raise ValueError(
            f"cell {row.cell!r}: a lock-in band of one point (U_r {lo:g}) and no width to widen it to"
        )
    return Flow(mode="band", Omega_lo=St * lo, Omega_hi=St * hi, n=int(n))
