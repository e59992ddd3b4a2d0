"""The suppression efficiency S of paper Eq. (3), and the three criteria of the paper's
optimisation with the sign of their costs: plain numpy, for the table and figure jobs that
compare amplitudes or draw costs without the compiled kernels."""
from __future__ import annotations

import numpy as np


def suppression(A_nes, A_lo):
    """Suppression efficiency S = 1 - A_NES / A_LO [-] (paper Eq. 3); A_NES, A_LO the
    characteristic amplitudes [-] with the absorber free and locked (scalars or arrays)."""
    return 1.0 - np.asarray(A_nes) / np.asarray(A_lo)


#: The three criteria of the paper's optimisation (Sec. 4.3), as costs to minimise
#: (:mod:`vivnes.study.objective`).
CRITERIA = ("total_energy", "S", "nes_share")
#: cost = COST_SIGN[criterion] x the quantity the criterion is about: the total energy is
#: minimised as it is, S and the NES share are maximised (their costs are minus them)
COST_SIGN = {"total_energy": 1.0, "S": -1.0, "nes_share": -1.0}
