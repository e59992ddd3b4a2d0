"""The design chart's figure and page (issue 35, item 2; docs/model.md §20.7): the winner and its
residual 1 - S_lockin over (m*, zeta) for each added-mass budget m_r, each absorber's residual
against alpha, and the verdicts.  Reads ``results/tables/design_chart.csv``; no numba, no scipy."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from vivnes.analysis.design_chart import BAND, lockin_rows, nearest_cell, pareto_front
from vivnes.io.text import markdown_table
from vivnes.present.figstyle import COLUMN_WIDTH_IN, OKABE_ITO, plt, style

#: One colour per absorber row of the study.
ROW_COLORS = {
    "rotational_nes": OKABE_ITO[0],
    "rotational_nes_paper": OKABE_ITO[4],
    "tmd": OKABE_ITO[1],
    "tmd_den_hartog": OKABE_ITO[5],
    "cubic_nes": OKABE_ITO[2],
}
ROW_MARKERS = {
    "rotational_nes": "o",
    "rotational_nes_paper": "s",
    "tmd": "^",
    "tmd_den_hartog": "v",
    "cubic_nes": "D",
}


def design_chart_figure(
    table: pd.DataFrame, winners: pd.DataFrame, width_in: float = 2 * COLUMN_WIDTH_IN, fontsize: float = 7.0
):
    """Top row: one panel per m_r, the (m*, zeta) grid coloured by the winner (largest S_lockin on
    the nominal structure), its residual 1 - S_lockin printed in the cell.  Bottom: every
    absorber's residual against alpha = (m* + C_A) zeta, one marker per row, every m_r."""
    masses = sorted(winners.m_r.unique())
    m_stars = sorted(winners.m_star.unique())
    zetas = sorted(winners.zeta.unique())
    with plt.rc_context(style(fontsize)):
        fig = plt.figure(figsize=(width_in, 2.3 + 0.35 * len(m_stars)), layout="constrained")
        grid = fig.add_gridspec(2, len(masses), height_ratios=[0.42 * len(m_stars), 2.0])
        for j, m_r in enumerate(masses):
            ax = fig.add_subplot(grid[0, j])
            w = winners[winners.m_r == m_r]
            for _, r in w.iterrows():
                x, y = zetas.index(r.zeta), m_stars.index(r.m_star)
                ax.add_patch(
                    plt.Rectangle(
                        (x - 0.5, y - 0.5), 1, 1, color=ROW_COLORS.get(r.winner, "0.5"), alpha=0.55, lw=0
                    )
                )
                ax.text(x, y, f"{r.residual:.2g}", ha="center", va="center", fontsize=fontsize - 1)
            ax.set_xlim(-0.5, len(zetas) - 0.5)
            ax.set_ylim(-0.5, len(m_stars) - 0.5)
            ax.set_xticks(range(len(zetas)), [f"{z:g}" for z in zetas])
            ax.set_yticks(range(len(m_stars)), [f"{m:.3g}" for m in m_stars])
            ax.set_xlabel(r"structural damping $\zeta$ [-]")
            if j == 0:
                ax.set_ylabel(r"mass ratio $m^*$ [-]")
            ax.set_title(f"winner, $1 - S_{{lockin}}$ at $m_r$ = {m_r:g}", fontsize=fontsize)
        ax = fig.add_subplot(grid[1, :])
        chart = lockin_rows(table)
        nom = chart[(chart.detune == 0.0) & ~chart.blew_up.astype(bool)]
        for row, d in nom.groupby("absorber", sort=False):
            for m_r, e in d.groupby("m_r"):
                e = e.sort_values("alpha")
                ax.plot(
                    e.alpha,
                    1.0 - e.S_lockin,
                    ls="none",
                    marker=ROW_MARKERS.get(row, "o"),
                    ms=3,
                    mew=0.6,
                    mfc="none",
                    color=ROW_COLORS.get(row, "0.5"),
                    alpha=0.4 + 0.6 * masses.index(m_r) / max(1, len(masses) - 1),
                )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"mass-damping $\alpha = (m^* + C_A)\,\zeta$ [-]")
        ax.set_ylabel(r"residual $1 - S_{lockin}$ [-] (nominal)")
        ax.set_title(
            "every optimum: residual over the cylinder's own lock-in band (paler: smaller $m_r$)",
            fontsize=fontsize,
            loc="left",
        )
        handles = [
            Line2D([], [], ls="none", marker=ROW_MARKERS[r], mfc="none", color=c, label=r.replace("_", " "))
            for r, c in ROW_COLORS.items()
        ]
        handles += [
            Patch(color=c, alpha=0.55, label=f"winner: {r.replace('_', ' ')}")
            for r, c in ROW_COLORS.items()
            if r in set(winners.winner)
        ]
        fig.legend(handles=handles, loc="outside lower center", ncols=4, frameon=False, fontsize=fontsize - 1)
    return fig


def design_chart_markdown(
    table: pd.DataFrame, winners: pd.DataFrame, rows: pd.DataFrame, settings: dict
) -> str:
    """``results/design_chart.md``: the rules, the verdicts, the winner of every cell and budget."""
    w = winners.copy()
    out = [
        "# The design chart: which absorber, for which cylinder, at which added mass",
        "",
        "Beyond the paper (docs/model.md §20.7), `snakemake -j2 cylinders`. Each cylinder of the "
        "(m*, zeta) grid runs the absorber study's optimisation (the same rows, bounds, integrator and "
        "swarm code) for the band S over **its own lock-in**: Omega from St x the lower to St x the upper "
        f"end of the U_r band where the bare cylinder's A/D >= {settings['lockin_fraction']:g} x its peak "
        f"({settings['band_n']} points). `S_band` is the paper's Omega band "
        f"{settings['band']['Omega_lo']:g}-{settings['band']['Omega_hi']:g} on the same optimum. "
        "The winner is the row with the largest S_lockin on the nominal structure (blown-up rows never win); "
        "the margin is the runner-up's residual over the winner's. Each optimisation runs once per "
        f"swarm seed ({', '.join(str(s) for s in settings['seeds'])}): the best is kept, "
        "`S_seed_spread` is the seeds' max - min of the best S, and a verdict names the cells where "
        "the winner's lead in S over the "
        'runner-up is smaller than the larger of their spreads ("within the swarm\'s spread"). '
        "`stroke_over_D` is the absorber mass's largest excursion from the centre of its swing relative "
        "to the cylinder [D] over the band's permanent regime; `max_theta_rate` the rotational NES's largest "
        "|theta'| [rad per unit tau]. The rules are read again on the winner among the rows of stroke "
        f"<= {settings['stroke_limit_D']:g} D (`cylinders.stroke_limit_D`; columns `*_stroke_limited`).",
        "",
        "## Verdicts",
        "",
        markdown_table(rows),
        "",
        "## Winners",
        "",
        markdown_table(w, floatfmt=".3g"),
        "",
        "## The paper's cell against the absorber study",
        "",
        *_reproduction_lines(table, settings["band"]),
        "",
        "## Settings",
        "",
        f"{settings}",
        "",
    ]
    return "\n".join(out)


def _reproduction_lines(table: pd.DataFrame, band_flow: dict) -> list[str]:
    """The page's lines on the paper's cell's rows optimised for the paper's band ``band_flow``
    (``pso.flows.band``; rows ``objective`` = band) against the absorber study's rows
    (``reproduces``, ``S_absorber_study``)."""
    band = table[table.objective == BAND] if "objective" in table else table.iloc[:0]
    if band.empty:
        return [
            "The grid has no paper's cell (`cylinders.m_star` has no `paper` entry, or `cylinders.zeta` "
            "no entry equal to `physics.zeta`): no row was optimised for the paper's band."
        ]
    cols = ["absorber", "m_r", "detune", "S_band", "S_absorber_study", "reproduces", "optimum_from"]
    return [
        f"The paper's cylinder is the cell {band.cell.iloc[0]} (`physics`' m, rho and zeta). Its chart rows "
        f"are optimised for the band S over its own lock-in (Omega {band.Omega_lo.iloc[0]:.3g}-"
        f"{band.Omega_hi.iloc[0]:.3g}); its rows `objective = band` are optimised a second time as the "
        f"absorber study optimises them: for the paper's band (Omega {band_flow['Omega_lo']:g}-"
        f"{band_flow['Omega_hi']:g}, `pso.flows.band`), with the study's swarm (`pso`), landscape "
        "(`absorbers.landscape_n`) and bounds, the study's seed first and then the chart's other seeds. "
        "`reproduces` holds each against the study's row: `same` (the study's design and band S, bit for "
        "bit), `better` (another seed found a design of larger nominal band S: flagged), `worse`, "
        "`same design, other S`, or `not in the absorber study` (an m_r or detune the study does not run).",
        "",
        markdown_table(band[cols], floatfmt=".6g"),
    ]


def chart_table(parts: list[pd.DataFrame]) -> pd.DataFrame:
    """The chart's CSV: every cell's rows, the residual 1 - S_lockin added."""
    t = pd.concat(parts, ignore_index=True)
    t["residual"] = 1.0 - t.S_lockin
    return t.replace({np.inf: np.nan})


#: The devices whose Pareto fronts the figure draws: Parameters.absorber -> its label.
DEVICES = {"rotational": "rotational NES", "tmd": "TMD", "cubic": "cubic NES"}
DEVICE_COLORS = {"rotational": OKABE_ITO[0], "tmd": OKABE_ITO[1], "cubic": OKABE_ITO[2]}


def pareto_points(table: pd.DataFrame, designs: pd.DataFrame, cell: str, m_r: float) -> pd.DataFrame:
    """Every design of ``cell`` at ``m_r`` with a finite stroke and residual: the chart's nominal
    rows (``source`` "chart") and the optimisations' designs (each seed's optimum, every landscape
    point), with ``residual`` = 1 - S_lockin and ``on_front`` (:func:`pareto_front`, per device)."""
    cols = ["absorber", "kind", "source", "residual", "stroke_over_D"]
    table, designs = lockin_rows(table), lockin_rows(designs)
    nom = table[(table.cell == cell) & np.isclose(table.m_r, m_r) & (table.detune == 0.0)].assign(
        source="chart"
    )
    des = designs[(designs.cell == cell) & np.isclose(designs.m_r, m_r)]
    pts = pd.concat([nom, des], ignore_index=True)
    pts = pts[~pts.blew_up.astype(bool)][cols]
    pts = pts[np.isfinite(pts.residual) & np.isfinite(pts.stroke_over_D)].reset_index(drop=True)
    pts["on_front"] = False
    for kind, part in pts.groupby("kind"):
        pts.loc[part.index, "on_front"] = pareto_front(part.stroke_over_D, part.residual)
    return pts


def design_pareto_figure(
    table: pd.DataFrame,
    designs: pd.DataFrame,
    m_r: float,
    stroke_limit: float,
    paper_m_star: float,
    paper_zeta: float,
    width_in: float = COLUMN_WIDTH_IN,
    fontsize: float = 7.0,
):
    """The residual 1 - S_lockin against the stroke [D] of every design at ``m_r`` on the paper's
    cylinder (or, if the grid lacks it, the nearest cell, the title says so): the landscape
    points and the seeds' optima (open), the chart's optima (filled), each device's Pareto front
    (a line) and the stroke limit (dashed)."""
    cell, same = nearest_cell(table, paper_m_star, paper_zeta)
    c = table[table.cell == cell].iloc[0]
    pts = pareto_points(table, designs, cell, m_r)
    with plt.rc_context(style(fontsize)):
        fig, ax = plt.subplots(figsize=(width_in, 0.85 * width_in + 0.4), layout="constrained")
        # every design found (open) under the chart's optima (filled, labelled)
        for chart, style_of in ((False, lambda row: {"ms": 2.5, "mew": 0.5, "mfc": "none", "alpha": 0.6}),
                                (True, lambda row: {"ms": 5, "mew": 0.6, "mec": "k",
                                                    "label": f"{row.replace('_', ' ')} (chart's optimum)"})):
            for row, d in pts[(pts.source == "chart") == chart].groupby("absorber", sort=False):
                ax.plot(d.stroke_over_D, d.residual, ls="none", marker=ROW_MARKERS.get(row, "o"),
                        color=ROW_COLORS.get(row, "0.5"), **style_of(row))
        for kind, d in pts[pts.on_front].groupby("kind"):
            d = d.sort_values("stroke_over_D")
            ax.step(
                d.stroke_over_D,
                d.residual,
                where="post",
                color=DEVICE_COLORS.get(kind, "0.3"),
                lw=1.0,
                label=f"{DEVICES.get(kind, kind)}: Pareto front",
            )
        ax.axvline(stroke_limit, color="0.4", ls="--", lw=0.8, label=f"stroke limit {stroke_limit:g} D")
        if len(pts) and (pts.stroke_over_D > 0).all():
            ax.set_xscale("log")
        ax.set_xlabel(r"stroke: largest excursion of the absorber mass relative to the cylinder [$D$]")
        ax.set_ylabel(r"residual $1 - S_{lockin}$ [-]")
        where = (
            f"the paper's cylinder, m* = {c.m_star:.3g}, $\\zeta$ = {c.zeta:g}"
            if same
            else f"m* = {c.m_star:.3g}, $\\zeta$ = {c.zeta:g}, the grid's nearest cell:\n"
            "the paper's cylinder "
            f"(m* = {paper_m_star:.3g}, $\\zeta$ = {paper_zeta:g}) is not in the grid"
        )
        ax.set_title(
            f"residual against stroke at $m_r$ = {m_r:g}\n{where}\n"
            "open: landscape points and each seed's optimum",
            fontsize=fontsize,
        )
        if not len(pts):
            ax.text(0.5, 0.5, "no design with a finite stroke", transform=ax.transAxes, ha="center")
        ax.legend(loc="best", frameon=False, fontsize=fontsize - 1.5)
    return fig
