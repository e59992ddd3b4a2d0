"""The order of the Snakemake report's Figures: the paper's (Fig 2 first).

Snakemake's report lists a category's entries sorted by their first label (by their path
when they have none, which put ``fig_phase`` before Fig 2: ``_`` sorts before digits).
:func:`figure_labels` gives each figure the labels ``figure`` ("Fig. 02" ... "Fig. 10",
zero-padded so that the text order is the number order; the phase portraits, which
complement Figs 2-6, "Figs 2-6, phase portraits", after them) and ``shows``.
"""
from __future__ import annotations

import re


def figure_labels(fig: str, shows: str) -> dict[str, str]:
    """The report labels of the paper figure ``fig`` ("figNN") or of ``fig_phase``."""
    if fig == "fig_phase":
        return {"figure": "Figs 2-6, phase portraits", "shows": shows}
    m = re.fullmatch(r"fig(\d+)", fig)
    if m is None:
        raise ValueError(f"figure_labels: {fig!r} is not a paper figure (figNN) nor fig_phase")
    return {"figure": f"Fig. {int(m[1]):02d}", "shows": shows}
