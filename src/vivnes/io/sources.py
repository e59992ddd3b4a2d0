"""The digest of the library's own source files: what numba's cache of the kernels
(:mod:`vivnes.numerics.cache`) and the memo of the configuration checks
(:mod:`vivnes.pipeline.checkmemo`) were built from."""
from __future__ import annotations

import glob
import hashlib
import os

#: The directory of the vivnes package this process imported.
PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def sources_digest() -> str:
    """SHA-256 of the contents of every ``*.py`` file of the package (its subpackages'
    too), each with its path relative to the package, in path order."""
    h = hashlib.sha256()
    files = glob.glob(os.path.join(PACKAGE, "**", "*.py"), recursive=True)
    for rel in sorted(os.path.relpath(p, PACKAGE).replace(os.sep, "/") for p in files):
        h.update(rel.encode() + b"\0")
        with open(os.path.join(PACKAGE, rel), "rb") as f:
            h.update(f.read())
    return h.hexdigest()
