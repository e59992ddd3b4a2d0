"""Do the paper's conclusions survive the assumptions?  The claims of several variants side by side.

A *variant* is the main configuration with a few keys overridden (``variants:`` in
``config.yaml``), built by the same rules into its own folder.  This module takes
each variant's claims table (:func:`vivnes.analysis.claims.claims_table`) and PSO optima
table and lines them up: one row per claim, one verdict column per variant (main
first) and the evidence where it differs.  The report on them (which verdicts change
under which assumption) is :func:`vivnes.present.reports.robustness_markdown`.
"""
from __future__ import annotations

import pandas as pd

from vivnes.analysis.evidence import UNDETERMINED

#: The columns of :func:`robustness_table` that are not a variant's verdicts (so no variant
#: may take one of these names, nor ``main``).
TABLE_COLUMNS = ("claim", "where", "changes", "evidence")

#: The verdict of a claim a variant does not evaluate (e.g. the absorber study's claims in
#: a variant outside ``absorbers.variants``): shown, never counted as a change.
NOT_EVALUATED = "n/a"


def _judged(verdict):
    return (verdict != NOT_EVALUATED) & (verdict != UNDETERMINED)


def evaluated_in_both(verdict, reference) -> bool:
    """Do both verdicts judge the claim (neither is :data:`NOT_EVALUATED` nor
    :data:`vivnes.analysis.evidence.UNDETERMINED`, a rule without enough evidence)?  Works on strings
    and, element by element, on pandas columns."""
    return _judged(verdict) & _judged(reference)


def verdict_changed(verdict, reference) -> bool:
    """Is ``verdict`` a change from ``reference``: both evaluated, and different?  Works on
    strings and, element by element, on pandas columns."""
    return evaluated_in_both(verdict, reference) & (verdict != reference)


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
    verdict column per variant (``claims``' order, main first; :data:`NOT_EVALUATED` where a
    variant's table lacks the claim), ``changes`` (the variants that evaluate the claim, as
    the first does, to another verdict) and ``evidence`` (the first table's evidence, then
    each variant's where its evidence differs)."""
    names = list(claims)
    ref = claims[names[0]]
    order = list(dict.fromkeys(ref.claim))
    for name in names[1:]:
        order += [c for c in claims[name].claim if c not in order]
    by = {n: t.drop_duplicates("claim").set_index("claim") for n, t in claims.items()}
    rows = [_claim_row(c, names, by) for c in order]
    return pd.DataFrame(rows, columns=[*TABLE_COLUMNS[:2], *names, *TABLE_COLUMNS[2:]])


def _claim_row(c: str, names: list[str], by: dict[str, pd.DataFrame]) -> dict:
    """The row of claim ``c`` in :func:`robustness_table` (``by``: each run's claims by claim)."""
    row = {"claim": c, "where": next(by[n].loc[c, "where"] for n in names if c in by[n].index)}
    verdicts = {n: (by[n].loc[c, "verdict"] if c in by[n].index else NOT_EVALUATED) for n in names}
    row.update(verdicts)
    row["changes"] = ", ".join(n for n in names[1:] if verdict_changed(verdicts[n], verdicts[names[0]]))
    evidence = {n: by[n].loc[c, "evidence"] for n in names if c in by[n].index}
    first = evidence.get(names[0])
    parts = [f"{names[0]}: {first}"] if first is not None else []
    parts += [f"{n}: {e}" for n, e in evidence.items() if n != names[0] and e != first]
    row["evidence"] = " | ".join(parts)
    return row


def variant_columns(table: pd.DataFrame) -> list[str]:
    """The verdict columns of a :func:`robustness_table`, main first."""
    return [c for c in table.columns if c not in TABLE_COLUMNS]


def optima_by_variant(optima: dict[str, pd.DataFrame], flow: str = "band") -> pd.DataFrame:
    """The optima of one flow reading per variant: variant, criterion, m_r, r_r, S, regime."""
    rows = []
    for name, t in optima.items():
        for r in t[t.flow == flow].itertuples(index=False):
            rows.append({"variant": name, "criterion": r.criterion, "m_r": r.m_r, "r_r": r.r_r,
                         "S": r.S, "regime": r.regime})
    return pd.DataFrame(rows, columns=["variant", "criterion", "m_r", "r_r", "S", "regime"])
