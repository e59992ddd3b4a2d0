"""The lock-in frequency figure (docs/model.md §13.1): the dominant frequencies of eta and
of q by the natural frequency f_n, against the reduced velocity, for the locked baseline
and the band optima, with each system's Strouhal line St U / D (in units of f_n: Omega).

Reads the tables of :func:`vivnes.study.frequency.frequency_sweep`; imports neither numba nor
scipy (a plot job starts quickly).
"""
from __future__ import annotations

import pandas as pd
from matplotlib.lines import Line2D

from vivnes.present.figstyle import (COLUMN_WIDTH_IN, OKABE_ITO, display_name, plt, reduced_velocity_axis,
                                     style)

#: One marker per system, so that the curves differ by shape as well as by colour.
MARKERS = ("o", "s", "^", "D", "v", "P")
PANELS = (("f_eta_over_f_n", r"$f_\eta / f_n$ [-]", r"(a) cylinder, $\eta$"),
          ("f_q_over_f_n", r"$f_q / f_n$ [-]", r"(b) wake, $q$"))


def _label(system: str, d: pd.DataFrame, baseline_of: str) -> str:
    r = d.iloc[0]
    if system == "lo":
        return f"locked baseline (LO) of the {display_name(baseline_of)} optimum, $m_r$={r.m_r:.3g}"
    return (f"{display_name(system + '_optimum')}: $m_r$={r.m_r:.3g}, $r_r$={r.r_r:.3g}, "
            f"$\\zeta_\\theta$={r.zeta_theta:g}")


def frequency_figure(curves: list[tuple[str, pd.DataFrame]], baseline_of: str, U_per_U_r: float,
                     width_in: float = COLUMN_WIDTH_IN, height_in: float = 4.6,
                     fontsize: float = 7.0, marker_size: float = 2.0):
    """Two panels, f_eta / f_n (top) and f_q / f_n (bottom) against U_r (``U_per_U_r``: m/s
    per unit of U_r; U in m/s on the top axis).  ``curves``: (system, table) in the
    legend's order, system ``lo`` (the locked baseline of ``baseline_of``'s optimum) or a
    criterion.  Each system's points in its colour and marker (blown-up points left out),
    its Strouhal line dashed in the same colour, f = f_n dotted."""
    colors = ["k", *OKABE_ITO[:len(curves) - 1]] if curves and curves[0][0] == "lo" else list(OKABE_ITO)
    with plt.rc_context(style(fontsize)):
        fig, axes = plt.subplots(2, 1, figsize=(width_in, height_in), sharex=True,
                                 layout="constrained")
        handles = []
        for k, (system, d) in enumerate(curves):
            d = d[~d.blew_up.to_numpy(bool)]
            color, marker = colors[k % len(colors)], MARKERS[k % len(MARKERS)]
            for ax, (column, _, _) in zip(axes, PANELS):
                ax.plot(d.U_r, d.Omega, color=color, lw=0.6, ls="--", zorder=1)
                ax.plot(d.U_r, d[column], ls="none", marker=marker, ms=marker_size, mew=0.4,
                        mfc="none", color=color, zorder=2)
            handles.append(Line2D([], [], ls="none", marker=marker, ms=3, mew=0.6, mfc="none",
                                  color=color, label=_label(system, d, baseline_of)))
        handles.append(Line2D([], [], color="0.4", lw=0.6, ls="--",
                              label=r"Strouhal $f = St\,U/D$, i.e. $f/f_n = \Omega$ (each system's colour)"))
        handles.append(Line2D([], [], color="0.4", lw=0.6, ls=":", label=r"$f = f_n$"))
        # two normalisations, on purpose: one U_r axis for every mass ratio, and each
        # system's frequencies against its own natural frequency
        handles.append(Line2D([], [], ls="none", label=r"$U_r$ by the bare cylinder's $f_0$ (one axis for "
                              "every $m_r$);\n" r"$f$ by each system's own $f_n = f_0/\sqrt{1 + m_r}$"))
        for ax, (_, ylabel, title) in zip(axes, PANELS):
            ax.axhline(1.0, color="0.4", lw=0.6, ls=":", zorder=0)
            ax.set_ylabel(ylabel)
            ax.text(0.02, 0.96, title, transform=ax.transAxes, va="top", ha="left")
        reduced_velocity_axis(axes[0], U_per_U_r)
        axes[0].set_xlabel("")
        reduced_velocity_axis(axes[-1], U_per_U_r, top=False)
        fig.legend(handles=handles, loc="outside lower center", ncol=1, frameon=False,
                   fontsize=fontsize - 1.5)
    return fig
