"""The review pages (claims, accuracy, Lyapunov, robustness) as HTML for the Snakemake report.

Snakemake's report shows HTML, images and PDF in the page but offers a Markdown file only as
a download, so each review's Markdown is also written as a small self-contained HTML page.
The converter knows only what the reviews use: ``#`` headings, paragraphs, ``- `` lists,
pipe tables (a header row, a ``|---|`` row, body rows; ``\\|`` is a pipe inside a cell),
inline ``code`` and ``**bold**``.  Everything else is escaped text.
"""
from __future__ import annotations

import html
import re

from vivnes.io import write_text

_HEADING = re.compile(r"^(#{1,6}) (.*)$")
_RULE_ROW = re.compile(r"^\|(\s*:?-+:?\s*\|)+$")
_CODE = re.compile(r"`([^`]+)`")
_BOLD = re.compile(r"\*\*(.+?)\*\*")
_PIPE = re.compile(r"(?<!\\)\|")

STYLE = ("body{font-family:sans-serif;max-width:75em;margin:1em auto;padding:0 1em;line-height:1.4}"
         "table{border-collapse:collapse;font-size:0.9em}td,th{border:1px solid #bbb;padding:2px 6px;"
         "vertical-align:top}th{background:#eee}code{background:#f4f4f4}")


def inline(text: str) -> str:
    """One line's text as HTML: escaped, with ``code`` and **bold** (no markup inside code)."""
    parts = _CODE.split(text)  # even indices: text, odd: code
    return "".join(f"<code>{html.escape(p)}</code>" if i % 2 else _BOLD.sub(r"<b>\1</b>", html.escape(p))
                   for i, p in enumerate(parts))


def _cells(row: str) -> list[str]:
    """A table row's cells: split at the pipes that are not escaped (``\\|`` is a pipe in a cell)."""
    inner = row.strip().removeprefix("|").removesuffix("|")
    return [c.strip().replace("\\|", "|") for c in _PIPE.split(inner)]


def _table(rows: list[str]) -> str:
    head, body = rows[0], [r for r in rows[1:] if not _RULE_ROW.match(r.strip())]
    out = ["<table>", "<tr>" + "".join(f"<th>{inline(c)}</th>" for c in _cells(head)) + "</tr>"]
    out += ["<tr>" + "".join(f"<td>{inline(c)}</td>" for c in _cells(r)) + "</tr>" for r in body]
    return "\n".join(out + ["</table>"])


def _blocks(lines: list[str]):
    """The text's blocks: runs of lines separated by blank lines, a heading on its own."""
    block: list[str] = []
    for line in lines:
        if not line.strip() or _HEADING.match(line):
            if block:
                yield block
            block = [line] if line.strip() else []
            if block:
                yield block
                block = []
        else:
            block.append(line)
    if block:
        yield block


def _block_html(block: list[str]) -> str:
    if m := _HEADING.match(block[0]):
        n = len(m.group(1))
        return f"<h{n}>{inline(m.group(2))}</h{n}>"
    if block[0].startswith("|"):
        return _table(block)
    if all(line.startswith("- ") for line in block):
        return "<ul>\n" + "\n".join(f"<li>{inline(line[2:])}</li>" for line in block) + "\n</ul>"
    return "<p>" + inline(" ".join(line.strip() for line in block)) + "</p>"


def markdown_html(text: str) -> str:
    """A whole HTML page of the Markdown ``text``; its title is the first heading's text."""
    lines = text.splitlines()
    title = next((m.group(2) for line in lines if (m := _HEADING.match(line))), "vivnes")
    body = "\n".join(_block_html(b) for b in _blocks(lines))
    return (f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
            f"<title>{html.escape(title)}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n"
            f"{body}\n</body>\n</html>\n")


def write_markdown(text: str, path_to_md: str, path_to_html: str) -> None:
    """Write the Markdown ``text`` to ``path_to_md`` and its HTML page to ``path_to_html``."""
    write_text(text, path_to_md)
    write_text(markdown_html(text), path_to_html)
