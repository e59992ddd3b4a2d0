"""What a verdict needs: the verdict words, the counting rule that says ``undetermined``
without evidence (docs/model.md §14), and how a dissipated share is read.

Shared by :mod:`vivnes.analysis.claims`, :mod:`vivnes.analysis.absorber_verdicts`,
:mod:`vivnes.analysis.robustness` and :mod:`vivnes.present.reports`, so that an edit of the paper's
claims reruns only the claims.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

VERDICTS = ("reproduced", "partly", "not reproduced", "undetermined")
#: ``undetermined``: the run gives the rule too little evidence to decide (nothing to
#: count, NaN evidence, or unknown cases that could tip it either way; docs/model.md §14).
REPRODUCED, PARTLY, NOT, UNDETERMINED = VERDICTS


def count_rule(n_true: int, n: int, n_unknown: int = 0) -> str:
    """Of ``n`` cases, ``n_true`` hold and ``n_unknown`` cannot be judged (NaN evidence):
    reproduced: all n hold; partly: some; not reproduced: none; undetermined when n = 0,
    or when the unknown cases could give either of two verdicts."""
    n_false = n - n_true - n_unknown
    if n == 0 or n_unknown == n:
        return UNDETERMINED
    if n_true == n:
        return REPRODUCED
    if n_true > 0 and n_false > 0:
        return PARTLY
    return UNDETERMINED if n_unknown else (PARTLY if n_true > 0 else NOT)


def count_finite(holds, evidence) -> tuple[int, int, int]:
    """(n_true, n, n_unknown) for :func:`count_rule`: ``holds`` element by element, a case
    unknown where its ``evidence`` is NaN or None."""
    known = ~pd.isna(pd.Series(list(evidence), dtype=object)).to_numpy()
    holds = np.asarray(holds, bool)
    return int((holds & known).sum()), len(known), int((~known).sum())


#: Over a permanent regime the NES can dissipate at most the fluid force's work (energy
#: balance: the work feeds both dampers); a larger ``dissipated_share`` [%] means the stored
#: energy fell over the window, which is then too short to be permanent.
FULL_SHARE = 100.0


def share_text(share: float) -> str:
    """A ``dissipated_share`` [%] as the reports print it, flagged past :data:`FULL_SHARE`."""
    flag = " (over 100 %: the window is not a permanent regime)" if share > FULL_SHARE else ""
    return f"{share:.1f} %{flag}"
