"""The jobs that compute nothing start light: a plot, table or Markdown job imports
neither numba nor scipy (about 0.3 s of start-up per job, numba's BLAS check pulling in
``scipy.linalg`` included).  Each script is checked in a fresh interpreter, as a job
starts: its own imports run, then every vivnes module of its import closure
(:func:`vivnes.pipeline.codeinputs.code_inputs`, function-level imports included, so that a
figure function importing a kernel module on first call fails here too)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from vivnes.pipeline.codeinputs import code_inputs

REPO = Path(__file__).resolve().parents[1]
SCRIPTS = REPO / "workflow" / "scripts"
PACKAGE = REPO / "src" / "vivnes"
HEAVY = ("numba", "scipy")
#: the table and Markdown scripts that run no integrator (with every ``plot_*.py``)
TABLES = ("accuracy_table", "claims", "gather_chunks", "lyapunov_md", "pso_check", "pso_optima_md",
          "robustness")
LIGHT = sorted(p.stem for p in SCRIPTS.glob("plot_*.py")) + list(TABLES)

_CHECK = """
import importlib, json, runpy, sys
if sys.argv[1]:
    runpy.run_path(sys.argv[1], run_name="startup_check")  # its imports; not its __main__ part
for name in sys.argv[2:]:
    importlib.import_module(name)
print(json.dumps(sorted(m for m in {heavy!r} if m in sys.modules)))
"""


def loaded_heavy(modules, script: str = "", heavy=HEAVY) -> list[str]:
    """Which of ``heavy`` a fresh interpreter holds after running ``script``'s imports
    (none if empty) and importing ``modules``."""
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    out = subprocess.run([sys.executable, "-c", _CHECK.format(heavy=tuple(heavy)), script, *modules],
                         env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def heavy_modules(script: str, heavy=HEAVY) -> list[str]:
    """Which of ``heavy`` a fresh interpreter holds after importing ``script``'s modules."""
    path = SCRIPTS / f"{script}.py"
    modules = []
    for rel in code_inputs(str(path), str(PACKAGE), str(REPO)):
        parts = Path(rel).with_suffix("").parts
        if parts[:2] == ("src", "vivnes"):
            modules.append(".".join(p for p in parts[1:] if p != "__init__"))
    return loaded_heavy(modules, str(path), heavy)


def test_every_script_named_here_exists():
    assert len(LIGHT) > len(TABLES)  # the plot scripts were found
    for name in TABLES:
        assert (SCRIPTS / f"{name}.py").is_file(), name


@pytest.mark.parametrize("script", LIGHT)
@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_plot_and_table_scripts_import_neither_numba_nor_scipy(script):
    assert heavy_modules(script) == []


@pytest.mark.parametrize("script", ["sweep_curve", "compile_reference"])
@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_the_check_sees_numba_where_a_script_integrates(script):
    """The check can fail: a simulation script's modules do load numba."""
    assert "numba" in heavy_modules(script)


@pytest.mark.parametrize("script", ["lyapunov_check", "compile_reference"])
@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_the_tangents_jobs_load_no_sympy(script):
    """The tangent's Jacobian is the committed vivnes.numerics.jacobian, printed by sympy
    once (tools/generate_jacobian.py): the jobs that run it derive nothing."""
    assert heavy_modules(script, heavy=("sympy",)) == []


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_the_workflows_own_process_imports_neither_numba_nor_scipy():
    """Snakemake's process (every run, a no-op rerun and a dry run included) imports the
    vivnes modules its Snakefile and rules files name, to check the config, count the jobs
    and list each rule's code: none of them loads numba or scipy (about 0.15 s of CPU in
    each run when the job count imported the map shards' module, and with it the
    kernels).  pandas is not checked: Snakemake's SLURM executor plugin imports it in that process anyway."""
    import re

    files = [REPO / "workflow" / "Snakefile", *sorted((REPO / "workflow" / "rules").glob("*.smk"))]
    imports = re.compile(r"^\s*(?:from (vivnes(?:\.\w+)*) import|import (vivnes(?:\.\w+)*))", re.MULTILINE)
    names = {m[1] or m[2] for f in files for m in imports.finditer(f.read_text())}
    assert {"vivnes.config.checks", "vivnes.config.limits", "vivnes.io",
            "vivnes.pipeline.codeinputs"} <= names
    assert loaded_heavy(sorted(names)) == []
