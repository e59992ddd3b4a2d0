"""One canonical form of a configuration, so that equal settings look equal.

Snakemake reruns a job when the text (``repr``) of one of its params changes, so
``tau_end: 60`` and ``tau_end: 60.0``, or ``physics`` with its keys in another
order, would rerun jobs whose results cannot change.  :func:`canonical` gives
every number the schema types ``number`` as a float, every mapping the key order
of the schema's ``properties`` (keys it does not list follow, in their own
order), and drops the ``pso.per_criterion`` settings equal to the common ones
(the defaults they override).  Knows nothing of Snakemake.
"""
from __future__ import annotations

import re

_KINDS = {"null": type(None), "boolean": bool, "object": dict, "array": list, "string": str}


def _resolve(node: dict, root: dict) -> dict:
    """``node`` with its ``$ref`` (``#/$defs/name``) followed."""
    while isinstance(node, dict) and "$ref" in node:
        node = root["$defs"][node["$ref"].rsplit("/", 1)[-1]]
    return node if isinstance(node, dict) else {}


def _accepts_kind(node: dict, value) -> bool:
    kinds = node.get("type")
    if kinds is None:
        return True
    kinds = [kinds] if isinstance(kinds, str) else kinds
    if isinstance(value, bool):
        return "boolean" in kinds
    if isinstance(value, (int, float)):
        return "number" in kinds or ("integer" in kinds and isinstance(value, int))
    return any(isinstance(value, _KINDS.get(k, ())) for k in kinds)


def _branch(node: dict, value, root: dict) -> dict:
    """The alternative of a ``oneOf`` / ``anyOf`` that fits ``value``'s kind (else ``node``)."""
    for key in ("oneOf", "anyOf"):
        for alt in node.get(key, ()):
            alt = _resolve(alt, root)
            if _accepts_kind(alt, value):
                return alt
    return node


def _child(node: dict, key: str) -> dict:
    """The schema of the entry ``key`` of a mapping of schema ``node``."""
    if key in node.get("properties", {}):
        return node["properties"][key]
    for pattern, sub in node.get("patternProperties", {}).items():
        if re.search(pattern, key):
            return sub
    extra = node.get("additionalProperties")
    return extra if isinstance(extra, dict) else {}


def typed(value, node: dict, root: dict):
    """``value`` with the numbers ``node`` types ``number`` as floats and its mappings
    in the schema's key order, recursively (a new object; ``value`` is left alone)."""
    node = _branch(_resolve(node, root), value, root)
    if isinstance(value, dict):
        order = [k for k in node.get("properties", {}) if k in value]
        order += [k for k in value if k not in order]
        return {k: typed(value[k], _child(node, k), root) for k in order}
    if isinstance(value, list):
        items = node.get("items")
        return [typed(v, items if isinstance(items, dict) else {}, root) for v in value]
    kinds = node.get("type")
    if isinstance(value, int) and not isinstance(value, bool) and kinds == "number":
        return float(value)
    return value


def fold_defaults(config: dict) -> dict:
    """``config`` without the ``pso.per_criterion`` settings equal to the common ``pso``
    ones (and without the criteria left with none), and without ``run.dt_override: false``
    (the default)."""
    run = config.get("run")
    if isinstance(run, dict) and run.get("dt_override", None) is False:
        config = {**config, "run": {k: v for k, v in run.items() if k != "dt_override"}}
    pso = config.get("pso")
    if not isinstance(pso, dict) or not isinstance(pso.get("per_criterion"), dict):
        return config
    per = {}
    for criterion, override in pso["per_criterion"].items():
        kept = {k: v for k, v in (override or {}).items() if not (k in pso and pso[k] == v)}
        if kept:
            per[criterion] = kept
    return {**config, "pso": {**pso, "per_criterion": per}}


def canonical(config: dict, schema: dict) -> dict:
    """The canonical form of ``config`` (valid against ``schema``, a JSON schema as a
    dict): :func:`typed`, then :func:`fold_defaults`."""
    return fold_defaults(typed(config, schema, schema))
