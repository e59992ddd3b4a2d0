"""Parquet tables that carry a digest of their content, checked on every read.

Every Parquet file :func:`write_parquet` writes carries, in its footer's key-value
metadata under :data:`DIGEST_KEY`, the SHA-256 of the whole file's bytes (computed with
the digest's own 64 bytes read as ``0``); :func:`read_parquet` and :func:`read_metadata`
recompute it before decoding anything and raise :class:`CorruptFileError`, one line
naming the file, on a mismatch, a missing digest or a file cut short.  Parquet's page
checksums alone miss most corruptions (a flipped byte in a page decodes as another
number).
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from vivnes.io.atomic import atomic_path
from vivnes.io.logs import JobError


#: The footer key of a Parquet file's digest (hex SHA-256 of the file, this value read as zeros).
DIGEST_KEY = "vivnes.sha256"
_ZEROS = b"0" * 64
#: The digest's key-value pair as Parquet's footer (Thrift compact protocol) stores it:
#: field 1, the key (length 13), field 2, the value (length 64).
_DIGEST_FIELD = b"\x18\x0d" + DIGEST_KEY.encode() + b"\x18\x40"
_MAGIC = b"PAR1"


class CorruptFileError(JobError, ValueError):
    """A Parquet (or CSV) file whose bytes do not match the digest it carries, or that has none."""

    def __init__(self, path: str | os.PathLike, reason: str):
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{path}: {reason}")


class UndigestedFileError(CorruptFileError):
    """A Parquet file without a vivnes digest: its footer is damaged, or an older vivnes
    wrote it."""


def _digest_offset(data: bytes) -> int | None:
    """Where in ``data`` (a whole Parquet file) the digest's 64 bytes start; None if the
    file has no complete footer or no digest in it."""
    if len(data) < 12 or data[:4] != _MAGIC or data[-4:] != _MAGIC:
        return None
    footer_len = int.from_bytes(data[-8:-4], "little")
    start = len(data) - 8 - footer_len
    if not 4 <= start:
        return None
    at = data.rfind(_DIGEST_FIELD, start, len(data) - 8)
    if at < 0:
        return None
    at += len(_DIGEST_FIELD)
    return at if at + 64 <= len(data) - 8 else None


def _file_digest(data: bytes, at: int) -> str:
    h = hashlib.sha256()
    h.update(memoryview(data)[:at])
    h.update(_ZEROS)
    h.update(memoryview(data)[at + 64:])
    return h.hexdigest()


def verified_bytes(path: str | os.PathLike) -> bytes:
    """The bytes of the Parquet file ``path``, once they match the digest they carry.

    Raises :class:`CorruptFileError` (naming ``path``) if the file is cut short, has no
    digest, or its content does not match it; OSError if it cannot be read."""
    with open(path, "rb") as f:
        data = f.read()
    at = _digest_offset(data)
    if at is None:
        if len(data) < 12 or data[:4] != _MAGIC or data[-4:] != _MAGIC:
            raise CorruptFileError(path, "not a complete Parquet file (cut short or overwritten)")
        raise UndigestedFileError(path, "carries no vivnes digest (its footer is damaged, "
                                        "or vivnes did not write it)")
    if _file_digest(data, at) != data[at:at + 64].decode("ascii", "replace"):
        raise CorruptFileError(path, "content does not match its digest (the file is corrupt)")
    return data


def check_parquet(path: str | os.PathLike, undigested_ok: bool = False) -> str | None:
    """None if the Parquet file ``path`` matches its digest and was written under this name
    (:data:`PATH_KEY`), else one line naming it.

    With ``undigested_ok``, a file with an intact Parquet footer but no digest (written
    by an older vivnes) passes too: the workflow's check at start uses it, because each
    such file's writer has changed since (it now writes digests), so the workflow
    rewrites the file before any job reads it; a read still refuses it."""
    try:
        _check_path(path, pq.read_schema(pa.BufferReader(verified_bytes(path))).metadata)
    except UndigestedFileError as exc:
        if not undigested_ok:
            return str(exc)
        try:
            pq.read_metadata(path)
        except Exception:  # any failure to parse the footer: damaged
            return str(exc)
    except CorruptFileError as exc:
        return str(exc)
    except OSError as exc:
        return f"{path}: cannot be read ({exc.strerror or exc})"
    return None


def corrupt_parquet_files(root: str | os.PathLike, undigested_ok: bool = False) -> list[str]:
    """One line for every Parquet file under ``root`` (temporary files and hidden folders
    aside: ``results/.previous/`` keeps replaced outputs under their own paths) that fails
    :func:`check_parquet` (with ``undigested_ok``), in path order."""
    root = Path(root)
    if not root.is_dir():
        return []
    found = (check_parquet(p, undigested_ok) for p in sorted(root.rglob("*.parquet"))
             if not any(part.startswith(".") for part in p.relative_to(root).parts))
    return [line for line in found if line]


#: The schema-metadata key of the path a result file was written as (from its ``results``).
PATH_KEY = b"vivnes_path"


def results_path(path: str | os.PathLike) -> str | None:
    """``path`` from its last ``results`` directory on (``results/data/regimes/fig02.parquet``,
    whatever the working directory), or None outside one."""
    parts = Path(os.path.abspath(path)).parts
    hits = [i for i, p in enumerate(parts[:-1]) if p == "results"]
    return "/".join(parts[hits[-1]:]) if hits else None


def _check_path(path: str | os.PathLike, schema_meta: dict | None) -> None:
    """Refuse a result file read under another name than it was written as (swapped)."""
    written = (schema_meta or {}).get(PATH_KEY)
    here = results_path(path)
    if written is not None and here is not None and written.decode() != here:
        raise CorruptFileError(path, f"was written as {written.decode()} (two result files swapped, or "
                                     "one renamed)")


def write_parquet(df: pd.DataFrame, path: str | os.PathLike, metadata: dict | None = None) -> None:
    """Write ``df`` to Parquet atomically; ``metadata`` (JSON-able) goes into the
    schema metadata under the key ``vivnes``, the path under ``results`` it is written as
    under :data:`PATH_KEY` (a read under another name is refused), and the file's digest
    into the footer under :data:`DIGEST_KEY`.  Bytes are deterministic."""
    table = pa.Table.from_pandas(df, preserve_index=False)
    named = results_path(path)
    if metadata is not None or named is not None:
        meta = dict(table.schema.metadata or {})
        if metadata is not None:
            meta[b"vivnes"] = json.dumps(metadata, sort_keys=True).encode()
        if named is not None:
            meta[PATH_KEY] = named.encode()
        table = table.replace_schema_metadata(meta)
    sink = pa.BufferOutputStream()
    with pq.ParquetWriter(sink, table.schema) as writer:
        writer.write_table(table)
        writer.add_key_value_metadata({DIGEST_KEY: _ZEROS.decode()})
    data = bytearray(sink.getvalue().to_pybytes())
    at = _digest_offset(bytes(data))
    data[at:at + 64] = _file_digest(bytes(data), at).encode()
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)


def decoded(data: bytes, columns: list[str] | None = None) -> pa.Table:
    """The table of a whole Parquet file's bytes (only ``columns`` if given), decoded in
    the calling thread.  No thread of Arrow's pools starts: ``pyarrow.parquet.read_table``
    (and so ``pandas.read_parquet``) scans through them even with ``use_threads=False``, and
    a process whose pool threads are still joinable as its interpreter exits can abort
    there (``terminate called without an active exception``, SIGABRT) after finishing its
    work, apache/arrow#34314: seen once in a tiny build's job, which Snakemake then failed
    and whose outputs it deleted."""
    return pq.ParquetFile(pa.BufferReader(data), pre_buffer=False).read(
        columns=columns, use_threads=False, use_pandas_metadata=True)


def read_parquet(path: str | os.PathLike, columns: list[str] | None = None) -> pd.DataFrame:
    """The table of the Parquet file ``path`` (only ``columns`` if given), once its bytes
    match their digest (:func:`verified_bytes`) and it was written under this name; the
    frame ``pandas.read_parquet`` gives, decoded without Arrow's threads (:func:`decoded`)."""
    data = verified_bytes(path)
    _check_path(path, pq.read_schema(pa.BufferReader(data)).metadata)
    return decoded(data, columns).to_pandas(use_threads=False)


def read_curves(paths, *by: str) -> dict:
    """The tables of the Parquet files ``paths`` (one curve each, :func:`read_parquet`),
    keyed by their first row's value of the column ``by`` (a tuple of them for several
    columns), in the order of ``paths``."""
    curves = {}
    for path in paths:
        d = read_parquet(path)
        key = tuple(d[c].iloc[0] for c in by)
        curves[key if len(by) > 1 else key[0]] = d
    return curves


def read_metadata(path: str | os.PathLike) -> dict:
    """The ``vivnes`` metadata written by :func:`write_parquet` (empty if none), once the
    file's bytes match their digest."""
    meta = pq.read_schema(pa.BufferReader(verified_bytes(path))).metadata or {}
    _check_path(path, meta)
    raw = meta.get(b"vivnes")
    return json.loads(raw) if raw else {}
