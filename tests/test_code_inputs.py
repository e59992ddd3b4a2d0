"""vivnes.pipeline.codeinputs: the files a script runs, by its imports and theirs."""
import os
import textwrap

import pytest

from vivnes.pipeline.codeinputs import code_inputs

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture
def tree(tmp_path):
    """A workflow directory with a package ``vivnes`` and a scripts folder."""
    files = {
        "src/vivnes/__init__.py": 'from .params import P\n_LAZY = {"simulate": "integrate"}\n',
        "src/vivnes/params.py": "P = 1\n",
        "src/vivnes/integrate.py": "from . import kernels\n",
        "src/vivnes/kernels.py": "import math\n",
        "src/vivnes/maps.py": "from .cases import run\n",
        "src/vivnes/cases.py": "from vivnes.integrate import simulate\n",
        "src/vivnes/plotting.py": "def figure():\n    from .style import COLOURS\n    return COLOURS\n",
        "src/vivnes/style.py": "COLOURS = ()\n",
        "src/vivnes/unused.py": "import vivnes.maps\n",
        "workflow/scripts/plot.py": "import numpy\nfrom vivnes.plotting import figure\n",
        "workflow/scripts/maps.py": "import vivnes.maps\n",
        "workflow/scripts/lazy.py": "from vivnes import simulate\n",
        "workflow/scripts/plain.py": "import os\nfrom pathlib import Path\n",
    }
    for name, text in files.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(textwrap.dedent(text))
    return tmp_path


def inputs(tree, script):
    return code_inputs(str(tree / "workflow/scripts" / script), str(tree / "src/vivnes"), str(tree))


def test_absolute_then_relative_imports_are_followed(tree):
    # maps.py -> vivnes.maps -> .cases -> vivnes.integrate -> . kernels; every module with __init__
    assert inputs(tree, "maps.py") == sorted([
        "workflow/scripts/maps.py", "src/vivnes/__init__.py", "src/vivnes/params.py",
        "src/vivnes/maps.py", "src/vivnes/cases.py", "src/vivnes/integrate.py", "src/vivnes/kernels.py"])


def test_a_function_level_import_counts(tree):
    assert "src/vivnes/style.py" in inputs(tree, "plot.py")


def test_a_module_not_imported_is_not_listed(tree):
    got = inputs(tree, "plot.py")
    assert "src/vivnes/plotting.py" in got
    for other in ("maps.py", "cases.py", "integrate.py", "kernels.py", "unused.py"):
        assert f"src/vivnes/{other}" not in got


def test_a_lazily_imported_name_brings_its_module(tree):
    assert "src/vivnes/integrate.py" in inputs(tree, "lazy.py")
    assert "src/vivnes/kernels.py" in inputs(tree, "lazy.py")


def test_a_script_without_the_package_is_its_own_only_input(tree):
    assert inputs(tree, "plain.py") == ["workflow/scripts/plain.py"]


def test_paths_are_relative_to_the_root(tree):
    got = inputs(tree, "maps.py")
    assert all(not os.path.isabs(p) and not p.startswith("..") for p in got)
    assert all((tree / p).is_file() for p in got)


def test_the_workflow_scripts_import_no_check_of_the_config():
    # the checks and the job-count model run when the DAG is built, never in a job: an edit
    # of them reruns nothing
    scripts = os.path.join(REPO, "workflow", "scripts")
    for script in sorted(os.listdir(scripts)):
        if script.endswith(".py"):
            got = code_inputs(os.path.join(scripts, script), os.path.join(REPO, "src", "vivnes"), REPO)
            assert not {"src/vivnes/checks.py", "src/vivnes/limits.py"} & set(got), script


def cached_inputs(tree, script, path):
    from vivnes.pipeline.codeinputs import ImportCache

    cache = ImportCache(str(path))
    got = code_inputs(str(tree / "workflow/scripts" / script), str(tree / "src/vivnes"), str(tree), cache)
    cache.save()
    return got


def test_the_import_cache_gives_what_parsing_gives_and_parses_nothing_the_second_time(tree, tmp_path,
                                                                                       monkeypatch):
    memo = tmp_path / "memo" / "imports.json"
    for script in ("maps.py", "plot.py", "lazy.py", "plain.py"):
        assert cached_inputs(tree, script, memo) == inputs(tree, script)
    import vivnes.pipeline.codeinputs as ci

    class NoParsing:
        def __getattr__(self, name):
            raise AssertionError("read a file's syntax that the cache knows")

    monkeypatch.setattr(ci, "ast", NoParsing())
    ci.imports.cache_clear()
    # __init__'s lazy names are parsed once per process, not per cache (ci._lazy_names)
    assert cached_inputs(tree, "maps.py", memo) == [
        "src/vivnes/__init__.py", "src/vivnes/cases.py", "src/vivnes/integrate.py", "src/vivnes/kernels.py",
        "src/vivnes/maps.py", "src/vivnes/params.py", "workflow/scripts/maps.py"]


def test_an_edited_file_is_read_again_whatever_its_time_stamp(tree, tmp_path):
    memo = tmp_path / "imports.json"
    assert "src/vivnes/kernels.py" in cached_inputs(tree, "maps.py", memo)
    integrate = tree / "src/vivnes/integrate.py"
    stamp = integrate.stat()
    integrate.write_text("import math\n")  # the same size would not matter either: a digest
    os.utime(integrate, ns=(stamp.st_atime_ns, stamp.st_mtime_ns))
    import vivnes.pipeline.codeinputs as ci

    ci.imports.cache_clear()
    assert "src/vivnes/kernels.py" not in cached_inputs(tree, "maps.py", memo)


@pytest.mark.parametrize("text", ["not json", '{"reader": "another", "files": {}}', "[1, 2]",
                                  '{"reader": null}'])
def test_an_unreadable_or_foreign_cache_counts_as_empty_and_is_rewritten(tree, tmp_path, text):
    import json

    import vivnes.pipeline.codeinputs as ci

    memo = tmp_path / "imports.json"
    memo.write_text(text)
    ci.imports.cache_clear()
    assert cached_inputs(tree, "maps.py", memo) == inputs(tree, "maps.py")
    data = json.loads(memo.read_text())
    assert data["reader"] == ci._reader_digest() and len(data["files"]) == 7


def test_a_cache_that_cannot_be_written_is_left_alone(tree, tmp_path):
    blocked = tmp_path / "a file"
    blocked.write_text("")
    import vivnes.pipeline.codeinputs as ci

    ci.imports.cache_clear()
    assert cached_inputs(tree, "maps.py", blocked / "imports.json") == inputs(tree, "maps.py")
    assert blocked.read_text() == "" and sorted(os.listdir(tmp_path)) == ["a file", "src", "workflow"]


def test_the_cache_serves_a_copy_of_the_tree_as_it_is(tree, tmp_path):
    import shutil

    import vivnes.pipeline.codeinputs as ci

    memo = tmp_path / "memo" / "imports.json"
    cached_inputs(tree, "maps.py", memo)
    copy = tmp_path / "copy"
    shutil.copytree(tree / "src", copy / "src")
    shutil.copytree(tree / "workflow", copy / "workflow")
    ci.imports.cache_clear()
    before = memo.read_bytes()
    assert cached_inputs(copy, "maps.py", memo) == inputs(tree, "maps.py")
    assert memo.read_bytes() == before  # nothing new: the entries are the copy's too
