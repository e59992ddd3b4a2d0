"""How :func:`vivnes.pipeline.archive.verify` compares a result file whose bytes differ
from the archive's: the policy (:data:`POLICY`, the archive's ``TOLERANCE.json``) and the
comparison of two tables' numbers (:func:`compare_tables`).

Every result file is compared by its bytes first.  The policy names, by pattern, the files
that, when their bytes differ, have their numbers compared as a fallback: the Parquet and
CSV tables.  A CPU whose C library or numpy take other code paths (AVX-512 or FMA variants
of ``log``, ``exp``, the FFT, reductions) can change a table's floating-point numbers in
their last bits (docs/model.md §18.3); then the two tables' column names, types, shapes,
metadata and non-numeric values must still be equal, and their floating-point values close
(``numpy.isclose(here, archived, rtol, atol, equal_nan=True)``).  Integers, strings,
booleans are compared exactly: no last-bit difference of a libm function reaches them
without changing a verdict, which is a difference worth failing on.  Figures (PDF, PNG),
Markdown and every other file are compared by their bytes only.

A file within tolerance passes ``verify`` but is always listed, with the largest relative
difference and its column: a difference is never hidden.  A chaotic result whose
trajectory a last-bit difference changed differs by far more than the tolerance, or in its
shape or verdicts, and is reported as outside it (a failure); no column is exempted.
"""
from __future__ import annotations

import fnmatch
import io
import json
import math
import re
from dataclasses import dataclass, field

#: Relative tolerance of a table's floating-point numbers.  A libm function's or numpy SIMD
#: loop's variant differs in the last bit or few (a few 1e-16 relative); a reduction (a
#: sum, ``np.std``, the FFT) whose terms another code path adds in another order differs by
#: at most about n eps relative to its terms' magnitudes, 2.2e-10 for n = 10^6 samples.
#: 1e-9 covers that, and lies far below the 3 significant figures the article prints.
RTOL = 1e-9
#: Absolute tolerance: the floor for numbers that cancel to about zero (a mean of an
#: oscillation, a spectrum's empty bins) on the O(1) dimensionless scales of the model.
ATOL = 1e-12
#: The significant digits :func:`vivnes.io.write_csv` prints floats with by default
#: (``%.6g``).  A CSV column none of whose values carries more digits may differ by one
#: unit in its last digit when a last-bit difference crosses a rounding boundary, up to
#: :data:`CSV_PRINTED_RTOL` relative; a column printed with more digits gets :data:`RTOL`.
CSV_DIGITS = 6
CSV_PRINTED_RTOL = 10.0 ** (1 - CSV_DIGITS)
#: The member of the results archive that states the policy (not in MANIFEST.sha256).
MEMBER = "TOLERANCE.json"

_NUMBERS = {"compare": "numbers", "rtol": RTOL, "atol": ATOL}
#: The policy an archive carries: the first rule whose pattern (``fnmatch``, ``*`` matching
#: across ``/`` too) matches a result file's path decides; a file no rule matches, and
#: every file of an archive without this member, is compared by its bytes only.
POLICY = {
    "default": "bytes",
    "rules": [
        {"pattern": "results/*.parquet", **_NUMBERS},
        {"pattern": "results/*.csv", **_NUMBERS, "csv_digits": CSV_DIGITS,
         "csv_printed_rtol": CSV_PRINTED_RTOL},
    ],
    "semantics": "bytes first; a table whose bytes differ passes if its column names, types, shape, "
    "metadata and non-numeric values are equal and its floating-point values within rtol and atol "
    "(numpy.isclose, NaN equal to NaN); verify lists it as within tolerance, never as matching",
    "chaotic": "not exempted: a chaotic result changed by a last-bit difference shows as outside "
    "the tolerance",
    "see": "docs/model.md section 18.3",
}


def policy_text(policy: dict = POLICY) -> str:
    return json.dumps(policy, indent=2, sort_keys=True) + "\n"


def rule_for(path: str, policy: dict | None) -> dict | None:
    """The rule of ``policy`` that compares ``path`` by numbers, or None (by bytes)."""
    for rule in (policy or {}).get("rules", []):
        if fnmatch.fnmatchcase(path, rule.get("pattern", "")) and rule.get("compare") == "numbers":
            return rule
    return None


def tolerance_words(rule: dict) -> str:
    return f"rtol={rule['rtol']:g}, atol={rule['atol']:g}"


@dataclass
class Numbers:
    """The comparison of two tables: ``problem`` is None when they agree within tolerance;
    ``max_rel`` the largest relative difference of their floating-point values, in column
    ``column``; ``loosened`` the CSV columns compared to one unit in their last printed digit."""
    problem: str | None = None
    max_rel: float = 0.0
    column: str = ""
    loosened: list[str] = field(default_factory=list)

    def worse(self, column: str, rel: float) -> None:
        if rel > self.max_rel:
            self.max_rel, self.column = rel, column


def _relative(here, archived):
    import numpy as np

    diff = np.abs(here - archived)
    scale = np.abs(archived)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(scale > 0, diff / scale, diff)
    both_nan = np.isnan(here) & np.isnan(archived)
    same_inf = np.isinf(archived) & (here == archived)
    return np.where(both_nan | same_inf, 0.0, rel)


def close(name: str, here, archived, rtol: float, atol: float, out: Numbers) -> None:
    """Compare two float arrays of one column; the first column outside tolerance becomes
    ``out.problem``."""
    import numpy as np

    here, archived = np.asarray(here, dtype=float), np.asarray(archived, dtype=float)
    ok = np.isclose(here, archived, rtol=rtol, atol=atol, equal_nan=True)
    rel = _relative(here, archived)
    if rel.size:
        out.worse(name, float(np.nan_to_num(rel, nan=math.inf).max()))
    if not ok.all() and out.problem is None:
        worst = float(np.nan_to_num(rel[~ok], nan=math.inf).max())
        out.problem = (f"column {name!r}: {int((~ok).sum())} of {ok.size} values outside "
                       f"rtol={rtol:g}, atol={atol:g} (max relative difference {worst:.3g})")


# --- Parquet ----------------------------------------------------------------------------

def _json_numbers(where: str, here, archived, rule: dict, out: Numbers) -> None:
    """Walk two JSON values: floats compared to the tolerance, everything else exactly."""
    if isinstance(here, dict) and isinstance(archived, dict):
        if sorted(here) != sorted(archived):
            out.problem = out.problem or f"{where}: other keys"
        for key in sorted(set(here) & set(archived)):
            _json_numbers(f"{where}.{key}", here[key], archived[key], rule, out)
    elif isinstance(here, list) and isinstance(archived, list) and len(here) == len(archived):
        for k, (a, b) in enumerate(zip(here, archived)):
            _json_numbers(f"{where}[{k}]", a, b, rule, out)
    elif isinstance(here, float) and isinstance(archived, float):
        close(where, [here], [archived], rule["rtol"], rule["atol"], out)
    elif type(here) is not type(archived) or here != archived:
        out.problem = out.problem or f"{where}: {here!r} here, {archived!r} in the archive"


def _schema_metadata(here, archived, rule: dict, out: Numbers) -> None:
    """The schema metadata, ``pandas`` (pyarrow's record of the index; the types are compared
    column by column) and the file's digest (of its bytes, which differ) aside; the ``vivnes``
    results by :func:`_json_numbers`."""
    from vivnes.io.parquet import DIGEST_KEY

    def kept(table):
        meta = dict(table.schema.metadata or {})
        meta.pop(b"pandas", None)
        meta.pop(DIGEST_KEY.encode(), None)
        return meta, json.loads(meta.pop(b"vivnes", b"null"))

    (a, results_here), (b, results_archived) = kept(here), kept(archived)
    if a != b:
        out.problem = out.problem or "other schema metadata (its path)"
    _json_numbers("metadata", results_here, results_archived, rule, out)


def _column(name: str, here, archived, rule: dict, out: Numbers) -> None:
    import pyarrow as pa
    import pyarrow.types as pt

    kind = here.type
    if pt.is_list(kind) or pt.is_large_list(kind):
        a, b = here.combine_chunks(), archived.combine_chunks()
        if not (a.is_null().equals(b.is_null()) and pa.compute.list_value_length(a).equals(
                pa.compute.list_value_length(b))):
            out.problem = out.problem or f"column {name!r}: other list lengths"
            return
        here, archived, kind = a.flatten(), b.flatten(), kind.value_type
    if not pt.is_floating(kind):
        if not here.equals(archived):
            out.problem = out.problem or f"column {name!r}: other values (compared exactly)"
        return
    if not here.is_null().equals(archived.is_null()):
        out.problem = out.problem or f"column {name!r}: other missing values"
        return
    close(name, here.to_numpy(zero_copy_only=False), archived.to_numpy(zero_copy_only=False),
          rule["rtol"], rule["atol"], out)


def compare_parquet(here: bytes, archived: bytes, rule: dict) -> Numbers:
    """Two Parquet files' tables: the same column names, types, row count and schema
    metadata, equal non-float values, float values within ``rule``'s tolerance."""
    from vivnes.io.parquet import decoded

    a, b = decoded(here), decoded(archived)
    out = Numbers()
    if a.schema.names != b.schema.names:
        return Numbers(f"other columns: {a.schema.names} here, {b.schema.names} in the archive")
    if a.num_rows != b.num_rows:
        return Numbers(f"{a.num_rows} rows here, {b.num_rows} in the archive")
    for name in a.schema.names:
        if a.schema.field(name).type != b.schema.field(name).type:
            out.problem = out.problem or (f"column {name!r}: type {a.schema.field(name).type} here, "
                                          f"{b.schema.field(name).type} in the archive")
        else:
            _column(name, a.column(name), b.column(name), rule, out)
    _schema_metadata(a, b, rule, out)
    return out


# --- CSV --------------------------------------------------------------------------------

_INTEGER = re.compile(r"^[+-]?\d+$")


def _digits(text: str) -> int:
    """The significant digits a number is printed with (``1.23457e-05``: 6)."""
    mantissa = re.split(r"[eE]", text.strip().lstrip("+-"))[0].replace(".", "")
    return max(len(mantissa.lstrip("0").rstrip("0")), 1)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return "_" not in text


def _numbers(texts) -> list[str] | None:
    """The non-empty texts of a CSV column, if every one reads as a number (``nan`` and
    ``inf`` included), else None."""
    kept = [t.strip() for t in texts if t.strip()]
    return kept if all(_is_number(t) for t in kept) else None


def _csv_column(name: str, here, archived, rule: dict, out: Numbers) -> None:
    """One CSV column (as text): floats to the tolerance (one unit in the last printed digit
    for a column printed with at most ``csv_digits``), integers and text exactly."""
    texts = _numbers([*here, *archived])
    finite = [t for t in texts or [] if math.isfinite(float(t))]
    if not finite or all(_INTEGER.match(t) for t in finite):
        if not here.equals(archived):
            out.problem = out.problem or f"column {name!r}: other values (compared exactly)"
        return
    rtol = rule["rtol"]
    if max(_digits(t) for t in finite) <= rule.get("csv_digits", 0):
        rtol = max(rtol, rule.get("csv_printed_rtol", rtol))
        out.loosened.append(name)
    a, b = ([float(t) if t.strip() else math.nan for t in c] for c in (here, archived))
    close(name, a, b, rtol, rule["atol"], out)


def compare_csv(here: bytes, archived: bytes, rule: dict) -> Numbers:
    """Two CSV files' tables: the same header and row count, non-numeric and integer values
    equal as text, floats within ``rule``'s tolerance."""
    import pandas as pd

    def table(data):
        return pd.read_csv(io.BytesIO(data), dtype=str, keep_default_na=False)

    a, b = table(here), table(archived)
    if list(a.columns) != list(b.columns):
        return Numbers(f"other columns: {list(a.columns)} here, {list(b.columns)} in the archive")
    if len(a) != len(b):
        return Numbers(f"{len(a)} rows here, {len(b)} in the archive")
    out = Numbers()
    for name in a.columns:
        _csv_column(str(name), a[name], b[name], rule, out)
    return out


def checked_bytes(path) -> bytes:
    """The bytes of the table ``path`` here, once they match the digest vivnes wrote with them
    (:func:`vivnes.io.verified_bytes`, :func:`vivnes.io.verified_csv_bytes`): a corrupted
    digit must not pass as a number within tolerance.  Raises
    :class:`vivnes.io.CorruptFileError`."""
    from vivnes.io import verified_bytes, verified_csv_bytes

    return verified_bytes(path) if str(path).endswith(".parquet") else verified_csv_bytes(path)


def compare_tables(path: str, here: bytes, archived: bytes, rule: dict) -> Numbers:
    """The numbers of the table ``path`` (``.parquet`` or ``.csv``) here and in the archive;
    a table that cannot be read is a problem, not an error."""
    compare = compare_parquet if path.endswith(".parquet") else compare_csv if path.endswith(".csv") else None
    if compare is None:
        return Numbers("not a table (.parquet or .csv): compared by bytes only")
    try:
        return compare(here, archived, rule)
    except Exception as exc:  # any reader's failure: an unreadable table differs
        return Numbers(f"cannot be read as a table ({type(exc).__name__}: {str(exc)[:120]})")
