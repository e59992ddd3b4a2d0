"""Fixtures shared by several test modules."""
import contextlib
import io
import os
import subprocess
from pathlib import Path

import pytest

# pyproject's pythonpath = ["src"] puts this checkout's library first for the tests; the
# processes they start (python -m vivnes, python -c) get it first on PYTHONPATH too
_SRC = str(Path(__file__).resolve().parents[1] / "src")
os.environ["PYTHONPATH"] = os.pathsep.join(
    [_SRC, *(p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p and p != _SRC)])


@pytest.fixture(scope="session")
def vivnes_cli():
    """``python -m vivnes ARGS`` in this process (no interpreter start; numba's kernels and
    matplotlib are loaded once): a callable returning a CompletedProcess with the exit
    status the process would have (argparse's refusals included), its stdout and stderr."""
    from vivnes.cli import main

    def run(*args):
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = main(list(args))
            except SystemExit as exc:  # argparse: --version, and refused flags (status 2)
                status = exc.code
        return subprocess.CompletedProcess(args, status, out.getvalue(), err.getvalue())

    return run


@pytest.fixture(scope="session")
def tiny_build(tmp_path_factory):
    """The tiny config's ``snakemake all``, run once per session from a clean copy (its
    compile jobs compile from an empty numba cache, as in a fresh clone).  Shared: a test
    only reads it; one that edits, reruns or deletes works on a copy (wfhelp.copy_run),
    and a fresh copy of the workflow takes its compiled kernels (wfhelp.copy_workflow's
    ``kernels``)."""
    from wfhelp import built_tiny

    return built_tiny(tmp_path_factory, "tiny")


@pytest.fixture(scope="session")
def tiny_absorbers(tmp_path_factory, tiny_build):
    """The session's tiny build with the main run's absorber study added (``snakemake
    absorbers`` in a copy of it): built once for the study's tests and the variants' (whose
    robustness table needs it).  Read-only like ``tiny_build``."""
    from wfhelp import copy_run, smk

    d = copy_run(tiny_build, tmp_path_factory.mktemp("tiny_absorbers") / "work")
    r = smk(d, "absorbers")
    assert r.returncode == 0, r.stdout + r.stderr
    return d
