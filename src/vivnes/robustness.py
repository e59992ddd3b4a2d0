"""Do the paper's conclusions survive the assumptions?  The claims of several variants side by side.

A *variant* is the main configuration with a few keys overridden (``variants:`` in
``config.yaml``), built by the same rules into its own folder.  This module takes
each variant's claims table (:func:`vivnes.claims.claims_table`) and PSO optima
table and lines them up: one row per claim, one verdict column per variant (main
first), the evidence where it differs, and a generated paragraph saying which
verdicts change under which assumption.
"""
from __future__ import annotations

import pandas as pd

from .io import markdown_table

MAIN = "main"


def flat_overrides(override: dict, prefix: str = "") -> list[str]:
    """A variant's overrides as ``key.path=value`` strings, in order."""
    out = []
    for k, v in override.items():
        if isinstance(v, dict):
            out += flat_overrides(v, f"{prefix}{k}.")
        else:
            out.append(f"{prefix}{k}={v}")
    return out


def robustness_table(claims: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """One row per claim (in the order of the first table): ``claim``, ``where``, a
    verdict column per variant (``claims``' order, main first), ``changes`` (the
    variants whose verdict differs from the first's) and ``evidence`` (the first
    table's evidence, then each variant's where its evidence differs)."""
    names = list(claims)
    ref = claims[names[0]]
    order = list(dict.fromkeys(ref.claim))
    for name in names[1:]:
        order += [c for c in claims[name].claim if c not in order]
    by = {n: t.drop_duplicates("claim").set_index("claim") for n, t in claims.items()}
    rows = []
    for c in order:
        row = {"claim": c, "where": next(by[n].loc[c, "where"] for n in names if c in by[n].index)}
        verdicts = {n: (by[n].loc[c, "verdict"] if c in by[n].index else "n/a") for n in names}
        row.update(verdicts)
        row["changes"] = ", ".join(n for n in names[1:] if verdicts[n] != verdicts[names[0]])
        evidence = {n: by[n].loc[c, "evidence"] for n in names if c in by[n].index}
        first = evidence.get(names[0])
        parts = [f"{names[0]}: {first}"] if first is not None else []
        parts += [f"{n}: {e}" for n, e in evidence.items() if n != names[0] and e != first]
        row["evidence"] = " | ".join(parts)
        rows.append(row)
    return pd.DataFrame(rows, columns=["claim", "where", *names, "changes", "evidence"])


def _variant_columns(table: pd.DataFrame) -> list[str]:
    """The verdict columns of a :func:`robustness_table`, main first."""
    return [c for c in table.columns if c not in ("claim", "where", "changes", "evidence")]


def optima_by_variant(optima: dict[str, pd.DataFrame], flow: str = "band") -> pd.DataFrame:
    """The optima of one flow reading per variant: variant, criterion, m_r, r_r, S, regime."""
    rows = []
    for name, t in optima.items():
        for r in t[t.flow == flow].itertuples(index=False):
            rows.append({"variant": name, "criterion": r.criterion, "m_r": r.m_r, "r_r": r.r_r,
                         "S": r.S, "regime": r.regime})
    return pd.DataFrame(rows, columns=["variant", "criterion", "m_r", "r_r", "S", "regime"])


def summary(table: pd.DataFrame, overrides: dict[str, dict]) -> str:
    """Which verdicts change under which assumption, as a paragraph."""
    names = _variant_columns(table)
    ref = names[0]
    sentences = []
    for n in names[1:]:
        what = ", ".join(flat_overrides(overrides.get(n, {}))) or "no override"
        moved = table[table[n] != table[ref]]
        if moved.empty:
            sentences.append(f"Under `{n}` ({what}) every verdict is the same as in `{ref}`.")
        else:
            items = "; ".join(f"\"{r.claim}\": {r[ref]} -> {r[n]}" for _, r in moved.iterrows())
            sentences.append(f"Under `{n}` ({what}) {len(moved)} of {len(table)} verdicts change: "
                             f"{items}.")
    stable = int((table["changes"] == "").sum())
    sentences.append(f"{stable} of {len(table)} claims have the same verdict in every variant.")
    return " ".join(sentences)


def robustness_markdown(table: pd.DataFrame, optima: pd.DataFrame, overrides: dict[str, dict]) -> str:
    """``results/robustness.md``: the verdicts per variant, the band optima, the summary."""
    verdict_cols = ["claim", *_variant_columns(table)]
    variants = "; ".join(f"`{n}`: {', '.join(flat_overrides(o)) or 'as main'}" for n, o in overrides.items())
    text = ["# Robustness of the paper's claims to our assumptions", "",
            "Each variant is the main configuration with the keys below overridden, built by the same "
            "rules into `results/variants/<name>/`; a verdict is computed by the same rule as in "
            "`results/claims.md`.", "",
            f"Variants: {variants}.", "",
            summary(table, overrides), "",
            markdown_table(table[verdict_cols]), "",
            "## The band optima per variant", "",
            markdown_table(optima), "",
            "## Evidence where it differs", "",
            markdown_table(table[["claim", "evidence"]]), ""]
    return "\n".join(text)
