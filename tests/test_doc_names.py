"""Every name of the library the project's texts give a reader exists where they say: each
dotted ``vivnes.…`` name in the README, docs/ (but the dated log), the article's sources, the
library's docstrings, the workflow and the tools names a module, or a module and one of its
top-level names; each file ``….py`` the README and docs/ name in backticks exists.  Read from
the sources (``ast``), nothing imported."""
import ast
import functools
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"
#: texts that record history, whose names were right when written
HISTORY = ("CHANGELOG.md", "performance-log.md")
#: dotted words that are not names of the library: the Parquet metadata key of a file's digest
NOT_NAMES = {"vivnes.sha256"}
DOTTED = re.compile(r"(?<![\w./-])vivnes(?:\.[A-Za-z_]\w*)+")
FILE = re.compile(r"`([\w./-]+\.py)`")


@functools.cache
def top_level_names(path: Path) -> set[str]:
    """The names a module defines, assigns, imports or lists in ``__all__`` at its top level,
    and those its ``__getattr__`` compares its argument with (a name looked up on first use)."""
    names = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            names.add(node.name)
            if node.name == "__getattr__":
                names |= {c.value for cmp in ast.walk(node) if isinstance(cmp, ast.Compare)
                          for c in ast.walk(cmp) if isinstance(c, ast.Constant) and isinstance(c.value, str)}
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            for target in node.targets if isinstance(node, ast.Assign) else [node.target]:
                names |= {n.id for n in ast.walk(target) if isinstance(n, ast.Name)}
                if getattr(target, "id", None) == "__all__" and isinstance(node.value, (ast.List, ast.Tuple)):
                    names |= {e.value for e in node.value.elts if isinstance(e, ast.Constant)}
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names |= {(a.asname or a.name).split(".")[0] for a in node.names}
    return names


def exists(dotted: str) -> bool:
    """Whether ``vivnes.a.b…`` is a package or module of src/, or a module's top-level name
    (what follows that name, a method or a field, is not checked)."""
    path = SRC
    parts = dotted.split(".")
    for i, part in enumerate(parts):
        if (path / part / "__init__.py").exists():
            path = path / part
        elif (path / f"{part}.py").exists():
            rest = parts[i + 1:]
            return not rest or rest[0] in top_level_names(path / f"{part}.py")
        else:
            return part in top_level_names(path / "__init__.py")
    return True


def texts() -> list[Path]:
    found = [ROOT / "README.md", ROOT / "config" / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    found += sorted((ROOT / "paper").rglob("*.tex")) + sorted((ROOT / "src" / "vivnes").rglob("*.py"))
    found += sorted((ROOT / "workflow").rglob("*.smk")) + sorted((ROOT / "workflow").rglob("*.py"))
    found += sorted((ROOT / "tools").rglob("*.py"))
    return [f for f in found if f.name not in HISTORY]


def test_the_check_finds_a_name_that_moved():
    assert exists("vivnes.analysis.absorber_verdicts.study_table") and exists("vivnes.model.equations")
    assert not exists("vivnes.study.absorbers.study_table") and not exists("vivnes.absorber_verdicts")


def test_every_library_name_a_text_gives_exists():
    missing = []
    for path in texts():
        text = path.read_text().replace("\\_", "_")  # TeX's \texttt{vivnes.a\_b}
        missing += [f"{path.relative_to(ROOT)}:{text[:m.start()].count(chr(10)) + 1}: {m.group(0)}"
                    for m in DOTTED.finditer(text) if m.group(0) not in NOT_NAMES and not exists(m.group(0))]
    assert not missing, missing


def test_every_python_file_the_docs_name_exists():
    files = [p for p in ROOT.rglob("*.py") if ".snakemake" not in p.parts]
    names, paths = {p.name for p in files}, {p.relative_to(ROOT).as_posix() for p in files}
    missing = []
    for doc in [ROOT / "README.md", ROOT / "config" / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        if doc.name in HISTORY:
            continue
        for i, line in enumerate(doc.read_text().splitlines(), 1):
            for m in FILE.finditer(line):
                named = m.group(1)
                elsewhere = "/" in named and not any(p.endswith(named) for p in paths)
                if Path(named).name not in names or elsewhere:
                    missing.append(f"{doc.relative_to(ROOT)}:{i}: {named}")
    assert not missing, missing
