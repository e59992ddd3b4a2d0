"""The layers of the library, as import-linter checks them (pyproject.toml's contracts):
the contracts hold, and they can fail: a function-level import of a kernel module in a
figure module, or of a figure module in the model, breaks them."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


def lint_imports(root: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(root / "src")}
    exe = Path(sys.executable).with_name("lint-imports")
    return subprocess.run([str(exe), "--no-cache"], cwd=root, env=env, capture_output=True, text=True)


def test_the_contracts_hold():
    r = lint_imports(REPO)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "2 kept, 0 broken" in r.stdout


@pytest.mark.parametrize("module, line, chain", [
    ("present/figstyle.py", "    from vivnes.numerics.integrate import simulate\n",
     "vivnes.present.figstyle -> vivnes.numerics.integrate"),
    ("config/limits.py", "    import numba\n", "vivnes.config.limits -> numba"),
    ("model/params.py", "    from vivnes.present.figstyle import display_name\n",
     "vivnes.model.params -> vivnes.present.figstyle"),
])
def test_a_forbidden_import_inside_a_function_breaks_a_contract(tmp_path, module, line, chain):
    shutil.copy(REPO / "pyproject.toml", tmp_path)
    shutil.copytree(REPO / "src" / "vivnes", tmp_path / "src" / "vivnes",
                    ignore=shutil.ignore_patterns("__pycache__"))
    path = tmp_path / "src" / "vivnes" / module
    path.write_text(path.read_text() + "\n\ndef _late():\n" + line)
    r = lint_imports(tmp_path)
    assert r.returncode != 0
    assert "1 broken" in r.stdout and chain in r.stdout, r.stdout
