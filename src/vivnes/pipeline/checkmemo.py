"""The checks of a whole configuration, run once per configuration, schema and library.

:func:`whole_config_problems` runs, in order, every check of :mod:`vivnes.config.checks` that
reads only the configuration (its main part and every variant).  They are a pure
function of the configuration, the schema's text, the library's source and the versions
of the packages they call (:func:`_checkers`).
:func:`remembered_config_problems` therefore keeps the digest of the last configuration
that passed them, in a file, and does not run them again while the digest is the same.
A failing configuration is never remembered: its problems are found again on every run.
The checks of anything else (the raw YAML files, the command line's targets, the result
files) are not remembered here.

A no-op rerun spent about a twelfth of its time in these checks (docs/performance.md).
Knows nothing of Snakemake.
"""
from __future__ import annotations

import contextlib
import hashlib

from vivnes.io.sources import sources_digest


def whole_config_problems(config: dict, schema_path: str) -> list[str]:
    """The problems of ``config`` and of its variants, each naming its key path; a later
    check runs only if the earlier ones found nothing: :func:`~vivnes.config.checks.precheck_problems`
    (what the schema would let through or cannot say), the schema, then
    :func:`~vivnes.config.checks.config_problems` and :func:`~vivnes.config.checks.variant_problems`."""
    from vivnes.config.checks import config_problems, precheck_problems, schema_problems, variant_problems

    problems = precheck_problems(config)
    if not problems:
        problems = schema_problems(config, schema_path)
    if not problems:
        problems = config_problems(config) + variant_problems(config, schema_path)
    return problems


def _checkers() -> str:
    """The versions of the packages the checks call: jsonschema, PyYAML and numpy."""
    from importlib.metadata import version

    import numpy
    import yaml

    return f"jsonschema {version('jsonschema')}, PyYAML {yaml.__version__}, numpy {numpy.__version__}"


def config_digest(config: dict, schema_path: str) -> str:
    """SHA-256 of the configuration (its ``repr``: keys in their given order, types kept,
    1, 1.0 and "1" differ; floats exact), of the schema file's bytes, of the library's
    sources and of :func:`_checkers`."""
    h = hashlib.sha256(repr(config).encode())
    with open(schema_path, "rb") as f:
        h.update(b"\0" + f.read())
    h.update(b"\0" + sources_digest().encode() + b"\0" + _checkers().encode())
    return h.hexdigest()


def remembered_config_problems(config: dict, schema_path: str, memo: str) -> list[str]:
    """:func:`whole_config_problems`, or none without running them if ``config`` is the
    last configuration that passed them with this schema, library and packages (the digest
    in the file ``memo``).  When they pass, ``memo`` is rewritten (atomically); a memo that
    cannot be read counts as none, one that cannot be written is left as it was."""
    digest = config_digest(config, schema_path)
    try:
        with open(memo, "rb") as f:
            if f.read().strip() == digest.encode():
                return []
    except OSError:
        pass
    problems = whole_config_problems(config, schema_path)
    if not problems:
        from vivnes.io import atomic_path  # a reader sees the old memo or the new one

        with contextlib.suppress(OSError), atomic_path(memo) as tmp:
            tmp.write_text(digest + "\n")
    return problems
