"""The suppression efficiency S of paper Eq. (3), plain numpy: the table jobs that only
compare amplitudes import it without the compiled kernels (no numba, no scipy)."""
from __future__ import annotations

import numpy as np


def suppression(A_nes, A_lo):
    """Suppression efficiency S = 1 - A_NES / A_LO [-] (paper Eq. 3); A_NES, A_LO the
    characteristic amplitudes [-] with the absorber free and locked (scalars or arrays)."""
    return 1.0 - np.asarray(A_nes) / np.asarray(A_lo)
