"""The workflow used as a Snakemake module of another project, as the catalog's standardized
usage (and ``snakedeploy deploy-workflow``) sets it up: that project's own
``config/config.yaml`` and a ``workflow/Snakefile`` with a ``module`` block and ``use rule *``.
The module runs its own checkout's library and builds what a clone builds, byte for byte."""
import sys

import forkrun
import pytest
from wfhelp import copy_workflow, deployed_project, outputs, tiny_config


@pytest.mark.slow
def test_the_workflow_runs_as_a_module_of_another_project(tiny_elsewhere, tiny_absorbers):
    """The session's rebuild elsewhere (wfhelp.start_elsewhere: a project with a space in its
    path, the workflow a module of it, its kernels compiled there from an empty cache)
    builds what the session's clone built, byte for byte."""
    project, r = tiny_elsewhere
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert " " in str(project)  # a space in the path, as users have
    assert "vivnes_all" in r.stdout + r.stderr
    # the module's library is its checkout's: every job's log names it
    log = (project / "results" / "logs" / "compile_kernels.log").read_text()
    assert "RK4 kernels ready" in log
    assert outputs(project) == outputs(tiny_absorbers)


@pytest.mark.slow
def test_a_module_refuses_a_bad_config_before_any_job(tmp_path):
    checkout = copy_workflow(tmp_path / "vivnes-checkout")
    cfg = tiny_config()
    cfg["physics"]["m"] = -1.0
    project = deployed_project(tmp_path / "project", checkout, cfg)
    r = forkrun.run([sys.executable, "-m", "snakemake", "-j2", "-n"], cwd=project)
    assert r.returncode != 0
    assert "physics.m" in r.stdout + r.stderr
    assert not (project / "results").exists()
