"""A refused configuration says where each refused value came from.

Snakemake's ``--config KEY=VALUE`` reads a nested value as text: ``--config 'physics={m:
0.05}'`` sets ``physics.m`` to the string ``'0.05'``, which the schema refuses.  Without
this module the refusal blamed ``config.yaml``, which holds no such value.
:func:`refusal_text` names ``--config`` for every problem at a key it set, and shows the
form that works: the same keys in a YAML file given with ``--configfile``.
"""
from __future__ import annotations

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
    """What YAML reads ``value`` as when it is written in a file (a number for '0.05')."""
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


def _set_by(path: str, keys: dict[str, object]) -> str | None:
    """The ``--config`` key that set ``path`` (itself or a section above it), or None."""
    for k in keys:
        if path == k or path.startswith((k + ".", k + "[")):
            return k
    return None


def refusal_text(problems: list[str], overrides: dict | None, configfile: str = "config/config.yaml") -> str:
    """The refusal of a configuration: ``invalid config/config.yaml:`` and one indented line per
    problem, as before, unless ``--config`` (``overrides``) set a refused key: then the header
    names ``--config`` and each such line says so and gives the ``--configfile`` form."""
    keys = flat_keys(overrides or {})
    lines, from_cli = [], []
    for p in problems:
        m = _PATH.match(p)
        k = _set_by(m.group(0), keys) if m else None
        if k is None:
            lines.append(p)
            continue
        from_cli.append(k)
        value = keys[k]
        form = yaml.safe_dump(_nested(k, _typed(value)), default_flow_style=True).strip()
        lines.append(f"{p} (this value came from --config {k.split('.')[0]}=..., which Snakemake reads "
                     f"as {value!r}; put it in a file, e.g. override.yaml holding `{form}`, and pass "
                     f"--configfile override.yaml)")
    header = f"invalid {configfile} with --config:" if from_cli else f"invalid {configfile}:"
    return header + "\n  " + "\n  ".join(lines)
