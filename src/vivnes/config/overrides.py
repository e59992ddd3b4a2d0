"""A refused configuration says where each refused value came from.

Snakemake's ``--config KEY=VALUE`` reads a nested value as text: ``--config 'physics={m:
0.05}'`` sets ``physics.m`` to the string ``'0.05'``, which the schema refuses.  Without
this module the refusal blamed ``config.yaml``, which holds no such value.
:func:`refusal_text` names ``--config`` for every problem at a key it set, and shows the
form that works: the same keys in a YAML file given with ``--configfile``.
"""
from __future__ import annotations

import os
import re

import yaml

_PATH = re.compile(r"[A-Za-z_][\w.\[\]-]*")


def flat_keys(overrides: dict, prefix: str = "") -> dict[str, object]:
    """Every leaf of ``overrides`` as ``key.path -> value``."""
    out = {}
    for k, v in (overrides or {}).items():
        if isinstance(v, dict) and v:
            out.update(flat_keys(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _typed(value):
    """What YAML reads ``value`` as when it is written in a file (a number for '0.05'), in
    lists and mappings too (Snakemake reads ``[0.05]`` inside ``--config`` as ``['0.05']``)."""
    if isinstance(value, list):
        return [_typed(v) for v in value]
    if isinstance(value, dict):
        return {k: _typed(v) for k, v in value.items()}
    if not isinstance(value, str):
        return value
    try:
        return yaml.safe_load(value)
    except yaml.YAMLError:
        return value


def _nested(path: str, value) -> dict:
    out: dict = {}
    cur = out
    parts = path.split(".")
    for p in parts[:-1]:
        cur = cur.setdefault(p, {})
    cur[parts[-1]] = value
    return out


def configfile_values(paths) -> list[tuple[str, dict]]:
    """The ``--configfile`` files as (path relative to the working directory, their YAML), for
    :func:`refusal_text` (files the raw checks passed: YAML without templating)."""
    out = []
    for path in paths:
        rel = os.path.relpath(path)
        with open(path, encoding="utf-8") as f:
            out.append((str(path) if rel.startswith("..") else rel, yaml.safe_load(f) or {}))
    return out


def _set_by(path: str, keys: dict[str, object]) -> str | None:
    """The key of ``keys`` that set ``path`` (itself or a section above it), or None."""
    for k in keys:
        if path == k or path.startswith((k + ".", k + "[")):
            return k
    return None


def _sets_under(path: str, keys: dict[str, object]) -> bool:
    """Whether ``keys`` set ``path`` or a key inside it (an unknown key is refused at its
    section: ``run: Additional properties are not allowed``)."""
    return _set_by(path, keys) is not None or any(k.startswith((path + ".", path + "[")) for k in keys)


def refusal_text(problems: list[str], overrides: dict | None, configfile: str = "config/config.yaml",
                 files: list[tuple[str, dict]] = ()) -> str:
    """The refusal of a configuration: ``invalid config/config.yaml:`` and one indented line per
    problem, each refused key named by where it came from.

    ``overrides``: what Snakemake merged over the config file (Snakemake's
    ``overwrite_config``: every ``--configfile`` file, then ``--config``); ``files``: the
    ``--configfile`` files as (path, their YAML), in the order given.  A key is ``--config``'s
    unless the last file that sets it gives the same value: such a line names ``--config`` and
    gives the ``--configfile`` form that works; a key a file sets names that file."""
    keys = flat_keys(overrides or {})
    by_file = [(path, flat_keys(data if isinstance(data, dict) else {})) for path, data in files]
    lines, sources = [], []
    for p in problems:
        m = _PATH.match(p)
        path = m.group(0) if m else None
        k = _set_by(path, keys) if path else None
        setter, fk = next(((f, fk) for f, fk in reversed(by_file) if path and _sets_under(path, fk)),
                          (None, {}))
        # the file's, unless --config (merged after the files) gave the key another value
        if setter is not None and (k is None or (k in fk and fk[k] == keys[k])):
            sources.append(f"--configfile {setter}")
            lines.append(f"{p} (this value came from --configfile {setter})")
        elif k is not None:
            sources.append("--config")
            value = keys[k]
            form = yaml.safe_dump(_nested(k, _typed(value)), default_flow_style=True).strip()
            lines.append(f"{p} (this value came from --config {k.split('.')[0]}=..., which Snakemake "
                         f"reads as {value!r}; put it in a file, e.g. override.yaml holding `{form}`, "
                         f"and pass --configfile override.yaml)")
        else:
            lines.append(p)
    named = list(dict.fromkeys(sources))
    header = f"invalid {configfile}" + (" with " + " and ".join(named) if named else "") + ":"
    return header + "\n  " + "\n  ".join(lines)
