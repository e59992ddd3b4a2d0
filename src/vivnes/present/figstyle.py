"""How the figures look and what they call things: the display name of every identifier
(:func:`display_name`), the axis labels, the colour-blind-safe palettes (Okabe-Ito for
categories and regimes, viridis without its light end for ordered parameters), the type
sizes, the reduced-velocity axis, and :func:`save_figure` (PDF and PNG, cropped to what is
drawn, with deterministic bytes).
"""
from __future__ import annotations

import logging
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

#: fonts embedded as TrueType (Type 42), not Type 3, which many journals refuse
FONT_TYPES = {"pdf.fonttype": 42, "ps.fonttype": 42}
matplotlib.rcParams.update(FONT_TYPES)
# subsetting a TrueType font, fontTools warns on every save that the font's 'created' date
# (matplotlib's deterministic 0) "seems very low": noise on stderr and in every job's log
logging.getLogger("fontTools.ttLib.tables._h_e_a_d").setLevel(logging.ERROR)

from vivnes.io import atomic_path  # noqa: E402

COLUMN_WIDTH_IN = 3.5  # a journal column
DISPLAY = {  # identifiers and config keys, as a figure prints them
    "r_r": "$r_r$", "m_r": "$m_r$", "zeta_theta": r"$\zeta_\theta$", "U": "$U$", "U_r": "$U_r$",
    "Omega": r"$\Omega$", "eta": r"$\eta$", "theta": r"$\theta$", "theta_dot": r"$\theta'$",
    "A": "$A/D$", "A_LO": "$A_{LO}/D$", "lyapunov": r"$\lambda$",
    "total_energy": "total energy", "S": "$S$", "nes_share": "NES energy share",
    "band": "band reading", "omega1": r"$\Omega = 1$ reading",
    "lo": "locked NES (LO)", "nes": "NES",
}
#: the quantity a criterion is about, as the PSO figures draw it (not its cost, which is
#: minus S and minus the share: vivnes.analysis.efficiency.COST_SIGN)
QUANTITY_LABEL = {"total_energy": "mean total energy [$k D^2$] (minimised)",
                  "S": "band suppression $S$ [-] (maximised)",
                  "nes_share": "mean NES energy share [%] (maximised)"}
#: two quantities on one axis, each named with the mark that draws it
AMPLITUDE_LABEL = r"$\eta$ maxima (dots), $A/D = \sqrt{2}\,\mathrm{std}(\eta)$ (lines) [-]"
U_R_LABEL = r"reduced velocity $U_r = U/(f_0 D)$ [-]"
OKABE_ITO = ("#0072B2", "#E69F00", "#009E73", "#CC79A7", "#56B4E9", "#D55E00", "#F0E442", "#000000")
CHAOS_HATCH = "///"


def display_name(key: str) -> str:
    """How a figure prints the identifier ``key``: a symbol or words (:data:`DISPLAY`),
    ``<criterion>_optimum`` as "optimum of <criterion>", ``figNN`` as "Fig. N example";
    anything else as it is."""
    if key in DISPLAY:
        return DISPLAY[key]
    if key.endswith("_optimum") and key[: -len("_optimum")] in DISPLAY:
        return f"optimum of {DISPLAY[key[: -len('_optimum')]]}"
    m = re.fullmatch(r"fig0*(\d+)", key)
    return f"Fig. {m[1]} example" if m else key


def held_text(fixed: dict) -> str:
    """The fields held fixed, typeset: "$m_r$ = 0.3, $\\zeta_\\theta$ = 0.1"."""
    return ", ".join(f"{display_name(k)} = {v:g}" for k, v in fixed.items())


NO_VIV = "no VIV"  # drawn where A/D < plot.no_viv_A: the cylinder hardly moves
REGIME_COLORS = {NO_VIV: "#E8E8E8", "locked": "#CC79A7", "periodic": "#56B4E9", "SMR": "#009E73",
                 "rotation": "#E69F00", "chaotic": "#D55E00", "diverged": "#000000",
                 "invariant set": "#F0E442"}  # Okabe-Ito; the last: vivnes.analysis.basins.INVARIANT


def style(fontsize: float) -> dict:
    """matplotlib rc settings for a figure whose base type size is ``fontsize`` [pt]."""
    return {"font.size": fontsize, "axes.labelsize": fontsize, "legend.fontsize": fontsize - 1,
            "xtick.labelsize": fontsize - 1, "ytick.labelsize": fontsize - 1,
            "hatch.linewidth": 0.5, "svg.hashsalt": "vivnes", **FONT_TYPES}


PNG_DPI = 200  # the PNG beside every PDF
RASTER_DPI = 300  # dense dot clouds inside a PDF are drawn as an image at this resolution
#: margin kept around what is drawn [in]: 4 pt, so that at least 2 pt stay clear all round
#: (the tight box can miss half a frame line's width, and the frame touched the edge at 0.02 in)
PAD_IN = 4 / 72


def save_figure(fig, pdf: str | os.PathLike, png: str | os.PathLike | None = None) -> None:
    """Save ``fig`` as PDF (vector, dense dot clouds rasterised) and, if ``png`` is
    given, as a PNG at :data:`PNG_DPI`; each cropped to what is drawn (nothing cut off at
    an edge), written atomically, with deterministic bytes (no creation date; the same
    software string)."""
    crop = {"bbox_inches": "tight", "pad_inches": PAD_IN}
    with atomic_path(pdf) as tmp:  # TrueType fonts (FONT_TYPES, set for every figure above)
        fig.savefig(tmp, format="pdf", dpi=RASTER_DPI, **crop,
                    metadata={"CreationDate": None, "ModDate": None, "Producer": "vivnes / matplotlib"})
    if png is not None:
        with atomic_path(png) as tmp:
            fig.savefig(tmp, format="png", dpi=PNG_DPI, **crop, metadata={"Software": "vivnes / matplotlib"})
    plt.close(fig)


def ordered_colors(n: int) -> list:
    """``n`` colours for an ordered parameter (r_r, m_r): viridis, dark to mid green,
    without its light end (its green above 0.7 is faint on white at a line's width)."""
    return list(plt.get_cmap("viridis")(np.linspace(0.0, 0.7, n) if n > 1 else [0.0]))


def categorical_colors(n: int) -> list:
    """``n`` colour-blind-safe colours (Okabe-Ito) for unordered curves."""
    return [OKABE_ITO[k % len(OKABE_ITO)] for k in range(n)]


def reduced_velocity_axis(ax, U_per_U_r: float, top: bool = True) -> None:
    """Label the x axis of ``ax`` (drawn in U_r) and, if ``top``, add U in m/s on a
    secondary axis above it (``U_per_U_r``: m/s per unit of U_r, f0 D)."""
    ax.set_xlabel(U_R_LABEL)
    if top:
        sec = ax.secondary_xaxis("top", functions=(lambda x: x * U_per_U_r, lambda u: u / U_per_U_r))
        sec.set_xlabel("flow speed $U$ [m/s]")
