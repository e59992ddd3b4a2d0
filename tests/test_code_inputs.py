"""vivnes.codeinputs: the files a script runs, by its imports and theirs."""
import os
import textwrap

import pytest

from vivnes.codeinputs import code_inputs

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
