"""The absorber comparison's figure (docs/model.md §17): the band's residual amplitude of each
absorber's optimum against the mass ratio, and against the mistuning of the structure at one
mass ratio.  Takes the study's table (:func:`vivnes.analysis.absorber_verdicts.study_table`),
returns a Figure; names, palette and sizes from :mod:`vivnes.present.figstyle`.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

from vivnes.model.absorbers import ROWS
from vivnes.present.figstyle import COLUMN_WIDTH_IN, categorical_colors, plt, style

MARKERS = ("o", "s", "^", "v", "D")
LINESTYLES = {"tmd_den_hartog": "--", "rotational_nes_paper": ":"}
#: the paper's row drawn beneath, larger: where it shares its design with rotational_nes
#: (optimum_from), both stay visible
UNDER = {"rotational_nes_paper": {"zorder": 1.5, "ms": 4.6, "lw": 1.4}}
RESIDUAL_LABEL = r"residual amplitude $1 - S$ [-]"  # = mean A / mean A_LO over the band
DETUNE_LABEL = r"structure's frequency error $d$, $\omega_{\mathrm{true}} = \omega\,(1 + d)$ [%]"


def row_label(row: str, table: pd.DataFrame) -> str:
    """How the figure names an absorber row (the paper's row with its held zeta_theta)."""
    names = {"rotational_nes": r"rotational NES ($r_r$, $\zeta_\theta$ free)",
             "tmd": r"TMD ($f$, $\zeta_a$ free)", "tmd_den_hartog": "TMD, Den Hartog tuning",
             "cubic_nes": r"cubic NES ($\kappa$, $\zeta_a$ free)"}
    if row == "rotational_nes_paper":
        zt = table.loc[(table.absorber == row) & (table.detune == 0.0), "zeta_theta"]
        held = f" = {zt.iloc[0]:g}" if len(zt) else " held"
        return rf"rotational NES ($r_r$ free, $\zeta_\theta${held})"
    return names.get(row, row)


def _draw(ax, x, y, dependent, color, marker, ls, label=None, zorder=2.0, ms=3.2, lw=0.9):
    """One absorber's line with filled markers, hollow where S depends on the integrator."""
    ax.plot(x, y, ls=ls, marker=marker, color=color, lw=lw, ms=ms, label=label, zorder=zorder)
    dep = np.asarray(dependent, bool)
    ax.plot(x[dep], y[dep], marker, mfc="white", mec=color, ms=ms, mew=0.8, ls="none", zorder=zorder)


def _log_axis(ax) -> None:
    """A log y axis labelled 0.2, 0.5, 1, ... (plain numbers, no minor labels)."""
    ax.set_yscale("log")
    ax.yaxis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 3.0, 5.0, 7.0)))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_formatter(NullFormatter())


def absorbers_figure(table: pd.DataFrame, figure_m_r: float, plot: dict):
    """Two panels: (a) 1 - S of every row's nominal optimum against m_r; (b) 1 - S of every
    row's optimum at ``figure_m_r`` against the mistuning d [%].  Log y axes; hollow markers
    where S depends on the integrator (``integrator_dependent``); a black + on a nominal
    optimum that another row's optimum supplied (``optimum_from`` names a row: it had the
    larger S inside this row's bounds), said in the legend.  ``plot``: the config's plot
    section (width_in, fontsize)."""
    rows = [r for r in ROWS if r in set(table.absorber)]
    colors = dict(zip(rows, categorical_colors(len(rows))))
    with plt.rc_context(style(plot["fontsize"])):
        width = plot.get("width_in", COLUMN_WIDTH_IN)
        fig, (a, b) = plt.subplots(2, 1, figsize=(width, 1.35 * width), constrained_layout=True)
        for k, row in enumerate(rows):
            t = table[table.absorber == row]
            nom = t[t.detune == 0.0].sort_values("m_r")
            _draw(a, nom.m_r.to_numpy(float), nom.residual.to_numpy(float), nom.integrator_dependent,
                  colors[row], MARKERS[k % len(MARKERS)], LINESTYLES.get(row, "-"), row_label(row, table),
                  **UNDER.get(row, {}))
            took = nom[nom.optimum_from.isin(list(ROWS))]
            a.plot(took.m_r.to_numpy(float), took.residual.to_numpy(float), "+", color="k", ms=5,
                   mew=0.8, ls="none", zorder=4)
            at = t[np.isclose(t.m_r, figure_m_r)].sort_values("detune")
            _draw(b, 100.0 * at.detune.to_numpy(float), at.residual.to_numpy(float), at.integrator_dependent,
                  colors[row], MARKERS[k % len(MARKERS)], LINESTYLES.get(row, "-"), **UNDER.get(row, {}))
        for ax in (a, b):
            _log_axis(ax)
            ax.set_ylabel(RESIDUAL_LABEL)
            ax.grid(True, which="major", color="0.9", lw=0.5)
        a.set_xlabel("mass ratio $m_r$ [-]")
        a.set_title(r"(a) each absorber's optimum for band $S$, nominal structure", fontsize=plot["fontsize"])
        b.set_xlabel(DETUNE_LABEL)
        b.set_title(rf"(b) the optima at $m_r$ = {figure_m_r:g} on a mistuned structure",
                    fontsize=plot["fontsize"])
        handles, labels = a.get_legend_handles_labels()
        if table.integrator_dependent.astype(bool).any():
            handles.append(Line2D([], [], marker="o", mfc="white", mec="0.3", ls="none", ms=3.2))
            labels.append(r"hollow: $S$ depends on the integrator")
        nominal = table[table.detune == 0.0]
        for row, g in nominal[nominal.optimum_from.isin(list(ROWS))].groupby("absorber", sort=False):
            handles.append(Line2D([], [], marker="+", color="k", ls="none", ms=5, mew=0.8))
            labels.append(f"{row_label(row, table)} at $m_r$ = " + ", ".join(f"{m:g}" for m in g.m_r)
                          + ": the optimum of\n" + f"{row_label(g.optimum_from.iloc[0], table)} "
                          "(its own swarm found less, optimum_from)")
        fig.legend(handles, labels, loc="outside lower center", ncol=1, frameon=False,
                   fontsize=plot["fontsize"] - 1)
    return fig
