"""The bare cylinder against the Griffin plot (docs/model.md §20): the published fits, the
mass and damping groups, the lock-in band of a response curve, and the verdicts.

Pure arithmetic (numpy and pandas only, no integrator): the sweep that produces the model's
curves is :mod:`vivnes.study.griffin`.

Groups, for a cylinder of mass ``m`` per unit length [kg/m], diameter ``D`` [m], in a fluid of
density ``rho`` [kg/m^3], structural damping ratio ``zeta``:

- the mass ratio m* = m / (rho pi D^2 / 4) (:func:`mass_ratio`);
- the mass-damping parameter alpha = (m* + C_A) zeta (:func:`mass_damping`, Govardhan &
  Williamson 2006, C_A = 1 the potential added-mass coefficient);
- the Skop-Griffin parameter S_G = 2 pi^3 St^2 m* zeta (:func:`skop_griffin_parameter`).

Fits (never tuned here; the constants are the authors'):

- :func:`govardhan_williamson_2006`: A* = (1 - 1.12 alpha + 0.30 alpha^2) log10(0.41 Re^0.36),
  stated by its authors for Re = 500-33000;
- :func:`skop_griffin`: A/D = 1.29 / (1 + 0.43 S_G)^3.35 (Skop & Griffin; Griffin 1980);
- :func:`lower_branch_frequency`: the frequency of the lower branch by Govardhan & Williamson
  (2000), f / f_N,water = sqrt((m* + C_A) / (m* - 0.54)), and in the model's f_n (in vacuum).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

#: Govardhan & Williamson's (2000) critical mass ratio: below it the lower branch never ends.
CRITICAL_MASS = 0.54
#: Govardhan & Williamson's (2006) Reynolds-number range of the compiled data behind their fit.
GW2006_RE_RANGE = (500.0, 33000.0)
#: The columns of ``results/tables/griffin.csv``, in order.
TABLE_COLUMNS = (
    "cell",
    "wake",
    "lam",
    "A0",
    "fluid",
    "m_star",
    "zeta",
    "alpha",
    "S_G",
    "rho",
    "m",
    "D",
    "nu",
    "Re",
    "peak_A_over_D",
    "U_r_peak",
    "lockin_lo_U_r",
    "lockin_hi_U_r",
    "lockin_width_U_r",
    "lockin_at_grid_end",
    "f_over_f_n",
    "f_over_f_n_water",
    "A_gw2006",
    "A_skop_griffin",
    "ratio_gw2006",
    "ratio_skop_griffin",
    "Re_in_gw2006_range",
    "f_lower_branch_over_f_n",
    "blew_up",
)


def mass_ratio(m, rho, D):
    """m* = m / (rho pi D^2 / 4) [-]: the cylinder's mass over the mass of fluid it displaces."""
    return np.asarray(m, float) / (np.asarray(rho, float) * math.pi * np.asarray(D, float) ** 2 / 4.0)


def mass_damping(m_star, zeta, C_A: float = 1.0):
    """alpha = (m* + C_A) zeta [-] (Govardhan & Williamson 2006)."""
    return (np.asarray(m_star, float) + C_A) * np.asarray(zeta, float)


def skop_griffin_parameter(m_star, zeta, St: float):
    """S_G = 2 pi^3 St^2 m* zeta [-], m* = m / (rho pi D^2 / 4); the same as
    8 pi^2 St^2 m zeta / (rho D^2), the form with the mass ratio m / (rho D^2)."""
    return 2.0 * math.pi**3 * St**2 * np.asarray(m_star, float) * np.asarray(zeta, float)


def reynolds(U, D, nu):
    """Re = U D / nu [-]."""
    return np.asarray(U, float) * D / np.asarray(nu, float)


def govardhan_williamson_2006(alpha, Re):
    """Peak A* = A/D by the modified Griffin plot (Govardhan & Williamson 2006, JFM 561):
    (1 - 1.12 alpha + 0.30 alpha^2) log10(0.41 Re^0.36).  Its authors compiled data for
    Re = 500-33000 (:data:`GW2006_RE_RANGE`); the quadratic g(alpha) falls to zero at
    alpha = 1.48, so the fit is read only where it is positive (NaN elsewhere)."""
    a = np.asarray(alpha, float)
    g = 1.0 - 1.12 * a + 0.30 * a**2
    out = g * np.log10(0.41 * np.asarray(Re, float) ** 0.36)
    return np.where((g > 0) & (a <= 1.12 / 0.6), out, np.nan)


def skop_griffin(S_G):
    """Peak A/D by the Skop-Griffin formula, 1.29 / (1 + 0.43 S_G)^3.35 (rigid cylinder,
    mode-shape factor 1)."""
    return 1.29 / (1.0 + 0.43 * np.asarray(S_G, float)) ** 3.35


def lower_branch_frequency(m_star, C_A: float = 1.0, water: bool = True):
    """The lower branch's frequency by Govardhan & Williamson (2000): f / f_N =
    sqrt((m* + C_A) / (m* - 0.54)) with f_N the natural frequency in still fluid
    (``water=True``, their definition), or the same over the natural frequency in vacuum
    sqrt(k/m), this model's f_n: sqrt(m* / (m* - 0.54)) (``water=False``; the model has no
    potential added mass, docs/model.md §20).  NaN at or below the critical mass."""
    ms = np.asarray(m_star, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = ((ms + C_A) if water else ms) / (ms - CRITICAL_MASS)
        return np.where(ms > CRITICAL_MASS, np.sqrt(ratio), np.nan)


def lower_branch_end_U_r(m_star, C_A: float = 1.0, water: bool = False):
    """The end of the lower branch (of synchronisation) by Govardhan & Williamson (2000):
    U*_end = 9.25 sqrt((m* + C_A) / (m* - 0.54)) in U* = U / (f_N D), f_N in still fluid
    (``water=True``), or in this model's U_r = U / (f_n D), f_n in vacuum:
    9.25 sqrt(m* / (m* - 0.54)) (``water=False``).  NaN at or below the critical mass."""
    return 9.25 * lower_branch_frequency(m_star, C_A, water)


def lockin_band(U_r, A, fraction: float) -> tuple[float, float, float, bool]:
    """The lock-in band of one response curve: the contiguous run of grid points around the
    largest A where A >= ``fraction`` x that peak.  Returns (lo, hi, width = hi - lo,
    at_grid_end: the run reaches either end of the grid, so the band may be wider).
    NaN (and False) if no A is finite and positive."""
    U_r, A = np.asarray(U_r, float), np.asarray(A, float)
    ok = np.isfinite(A)
    if not ok.any() or not np.nanmax(A) > 0:
        return math.nan, math.nan, math.nan, False
    k = int(np.nanargmax(A))
    above = ok & (A >= fraction * A[k])
    i = j = k
    while i > 0 and above[i - 1]:
        i -= 1
    while j < len(A) - 1 and above[j + 1]:
        j += 1
    return float(U_r[i]), float(U_r[j]), float(U_r[j] - U_r[i]), bool(i == 0 or j == len(A) - 1)


def fluid_of(m_star: float, water_below_m_star: float) -> str:
    """The fluid a cylinder of mass ratio ``m_star`` sits in: water below the threshold, air
    from it on (risers and tubes in water, chimneys and hangers in air)."""
    return "water" if m_star < water_below_m_star else "air"


def grid_cylinder(m_star: float, alpha: float, C_A: float, fluids: dict, water_below_m_star: float,
                  D: float) -> dict:
    """The cylinder of one cell of the Griffin grid (``griffin.m_star`` by ``griffin.alpha``):
    its ``fluid`` (:func:`fluid_of`), that fluid's ``rho`` [kg/m^3] and ``nu`` [m^2/s], ``zeta`` =
    alpha / (m* + C_A) [-] and ``m`` = m* rho pi D^2 / 4 [kg/m] (diameter ``D`` [m])."""
    fluid = fluid_of(float(m_star), water_below_m_star)
    rho = float(fluids[fluid]["rho"])
    return {"fluid": fluid, "rho": rho, "nu": float(fluids[fluid]["nu"]),
            "zeta": float(alpha) / (float(m_star) + C_A), "m": float(m_star) * rho * math.pi * D**2 / 4.0}


def with_fits(table: pd.DataFrame, St: float, C_A: float) -> pd.DataFrame:
    """``table`` (one row per cell and wake: m_star, zeta, peak_A_over_D, Re, f_over_f_n ...)
    with S_G, each fit at the row's own alpha, S_G and Re, the model over each fit, whether
    Re lies in Govardhan & Williamson's range, and the lower branch's frequency."""
    out = table.copy()
    out["S_G"] = skop_griffin_parameter(out.m_star, out.zeta, St)
    out["A_gw2006"] = govardhan_williamson_2006(out.alpha, out.Re)
    out["A_skop_griffin"] = skop_griffin(out.S_G)
    out["ratio_gw2006"] = out.peak_A_over_D / out.A_gw2006
    out["ratio_skop_griffin"] = out.peak_A_over_D / out.A_skop_griffin
    lo, hi = GW2006_RE_RANGE
    out["Re_in_gw2006_range"] = (out.Re >= lo) & (out.Re <= hi)
    out["f_lower_branch_over_f_n"] = lower_branch_frequency(out.m_star, C_A, water=False)
    out["f_over_f_n_water"] = out.f_over_f_n * np.sqrt(out.m_star / (out.m_star + C_A))
    return out


def _alpha_ranges(alpha: np.ndarray, ok: np.ndarray) -> str:
    """The runs of consecutive grid values of alpha (sorted) where ``ok`` holds, as text."""
    order = np.argsort(alpha)
    a, ok = alpha[order], ok[order]
    runs, start = [], None
    for i, good in enumerate(ok):
        if good and start is None:
            start = i
        if start is not None and (not good or i == len(ok) - 1):
            end = i if good else i - 1
            runs.append(f"{a[start]:.3g}" if start == end else f"{a[start]:.3g}-{a[end]:.3g}")
            start = None
    return ", ".join(runs) if runs else "none"


def within_factor(ratio, factor: float):
    """Whether the model over the fit lies within a factor ``factor`` either way."""
    r = np.asarray(ratio, float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (
            np.isfinite(r) & (r > 0) & (np.abs(np.log(r)) <= math.log(factor) * (1 + 1e-12))
        )  # 1/factor exactly counts


#: The fits judged: (the column of the model's ratio to it, its name, only cells whose Re lies
#: in the fit's range).
FITS = (
    ("ratio_gw2006", "Govardhan & Williamson (2006)", True),
    ("ratio_gw2006", "Govardhan & Williamson (2006), Re extrapolated", False),
    ("ratio_skop_griffin", "Skop-Griffin", False),
)


def verdicts(table: pd.DataFrame, factor: float) -> pd.DataFrame:
    """One verdict row per wake and fit: over the grid's cells (the paper's cylinder aside),
    how many have the model's peak A/D within ``factor`` of the fit, the alpha at which every
    m* does (the grid's alpha values, as ranges), the median and range of model / fit, and a
    verdict: ``holds`` (every cell within the factor), ``partly`` (some), ``does not hold``
    (none), ``undetermined`` (no cell with both numbers).  Govardhan & Williamson's fit is
    judged twice: on the cells whose Re lies in their range, and on every cell (extrapolated)."""
    rows = []
    grid = table[table.cell != "paper"]
    for wake, part in grid.groupby("wake", sort=False):
        for col, name, in_range in FITS:
            use = part[part.Re_in_gw2006_range.astype(bool)] if in_range else part
            r = use[col].to_numpy(float)
            good = within_factor(r, factor)
            have = np.isfinite(r)
            n, k = int(have.sum()), int(good.sum())
            by_alpha = use.assign(ok=good).groupby("alpha").ok.all()
            verdict = "undetermined" if n == 0 else "holds" if k == n else "partly" if k else "does not hold"
            rows.append(
                {
                    "wake": wake,
                    "fit": name,
                    "cells": n,
                    "within": k,
                    "alpha_all_m_star_within": _alpha_ranges(
                        by_alpha.index.to_numpy(float), by_alpha.to_numpy(bool)
                    ),
                    "median_ratio": float(np.nanmedian(r)) if n else math.nan,
                    "min_ratio": float(np.nanmin(r)) if n else math.nan,
                    "max_ratio": float(np.nanmax(r)) if n else math.nan,
                    "excluded_Re": int(len(part) - len(use)),
                    "verdict": verdict,
                }
            )
    return pd.DataFrame(rows)
