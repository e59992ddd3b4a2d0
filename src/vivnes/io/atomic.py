"""Atomic writes: a file appears complete or not at all, and the temporary files of
writers that were killed are reaped (never an output)."""
from __future__ import annotations

import contextlib
import os
import re
import secrets
import socket
import time
from pathlib import Path
from typing import Iterator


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
