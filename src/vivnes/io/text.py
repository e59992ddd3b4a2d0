"""The Markdown, CSV and text writers (atomic)."""
from __future__ import annotations

import os

import pandas as pd

from vivnes.io.atomic import atomic_path


def markdown_table(df: pd.DataFrame, floatfmt: str = ".4g") -> str:
    """``df`` as a GitHub Markdown table (floats formatted with ``floatfmt``; a ``|`` inside a
    cell, as in ``|S_DOP853 - S_RK4|``, escaped as ``\\|`` so that it does not split the row)."""
    def cell(v):
        text = format(v, floatfmt) if isinstance(v, float) else str(v)
        return text.replace("|", "\\|")

    head = "| " + " | ".join(cell(c) for c in df.columns) + " |"
    rule = "|" + "|".join("---" for _ in df.columns) + "|"
    body = ["| " + " | ".join(cell(v) for v in row) + " |" for row in df.itertuples(index=False)]
    return "\n".join([head, rule, *body])


def write_csv(df: pd.DataFrame, path: str | os.PathLike, float_format: str | None = "%.6g") -> None:
    """Write ``df`` to CSV atomically (no index; floats to 6 significant digits by default)."""
    with atomic_path(path) as tmp:
        df.to_csv(tmp, index=False, float_format=float_format)


def write_text(text: str, path: str | os.PathLike) -> None:
    """Write ``text`` (a Markdown report, say) atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
