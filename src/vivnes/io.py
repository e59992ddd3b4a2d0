"""Writing and reading vivnes' files: atomic writes (a file appears complete or not at
all), Parquet tables that carry a digest of their content and are checked on every read,
and the Markdown, CSV and text writers.  A CSV file has its SHA-256 beside it
(:func:`csv_digest_path`), written by :func:`write_csv` and checked by :func:`read_csv`
and :func:`corrupt_csv_files` (a table saved again by a spreadsheet fails it).

Every Parquet file :func:`write_parquet` writes carries, in its footer's key-value
metadata under :data:`DIGEST_KEY`, the SHA-256 of the whole file's bytes (computed with
the digest's own 64 bytes read as ``0``); :func:`read_parquet` and :func:`read_metadata`
recompute it before decoding anything and raise :class:`CorruptFileError`, one line
naming the file, on a mismatch, a missing digest or a file cut short.  Parquet's page
checksums alone miss most corruptions (a flipped byte in a page decodes as another
number).
"""
from __future__ import annotations

import contextlib
import hashlib
import io
import json
import os
import re
import secrets
import socket
import time
from pathlib import Path
from typing import Iterator

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .logs import JobError


def _host() -> str:
    return re.sub(r"[^A-Za-z0-9-]", "-", socket.gethostname()) or "host"


#: A temporary file of :func:`atomic_path`: ``.NAME.HOST.PID.RANDOM.tmp``.
_TEMP = re.compile(r"^\.(?P<name>.+)\.(?P<host>[A-Za-z0-9-]+)\.(?P<pid>[0-9]+)\.[0-9a-f]{8}\.tmp$")
#: A temporary name that records no writer, ``.NAME.RANDOM.tmp`` (as older vivnes wrote
#: them): whether its writer still runs cannot be told, so only its age decides.
_LEGACY_TEMP = re.compile(r"^\..+\.[A-Za-z0-9_]{8}\.tmp$")


def _temp_name(path: Path) -> str:
    """``.NAME.HOST.PID.RANDOM.tmp``, NAME cut short so that the whole fits the
    directory's limit on a file name (a valid 255-byte name has its temporary file)."""
    tail = f".{_host()}.{os.getpid()}.{secrets.token_hex(4)}.tmp"
    try:
        limit = os.pathconf(path.parent, "PC_NAME_MAX")
    except (OSError, ValueError):
        limit = 255
    name = path.name
    while len(os.fsencode(f".{name}{tail}")) > limit and len(name) > 1:
        name = name[:-1]
    return f".{name}{tail}"


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it onto ``path``.

    On any error the temporary file is removed and ``path`` is left untouched.
    The file is created like any ordinary write (mode 0666 less the umask), and
    its name records the writer (host and process id), so that a temporary file
    left by a killed writer can be told from one being written
    (:func:`remove_stale_temps`).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.parent / _temp_name(path)
    os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's live process
        return True
    return True


def remove_stale_temps(root: str | os.PathLike, legacy_age_s: float = 3600.0) -> list[Path]:
    """Remove the temporary files of :func:`atomic_path` under ``root`` whose writer
    is gone: written on this host by a process that no longer runs (a SIGKILL
    leaves them behind).  Temporary files of live writers and of other hosts (a
    cluster's nodes) are left alone; files named without their writer
    (``.NAME.RANDOM.tmp``) are removed once older than ``legacy_age_s``.  Returns
    the removed paths."""
    root = Path(root)
    if not root.is_dir():
        return []
    host, now, removed = _host(), time.time(), []
    for p in root.rglob(".*.tmp"):
        m = _TEMP.match(p.name)
        try:
            if m:
                stale = m["host"] == host and not _alive(int(m["pid"]))
            else:
                stale = bool(_LEGACY_TEMP.match(p.name)) and now - p.lstat().st_mtime > legacy_age_s
            if stale and p.is_file() and not p.is_symlink():
                p.unlink()
                removed.append(p)
        except FileNotFoundError:
            pass
    return removed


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
    """One line for every Parquet file under ``root`` (temporary files aside) that fails
    :func:`check_parquet` (with ``undigested_ok``), in path order."""
    root = Path(root)
    if not root.is_dir():
        return []
    found = (check_parquet(p, undigested_ok) for p in sorted(root.rglob("*.parquet"))
             if not p.name.startswith("."))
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


def read_parquet(path: str | os.PathLike, columns: list[str] | None = None) -> pd.DataFrame:
    """The table of the Parquet file ``path`` (only ``columns`` if given), once its bytes
    match their digest (:func:`verified_bytes`) and it was written under this name."""
    data = verified_bytes(path)
    _check_path(path, pq.read_schema(pa.BufferReader(data)).metadata)
    return pd.read_parquet(io.BytesIO(data), columns=columns)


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


def csv_digest_path(path: str | os.PathLike) -> Path:
    """Where the SHA-256 of the CSV file ``path`` is kept: ``.NAME.sha256`` beside it (a CSV
    has no footer of its own; a copy saved by a spreadsheet then fails its digest)."""
    path = Path(path)
    return path.parent / f".{path.name}.sha256"


def write_csv(df: pd.DataFrame, path: str | os.PathLike, float_format: str | None = "%.6g") -> None:
    """Write ``df`` to CSV atomically (no index; floats to 6 significant digits by default),
    and its digest beside it (:func:`csv_digest_path`), which :func:`read_csv` checks."""
    with atomic_path(path) as tmp:
        df.to_csv(tmp, index=False, float_format=float_format)
        digest = hashlib.sha256(tmp.read_bytes()).hexdigest()
        with atomic_path(csv_digest_path(path)) as side:
            side.write_text(digest + "\n")


def verified_csv_bytes(path: str | os.PathLike) -> bytes:
    """The bytes of the CSV file ``path``, once they match the digest beside it; raises
    :class:`CorruptFileError` (or :class:`UndigestedFileError` with no digest), naming it."""
    with open(path, "rb") as f:
        data = f.read()
    try:
        digest = csv_digest_path(path).read_text().strip()
    except FileNotFoundError:
        raise UndigestedFileError(path, f"has no vivnes digest beside it ({csv_digest_path(path).name}; "
                                        "vivnes did not write it)") from None
    if hashlib.sha256(data).hexdigest() != digest:
        raise CorruptFileError(path, "content does not match its digest (edited, or saved by another "
                                     "program, after vivnes wrote it)")
    return data


def read_csv(path: str | os.PathLike, **kwargs) -> pd.DataFrame:
    """The table of the CSV file ``path`` (``pandas.read_csv``'s ``kwargs``), once its bytes
    match their digest (:func:`verified_csv_bytes`)."""
    return pd.read_csv(io.BytesIO(verified_csv_bytes(path)), **kwargs)


def corrupt_csv_files(root: str | os.PathLike, undigested_ok: bool = False) -> list[str]:
    """One line for every CSV file under ``root`` that fails its digest (with
    ``undigested_ok``, one without a digest passes: an older vivnes wrote it, and its writer,
    changed since, rewrites it before any job reads it), in path order."""
    root = Path(root)
    if not root.is_dir():
        return []
    out = []
    for p in sorted(root.rglob("*.csv")):
        if p.name.startswith("."):
            continue
        try:
            verified_csv_bytes(p)
        except UndigestedFileError as exc:
            if not undigested_ok:
                out.append(str(exc))
        except CorruptFileError as exc:
            out.append(str(exc))
        except OSError as exc:
            out.append(f"{p}: cannot be read ({exc.strerror or exc})")
    return out


def write_text(text: str, path: str | os.PathLike) -> None:
    """Write ``text`` (a Markdown report, say) atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
