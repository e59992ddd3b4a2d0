"""The Lyapunov review's numbers, from the long table of :func:`vivnes.numerics.lyapunov.review_table`.

The check's verdicts, the exponents by window as one row per case with where its
chaotic transient ends, and counts over the map sample and the nearby starts.  Plain
pandas on the table (no integration), so that the report built from them
(:func:`vivnes.present.reports.lyapunov_markdown`) needs no integrator.  Exponents and
thresholds are in [1/tau], window bounds in tau.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
import pandas as pd


def chaos_end(windows: Sequence[tuple[float, float]], exponents, threshold: float) -> float:
    """Where a chaotic transient ends, from its finite-time exponents by window.

    Returns the start tau of the first window from which every exponent is
    at most ``threshold`` [1/tau] (NaN values count as not chaotic); NaN if the
    last window is still above it (chaos persists to the end of the windows).
    If no window is above it, this is the first window's start.
    """
    lam = np.asarray(exponents, float)
    above = lam > threshold
    if len(lam) == 0 or above[-1]:
        return float("nan")
    idx = np.flatnonzero(above)
    first = 0 if len(idx) == 0 else idx[-1] + 1
    return float(windows[first][0])


def kernel_rows(table: pd.DataFrame, kind: str) -> pd.DataFrame:
    """The ``kind`` rows of the table estimated by the RK4 kernel."""
    return table[(table.kind == kind) & (table.method == "kernel")]


def _own_verdict(g: pd.DataFrame, base: str, threshold: float, rel_tol: float) -> dict:
    """The three estimates of the case ``base`` from its own start, and whether they agree."""
    own_rows = g[g.case == base].set_index("method").lyapunov
    k, own = own_rows.get("kernel", np.nan), own_rows.get("dop853_tangent", np.nan)
    same = own_rows.get("rk4_tangent", np.nan)
    expected = g.expected.iloc[0]
    rel = abs(own - k) / abs(k) if k != 0 else float("inf")
    if expected == "chaotic":
        ok = k > threshold and own > threshold and rel <= rel_tol
    else:
        ok = max(abs(k), abs(same), abs(own)) < threshold
    return {"case": base, "expected": expected, "kernel": k, "rk4_tangent": same,
            "dop853_tangent": own, "rel_diff_dop853": rel, "agrees": bool(ok)}


def _members_verdict(g: pd.DataFrame, threshold: float, rel_tol: float) -> dict:
    """Over a case and its nearby starts: how many are chaotic by each method, their means."""
    kk = g[g.method == "kernel"].lyapunov.to_numpy()
    dd = g[g.method == "dop853_tangent"].lyapunov.to_numpy()
    km = kk[kk > threshold].mean() if (kk > threshold).any() else np.nan
    dm = dd[dd > threshold].mean() if (dd > threshold).any() else np.nan
    rm = abs(dm - km) / abs(km)
    return dict(starts=len(kk), kernel_chaotic=int((kk > threshold).sum()),
                dop853_chaotic=int((dd > threshold).sum()), kernel_mean=km, dop853_mean=dm,
                rel_diff_mean=rm, agrees_mean=bool(rm <= rel_tol))


def check_verdicts(table: pd.DataFrame, threshold: float, rel_tol: float) -> pd.DataFrame:
    """One row per checked case (from the ``check`` rows of the review table).

    Columns: the three estimates from the case's own start, DOP853's relative
    difference from the kernel and ``agrees``: for a case expected chaotic,
    DOP853 and kernel both above ``threshold`` and within ``rel_tol`` of each
    other; otherwise all three below ``threshold`` in magnitude.  For a case
    with nearby starts (``<case>~k``) also, over the case and its starts, the
    number ``starts``, how many are chaotic (above ``threshold``) by each method
    and the mean exponent of those (``kernel_mean``, ``dop853_mean``), with
    ``agrees_mean``: the two means within ``rel_tol`` of each other.
    """
    chk = table[table.kind == "check"].copy()
    chk["base"] = chk.case.str.split("~").str[0]
    out = []
    for base, g in chk.groupby("base", sort=False):
        row = _own_verdict(g, base, threshold, rel_tol)
        if g.case.nunique() > 1:
            row.update(_members_verdict(g, threshold, rel_tol))
        out.append(row)
    return pd.DataFrame(out)


def window_wide(table: pd.DataFrame, kind: str, threshold: float, method: str = "kernel") -> pd.DataFrame:
    """The ``kind`` rows of the review table as one row per case, one column
    per window (``"a-b"``), and ``chaos_ends`` (:func:`chaos_end`; NaN: persists)."""
    sub = table[(table.kind == kind) & (table.method == method)]
    out = []
    for case, g in sub.groupby("case", sort=False):
        g = g.sort_values("tau_start")
        w = list(zip(g.tau_start, g.tau_end))
        row = {"case": case, "regime": g.expected.iloc[0], "U": g.U.iloc[0], "m_r": g.m_r.iloc[0],
               "r_r": g.r_r.iloc[0], "zeta_theta": g.zeta_theta.iloc[0]}
        row.update({f"{a:g}-{b:g}": v for (a, b), v in zip(w, g.lyapunov)})
        row["chaos_ends"] = chaos_end(w, g.lyapunov.to_numpy(), threshold)
        out.append(row)
    return pd.DataFrame(out)


def map_sample_counts(wide: pd.DataFrame, first_end: float) -> pd.DataFrame:
    """Per regime map, over its sampled points (rows ``map:row`` of :func:`window_wide`):
    ``points``, ``persisting`` (still chaotic in the last window) and ``quiet`` (at or
    below the threshold from tau ``first_end`` on)."""
    smp = wide[wide.case.str.contains(":")]
    rows = [{"map": name, "points": len(g), "persisting": int(g.chaos_ends.isna().sum()),
             "quiet": int((g.chaos_ends <= first_end).sum())}
            for name, g in smp.groupby(smp.case.str.split(":").str[0], sort=False)]
    return pd.DataFrame(rows, columns=["map", "points", "persisting", "quiet"])


def ensemble_summary(table: pd.DataFrame, threshold: float) -> pd.DataFrame:
    """Per chaotic case and window: how many ensemble members are chaotic there."""
    sub = kernel_rows(table, "ensemble").copy()
    if sub.empty:
        return pd.DataFrame(columns=["case", "window", "members", "chaotic"])
    sub["base"] = sub.case.str.split("~").str[0]
    sub["chaotic"] = sub.lyapunov > threshold
    g = sub.groupby(["base", "tau_start", "tau_end"], sort=False).agg(
        members=("chaotic", "size"), chaotic=("chaotic", "sum")).reset_index()
    g.insert(1, "window", [f"{a:g}-{b:g}" for a, b in zip(g.tau_start, g.tau_end)])
    return g.rename(columns={"base": "case"}).drop(columns=["tau_start", "tau_end"])


def ensemble_chaos_ends(table: pd.DataFrame, threshold: float) -> dict[str, np.ndarray]:
    """Per chaotic case (sorted by name): :func:`chaos_end` of each of its nearby starts."""
    sub = kernel_rows(table, "ensemble")
    out = {}
    for base in sorted({c.split("~")[0] for c in sub.case}):
        members = sub[sub.case.str.startswith(base + "~")].groupby("case", sort=False)
        out[base] = np.array([chaos_end(list(zip(g.tau_start, g.tau_end)), g.lyapunov.to_numpy(),
                                        threshold) for _, g in members])
    return out


__all__ = ["chaos_end", "kernel_rows", "check_verdicts", "window_wide", "map_sample_counts",
           "ensemble_summary", "ensemble_chaos_ends"]
