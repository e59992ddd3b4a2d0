"""Every figure: the regime time responses (Figs 2-6) and the optima's (Fig 9), the
bifurcation diagrams (Figs 7, 8, 10), the PSO landscape and convergence, the regime maps,
the hysteresis sweeps and the basins of attraction.

Functions take tables (pandas) and plain values and return a matplotlib
Figure; :func:`save_figure` writes it (PDF and PNG) atomically with deterministic bytes (no
creation date in the PDF metadata).
"""
from __future__ import annotations

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .io import atomic_path  # noqa: E402

COLUMN_WIDTH_IN = 3.5  # a journal column
SYMBOLS = {"r_r": "$r_r$", "m_r": "$m_r$", "zeta_theta": r"$\zeta_\theta$"}  # design fields, as typeset
TIMESERIES_COLUMNS = ("tau", "eta", "theta_dot", "nes_share", "eta_LO")  # what a time-series figure reads
COST_LABEL = {"total_energy": "cost: mean E [$k D^2$]", "S": "cost: $-S$ [-]",
              "nes_share": "cost: $-$NES share [%]"}


PNG_DPI = 200  # the PNG beside every PDF
RASTER_DPI = 300  # dense dot clouds inside a PDF are drawn as an image at this resolution


def save_figure(fig, pdf: str | os.PathLike, png: str | os.PathLike | None = None) -> None:
    """Save ``fig`` as PDF (vector, dense dot clouds rasterised) and, if ``png`` is
    given, as a PNG at :data:`PNG_DPI`; each written atomically, with deterministic
    bytes (no creation date; the same software string)."""
    with atomic_path(pdf) as tmp:
        fig.savefig(tmp, format="pdf", dpi=RASTER_DPI,
                    metadata={"CreationDate": None, "ModDate": None, "Producer": "vivnes / matplotlib"})
    if png is not None:
        with atomic_path(png) as tmp:
            fig.savefig(tmp, format="png", dpi=PNG_DPI, metadata={"Software": "vivnes / matplotlib"})
    plt.close(fig)


def _maxima_cloud(d: pd.DataFrame, column: str = "eta_maxima") -> tuple[np.ndarray, np.ndarray]:
    """(U, maximum) pairs of every recorded eta maximum in ``d`` (one row per U)."""
    lists = d[column].to_numpy()
    counts = np.fromiter((len(m) for m in lists), dtype=np.int64, count=len(lists))
    if counts.sum() == 0:
        return np.empty(0), np.empty(0)
    return np.repeat(d.U.to_numpy(), counts), np.concatenate([np.asarray(m, float) for m in lists])


def _style(fontsize: float) -> dict:
    return {"font.size": fontsize, "axes.labelsize": fontsize, "legend.fontsize": fontsize - 1,
            "xtick.labelsize": fontsize - 1, "ytick.labelsize": fontsize - 1,
            "svg.hashsalt": "vivnes"}


def draw_timeseries(axes, ts: pd.DataFrame, info: dict, fontsize: float, legend: bool = True):
    """Into three stacked axes: eta (baseline behind), theta', NES energy share;
    the permanent regime shaded."""
    ax = axes[0]
    ax.plot(ts.tau, ts.eta_LO, color="0.75", lw=0.4, label="locked NES (LO)")
    ax.plot(ts.tau, ts.eta, color="C0", lw=0.4, label="NES")
    ax.set_ylabel(r"$\eta = y/D$ [-]")
    if legend:
        ax.legend(loc="lower right", ncol=2, frameon=False, fontsize=fontsize - 1.5)
    axes[1].plot(ts.tau, ts.theta_dot, color="C1", lw=0.4)
    axes[1].set_ylabel(r"$\theta'$ [rad per unit $\tau$]")
    axes[2].plot(ts.tau, ts.nes_share, color="C2", lw=0.4)
    axes[2].set_ylabel("NES energy [%]")
    axes[2].set_ylim(0, 100)
    axes[2].set_xlabel(r"$\tau = \omega t$ [-]")
    for a in axes:
        a.axvspan(info["tau_permanent"], ts.tau.iloc[-1], color="0.93", zorder=-1, lw=0)


def _design_text(info: dict) -> str:
    return (f"$m_r$={info['m_r']:.3g}, $r_r$={info['r_r']:.3g}, $\\zeta_\\theta$={info['zeta_theta']:g}, "
            f"U={info['U']:.4g} m/s ($\\Omega$={info['Omega']:.3f})")


def _num(x, fmt):  # None (JSON null) or NaN: a blown-up run has no amplitude
    return "n/a" if x is None or x != x else format(x, fmt)


def _result_text(info: dict) -> str:
    if info.get("blew_up"):
        return f"classifier: {info['regime']}; blew up at $\\tau$={info['tau_blowup']:.4g}"
    return (f"classifier: {info['regime']}; A={_num(info['A'], '.3f')}, "
            f"$A_{{LO}}$={_num(info['A_LO'], '.3f')}, S={_num(info['S'], '.2f')}")


def regime_figure(ts: pd.DataFrame, info: dict, width_in: float = COLUMN_WIDTH_IN,
                  height_in: float = 4.2, fontsize: float = 7.0):
    """Figs 2-6: eta(tau) (baseline behind it), theta'(tau) and the NES energy share.

    ``ts`` has columns tau, eta, theta_dot, nes_share and eta_LO; ``info`` the
    case's parameters and results (m_r, r_r, zeta_theta, U, Omega, regime,
    expected, A, A_LO, S, tau_permanent, found_at, n_scan).
    """
    with plt.rc_context(_style(fontsize)):
        fig, axes = plt.subplots(3, 1, figsize=(width_in, height_in), sharex=True,
                                 constrained_layout=True)
        draw_timeseries(axes, ts, info, fontsize)
        tail = _result_text(info)
        if info["regime"] != info["expected"]:
            found = info.get("found_at") or []
            tail += (f"\npaper: {info['expected']}; found at {len(found)} of {info.get('n_scan', 0)} "
                     f"scanned U" + ("" if found else " (none)"))
        elif info.get("U_confirmed") is False:
            near = info.get("nearest_confirmed_U")
            tail += (f"\nnot confirmed by the reference integrator ({info.get('regime_reference')} there); "
                     + (f"confirmed at U = {near:.3f} m/s" if near is not None
                        else "confirmed at no scanned U"))
        axes[0].set_title(_design_text(info) + "\n" + tail, fontsize=fontsize - 0.5)
    return fig


def optima_figure(series: list[tuple[str, pd.DataFrame, dict]], width_in: float = 7.0,
                  height_in: float = 4.2, fontsize: float = 7.0):
    """Fig 9: one column per optimum (label, time series, info), as in Figs 2-6."""
    with plt.rc_context(_style(fontsize)):
        fig, axes = plt.subplots(3, len(series), figsize=(width_in, height_in), sharex=True,
                                 constrained_layout=True, squeeze=False)
        for k, (label, ts, info) in enumerate(series):
            draw_timeseries(axes[:, k], ts, info, fontsize, legend=k == 0)
            axes[0, k].set_title(f"({chr(97 + k)}) {label}\n" + _design_text(info) + "\n"
                                 + _result_text(info), fontsize=fontsize - 1.5)
    return fig


def landscape_figure(panels: list[dict], width_in: float = 7.0, height_in: float = 4.6,
                     fontsize: float = 7.0):
    """The cost landscape per (flow, criterion) panel as a heat map, the swarm's
    best position over iterations on top, and the grid optimum marked.

    Each panel: flow, criterion, grid (m_r, r_r, cost columns), path (best_m_r,
    best_r_r per iteration), pso (m_r, r_r).
    """
    flows = list(dict.fromkeys(p["flow"] for p in panels))
    crits = list(dict.fromkeys(p["criterion"] for p in panels))
    with plt.rc_context(_style(fontsize)):
        fig, axes = plt.subplots(len(flows), len(crits), figsize=(width_in, height_in),
                                 constrained_layout=True, squeeze=False)
        for p in panels:
            ax = axes[flows.index(p["flow"]), crits.index(p["criterion"])]
            g = p["grid"]
            m_r, r_r = np.unique(g.m_r), np.unique(g.r_r)
            C = g.pivot(index="r_r", columns="m_r", values="cost").to_numpy()
            C = np.where(np.isfinite(C), C, np.nan)
            mesh = ax.pcolormesh(m_r, r_r, C, shading="nearest", cmap="viridis", rasterized=True)
            fig.colorbar(mesh, ax=ax, label=COST_LABEL.get(p["criterion"], "cost"), shrink=0.9)
            ax.plot(p["path"].best_m_r, p["path"].best_r_r, "-", color="w", lw=0.7,
                    label="swarm best, by iteration")
            ax.plot(p["pso"][0], p["pso"][1], "o", mfc="none", mec="r", ms=5, label="PSO optimum")
            k = int(np.nanargmin(g.cost.to_numpy()))
            ax.plot(g.m_r.iloc[k], g.r_r.iloc[k], "x", color="m", ms=5, label="grid optimum")
            ax.set_title(f"{p['criterion']} ({p['flow']})", fontsize=fontsize)
            ax.set_xlabel("$m_r$ [-]")
            ax.set_ylabel("$r_r$ [-]")
        axes[0, 0].legend(frameon=True, fontsize=fontsize - 2, loc="upper right")
    return fig


def convergence_figure(runs: list[dict], width_in: float = 7.0, height_in: float = 2.2,
                       fontsize: float = 7.0):
    """Best cost against iteration, one panel per criterion, one line per flow.

    Each run: criterion, flow, history (iteration, best_cost)."""
    crits = list(dict.fromkeys(r["criterion"] for r in runs))
    with plt.rc_context(_style(fontsize)):
        fig, axes = plt.subplots(1, len(crits), figsize=(width_in, height_in),
                                 constrained_layout=True, squeeze=False)
        for r in runs:
            ax = axes[0, crits.index(r["criterion"])]
            h = r["history"].groupby("iteration").best_cost.first()
            ax.plot(h.index, h.to_numpy(), drawstyle="steps-post", label=r["flow"])
            ax.set_title(r["criterion"], fontsize=fontsize)
            ax.set_xlabel("iteration")
            ax.set_ylabel("best " + COST_LABEL.get(r["criterion"], "cost"))
            ax.legend(frameon=False)
    return fig


def bifurcation_figure(curves: list[tuple[str, pd.DataFrame]], title: str,
                       width_in: float = COLUMN_WIDTH_IN, height_in: float = 2.8,
                       fontsize: float = 7.0, marker_size: float = 0.8,
                       accuracy: list[pd.DataFrame] | None = None):
    """Local maxima of eta over the permanent regime against U, one colour per
    curve, A = sqrt(2) std(eta) as a line, and each curve's locked-NES baseline
    (A_LO, dashed).  Blown-up points are left off (and counted in the legend).
    With ``accuracy`` (one table per curve, columns U, A_rk4,
    integrator_dependent), the re-integrated points are circled on the A line:
    filled if reliable, hollow if the answer depends on the integrator."""
    with plt.rc_context(_style(fontsize)):
        fig, ax = plt.subplots(figsize=(width_in, height_in), constrained_layout=True)
        drawn_lo: set[tuple] = set()  # curves that share a baseline (Fig 7) draw it once
        for k, (label, df) in enumerate(curves):
            color = f"C{k % 10}"
            ok = ~df.blew_up.to_numpy(bool)
            d = df[ok]
            U, pk = _maxima_cloud(d)
            n_bad = int((~ok).sum())
            ax.plot(U, pk, color=color, marker=".", ms=marker_size, ls="none", mew=0, rasterized=True)
            starts = d.start.unique() if "start" in d else ["fixed"]
            for s in starts:  # continuation 'both': U increasing solid, decreasing dotted
                ds = d[d.start == s] if "start" in d else d
                tag = "" if len(starts) == 1 else f", U {'increasing' if s == 'up' else 'decreasing'}"
                ax.plot(ds.U, ds.A, color=color, lw=0.8, ls=":" if s == "down" else "-",
                        label=label + tag + (f" ({n_bad} diverged)" if n_bad else ""))
            if accuracy is not None:
                acc = accuracy[k]
                dep = acc.integrator_dependent.to_numpy(bool)
                ax.plot(acc.U[~dep], acc.A_rk4[~dep], "o", color=color, ms=3, mew=0.6)
                ax.plot(acc.U[dep], acc.A_rk4[dep], "o", mfc="none", mec=color, ms=3, mew=0.6)
            key = tuple(np.round(df.A_LO.to_numpy(), 12))
            if key not in drawn_lo:
                drawn_lo.add(key)
                first = len(drawn_lo) == 1
                ax.plot(df.U, df.A_LO, color="k" if first else color, lw=0.6, ls="--",
                        label="locked NES (LO), $A_{LO}$" if first else None)
        ax.set_xlabel("U [m/s]")
        ax.set_ylabel(r"maxima of $\eta$; A [-]")
        ax.set_title(title, fontsize=fontsize)
        ax.set_ylim(bottom=0)
        fig.legend(frameon=False, loc="outside lower center", ncol=2)
    return fig


def configured_bifurcation_figure(curves: list[tuple[str, pd.DataFrame]], sources: list[str],
                                  accuracy: pd.DataFrame, title: str, plot: dict):
    """:func:`bifurcation_figure` laid out by the ``plot`` config section; ``accuracy`` is
    one table for all the curves, its ``source`` column naming each curve's file (``sources``,
    in the order of ``curves``)."""
    return bifurcation_figure(curves, title=title, width_in=plot["width_in"],
                              height_in=plot["bifurcation_height_in"], fontsize=plot["fontsize"],
                              marker_size=plot["marker_size"],
                              accuracy=[accuracy[accuracy.source == s] for s in sources])


REGIME_COLORS = {"locked": "#7f7f7f", "periodic": "#1f77b4", "SMR": "#2ca02c",
                 "rotation": "#ff7f0e", "chaotic": "#d62728", "diverged": "#000000"}


def _regime_image(ax, x, y, regime_grid):
    """Draw a (len(y), len(x)) grid of regime names as discrete colours; returns counts."""
    from matplotlib.colors import ListedColormap

    names = list(REGIME_COLORS)
    idx = np.vectorize(names.index)(regime_grid)
    ax.pcolormesh(x, y, idx, shading="nearest", cmap=ListedColormap(list(REGIME_COLORS.values())),
                  vmin=-0.5, vmax=len(names) - 0.5, rasterized=True)
    return {n: int((regime_grid == n).sum()) for n in names}


def _regime_legend(ax, counts, fontsize):
    from matplotlib.patches import Patch

    handles = [Patch(color=REGIME_COLORS[n], label=f"{n} ({c})") for n, c in counts.items() if c]
    ax.legend(handles=handles, fontsize=fontsize - 1.5, loc="upper right", framealpha=0.8)


def regime_map_figure(df: pd.DataFrame, vary: str, fixed: dict, lockin_A_LO_min: float,
                      width_in: float = COLUMN_WIDTH_IN, height_in: float = 3.0,
                      fontsize: float = 7.0):
    """Regime of every (U, vary) grid point, contours of S over it, and the
    locked baseline's lock-in band (A_LO = lockin_A_LO_min, dashed)."""
    names = {"r_r": "$r_r$", "m_r": "$m_r$"}
    U, V = np.unique(df.U), np.unique(df[vary])
    grid = lambda col: df.pivot(index=vary, columns="U", values=col).to_numpy()  # noqa: E731
    with plt.rc_context(_style(fontsize)):
        fig, ax = plt.subplots(figsize=(width_in, height_in), constrained_layout=True)
        counts = _regime_image(ax, U, V, grid("regime"))
        S = np.where(np.isfinite(grid("S").astype(float)), grid("S").astype(float), np.nan)
        cs = ax.contour(U, V, S, levels=[0.5, 0.8, 0.9], colors="w", linewidths=0.6)
        ax.clabel(cs, fontsize=fontsize - 2, fmt="S=%.1f")
        ax.contour(U, V, grid("A_LO").astype(float), levels=[lockin_A_LO_min], colors="k",
                   linestyles="--", linewidths=0.8)
        ax.plot([], [], "k--", lw=0.8, label="LO lock-in edge")
        _regime_legend(ax, counts, fontsize)
        ax.set_xlabel("U [m/s]")
        ax.set_ylabel(f"{names.get(vary, vary)} [-]")
        fixed_txt = ", ".join(f"{k}={v:g}" for k, v in fixed.items())
        ax.set_title(f"regime map ({fixed_txt}); dashed: locked-baseline lock-in edge "
                     f"($A_{{LO}}$={lockin_A_LO_min:g})", fontsize=fontsize - 1)
    return fig


def hysteresis_figure(curves: dict[tuple[str, str], pd.DataFrame], band_tol: float,
                      width_in: float = COLUMN_WIDTH_IN, height_in: float = 4.0,
                      fontsize: float = 7.0):
    """Up and down continuation sweeps, locked baseline (top) and NES design
    (bottom): A and the eta maxima; shaded where A_up and A_down differ by
    more than ``band_tol``."""
    with plt.rc_context(_style(fontsize)):
        fig, axes = plt.subplots(2, 1, figsize=(width_in, height_in), sharex=True,
                                 constrained_layout=True)
        for ax, system in zip(axes, ("lo", "nes")):
            up, down = curves[(system, "up")], curves[(system, "down")]
            for d, color, name in ((up, "C3", "U increasing"), (down, "C0", "U decreasing")):
                ok = ~d.blew_up.to_numpy(bool)
                dd = d[ok]
                Um, pk = _maxima_cloud(dd)
                ax.plot(Um, pk, ".", color=color, ms=0.8, mew=0, rasterized=True)
                ax.plot(dd.U, dd.A, color=color, lw=0.8, label=name)
            diff = np.abs(up.A.to_numpy() - down.A.to_numpy()) > band_tol
            ax.fill_between(up.U, 0, 1, where=diff, color="0.85", transform=ax.get_xaxis_transform(),
                            lw=0, label="hysteresis band")
            r = up.iloc[0]
            what = "locked baseline (LO)" if system == "lo" else "NES"
            ax.set_title(f"{what}: $m_r$={r.m_r:.3g}" + ("" if system == "lo" else
                         f", $r_r$={r.r_r:.3g}, $\\zeta_\\theta$={r.zeta_theta:g}"), fontsize=fontsize)
            ax.set_ylabel(r"maxima of $\eta$; A [-]")
            ax.set_ylim(bottom=0)
            ax.legend(frameon=False, fontsize=fontsize - 1.5, loc="upper left")
        axes[-1].set_xlabel("U [m/s]")
    return fig


def basins_figure(basins: list[tuple[str, pd.DataFrame]], width_in: float = 7.0,
                  height_in: float = 4.6, fontsize: float = 7.0):
    """Per design: regime reached (top) and A (bottom) over (theta(0), theta'(0))."""
    with plt.rc_context(_style(fontsize)):
        fig, axes = plt.subplots(2, len(basins), figsize=(width_in, height_in),
                                 constrained_layout=True, squeeze=False)
        for k, (label, df) in enumerate(basins):
            T, TD = np.unique(df.theta0), np.unique(df.theta_dot0)
            grid = lambda col: df.pivot(index="theta_dot0", columns="theta0", values=col).to_numpy()  # noqa: E731
            ax = axes[0, k]
            counts = _regime_image(ax, T, TD, grid("regime"))
            _regime_legend(ax, counts, fontsize)
            r = df.iloc[0]
            ax.set_title(f"{label}: $m_r$={r.m_r:.3g}, $r_r$={r.r_r:.3g}, $\\zeta_\\theta$={r.zeta_theta:g}, "
                         f"U={r.U:.4g} m/s", fontsize=fontsize - 1)
            ax = axes[1, k]
            mesh = ax.pcolormesh(T, TD, grid("A").astype(float), shading="nearest", cmap="magma",
                                 rasterized=True)
            fig.colorbar(mesh, ax=ax, label="A [-]")
            for a in axes[:, k]:
                a.set_xlabel(r"$\theta(0)$ [rad]")
                a.set_ylabel(r"$\theta'(0)$ [rad per unit $\tau$]")
                a.plot(np.pi / 2, 0.0, "w*", ms=6, mec="k", mew=0.4)  # the paper's initial state
    return fig
