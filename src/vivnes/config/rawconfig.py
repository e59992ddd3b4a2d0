"""The configuration file before Snakemake reads it: its bytes and its YAML nodes.

Runs first, on ``config.yaml`` and every ``--configfile``: what loading would hide (a
duplicate key, of which YAML keeps the last) or what would make every later check hang
(aliases that expand to millions of values, a value that contains itself) is refused
here with the file's line, before any of it is loaded as data.
"""
from __future__ import annotations

import functools

import yaml

#: Most scalar values a config may expand to through YAML aliases (the real one has ~1,000).
MAX_EXPANDED_VALUES = 100_000


def yaml_structure_problem(text: str, path: str) -> str | None:
    """Problems of the YAML node graph that loading would hide or blow up: a duplicate
    mapping key (YAML keeps the last silently), a recursive alias, and aliases that expand
    to more than :data:`MAX_EXPANDED_VALUES` values (an "alias bomb" that makes every later
    check walk millions of values).  One message naming the line and key, or None."""
    root = yaml.compose(text, Loader=yaml.SafeLoader)
    if root is None:
        return None
    return _Nodes(path).problem(root, "")[1]


class _Nodes:
    """One walk over a composed YAML graph: each node's expanded value count, memoised
    (aliases share nodes, so the walk is linear in the file), and the nodes on the path
    from the root (a node met again on its own path is a recursive alias)."""

    def __init__(self, path: str):
        self.path, self.sizes, self.active = path, {}, set()

    def where(self, node) -> str:
        return f"{self.path}: line {node.start_mark.line + 1}"

    def children(self, node, key: str):
        """(key path, node) of each child, or a duplicate-key message."""
        if isinstance(node, yaml.SequenceNode):
            return [(f"{key}[{i}]", v) for i, v in enumerate(node.value)], None
        seen, items = {}, []
        for k, v in node.value:
            name = k.value if isinstance(k, yaml.ScalarNode) else "?"
            if name in seen and name != "<<":
                return [], (f"{self.where(k)}: duplicate key {name!r} (first at line {seen[name] + 1}); "
                            f"YAML would keep the last one silently")
            seen[name] = k.start_mark.line
            items.append((f"{key}.{name}" if key else str(name), v))
        return items, None

    def problem(self, node, key: str) -> tuple[int, str | None]:
        """(expanded value count below ``node``, the first problem or None)."""
        nid = id(node)
        if nid in self.sizes:
            return self.sizes[nid], None
        if nid in self.active:
            return 0, f"{self.where(node)}: {key}: recursive alias (a value that contains itself)"
        if isinstance(node, yaml.ScalarNode):
            return 1, None
        self.active.add(nid)
        items, problem = self.children(node, key)
        total = 0
        for k, v in items:
            if problem:
                break
            n, problem = self.problem(v, k)
            total += n
            if total > MAX_EXPANDED_VALUES:
                problem = (f"{self.where(v)}: {k}: expands through aliases to more than "
                           f"{MAX_EXPANDED_VALUES:,} values (an alias bomb?); the config is refused")
        self.active.discard(nid)
        self.sizes[nid] = total
        return total, problem


#: The marker of Snakemake's YTE templating: a config with it runs Python code when loaded.
YTE_MARKER = "__use_yte__"


def raw_config_problem(path: str) -> str | None:
    """What is wrong with the file ``path`` before it is parsed, as one message, or None
    (also None when the file does not exist: Snakemake says so itself).

    Refused: bytes that are not UTF-8 text, YTE templating (``__use_yte__``: the
    config is data, and a YTE config runs code as it is loaded, even under
    ``snakemake -n``), YAML syntax errors (with their line), and what
    :func:`yaml_structure_problem` finds in the YAML's nodes."""
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except FileNotFoundError:
        return None
    except OSError as exc:
        return f"{path}: cannot be read: {exc.strerror or exc}"
    return _raw_problem(path, raw)


@functools.lru_cache(maxsize=16)
def _raw_problem(path: str, raw: bytes) -> str | None:
    """:func:`raw_config_problem` of the bytes ``raw`` read from ``path``: found once per
    process and text, since the workflow checks the same files again for every variant it
    builds as a module."""
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        return (f"{path}: not a UTF-8 text file (byte 0x{raw[exc.start]:02x} at line {line}, "
                f"offset {exc.start}); the config must be YAML text")
    if "\x00" in text:
        return f"{path}: not a text file (it contains NUL bytes); the config must be YAML text"
    if YTE_MARKER in text:
        line = text[:text.index(YTE_MARKER)].count("\n") + 1
        return (f"{path}: line {line}: {YTE_MARKER} (YTE templating, which runs Python code while "
                f"the config is read) is refused: the vivnes config is plain data")
    try:
        return yaml_structure_problem(text, path)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "unknown line"
        what = "; ".join(str(x) for x in (getattr(exc, "context", None), getattr(exc, "problem", None)) if x)
        return f"{path}: YAML syntax error at {where}: {what or exc}"


def raw_configs_problems(paths) -> list[str]:
    """:func:`raw_config_problem` of several files (``--configfile`` ones, say)."""
    return [m for m in (raw_config_problem(str(p)) for p in paths) if m]
