"""Atomic writes: an output file appears complete or not at all."""
from __future__ import annotations

import contextlib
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


def _host() -> str:
    return re.sub(r"[^A-Za-z0-9-]", "-", socket.gethostname()) or "host"


#: A temporary file of :func:`atomic_path`: ``.NAME.HOST.PID.RANDOM.tmp``.
_TEMP = re.compile(r"^\.(?P<name>.+)\.(?P<host>[A-Za-z0-9-]+)\.(?P<pid>[0-9]+)\.[0-9a-f]{8}\.tmp$")
#: A temporary name that records no writer, ``.NAME.RANDOM.tmp`` (as older vivnes wrote
#: them): whether its writer still runs cannot be told, so only its age decides.
_LEGACY_TEMP = re.compile(r"^\..+\.[A-Za-z0-9_]{8}\.tmp$")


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
    tmp = path.parent / f".{path.name}.{_host()}.{os.getpid()}.{secrets.token_hex(4)}.tmp"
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


def write_parquet(df: pd.DataFrame, path: str | os.PathLike, metadata: dict | None = None) -> None:
    """Write ``df`` to Parquet atomically; ``metadata`` (JSON-able) goes into the
    schema metadata under the key ``vivnes``.  Bytes are deterministic."""
    table = pa.Table.from_pandas(df, preserve_index=False)
    if metadata is not None:
        meta = dict(table.schema.metadata or {})
        meta[b"vivnes"] = json.dumps(metadata, sort_keys=True).encode()
        table = table.replace_schema_metadata(meta)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)


def read_metadata(path: str | os.PathLike) -> dict:
    """The ``vivnes`` metadata written by :func:`write_parquet` (empty if none)."""
    meta = pq.read_schema(path).metadata or {}
    raw = meta.get(b"vivnes")
    return json.loads(raw) if raw else {}


def markdown_table(df: pd.DataFrame, floatfmt: str = ".4g") -> str:
    """``df`` as a GitHub Markdown table (floats formatted with ``floatfmt``)."""
    def cell(v):
        if isinstance(v, float):
            return format(v, floatfmt)
        return str(v)

    head = "| " + " | ".join(map(str, df.columns)) + " |"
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
