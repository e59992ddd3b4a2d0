"""The workflow used as a Snakemake module of another project, as the catalog's standardized
usage (and ``snakedeploy deploy-workflow``) sets it up: that project's own
``config/config.yaml`` and a ``workflow/Snakefile`` with a ``module`` block and ``use rule *``.
The module runs its own checkout's library and builds what a clone builds, byte for byte."""
import subprocess
import sys

import pytest
import yaml
from wfhelp import copy_workflow, outputs, tiny_config

DEPLOYED = """configfile: "config/config.yaml"


module vivnes:
    snakefile:
        "{snakefile}"
    config:
        config


use rule * from vivnes as vivnes_*
"""


@pytest.mark.slow
def test_the_workflow_runs_as_a_module_of_another_project(tmp_path, tiny_build):
    checkout = copy_workflow(tmp_path / "vivnes-checkout", kernels=tiny_build)  # its compiled kernels
    project = tmp_path / "my project"  # a space in the path, as users have
    (project / "config").mkdir(parents=True)
    (project / "workflow").mkdir()
    (project / "config" / "config.yaml").write_text(yaml.safe_dump(tiny_config(), sort_keys=False))
    (project / "workflow" / "Snakefile").write_text(
        DEPLOYED.format(snakefile=checkout / "workflow" / "Snakefile"))
    r = subprocess.run([sys.executable, "-m", "snakemake", "-j2"], cwd=project, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "vivnes_all" in r.stdout + r.stderr
    # the module's library is its checkout's: every job's log names it
    log = (project / "results" / "logs" / "compile_kernels.log").read_text()
    assert "RK4 kernels ready" in log
    assert outputs(project) == outputs(tiny_build)


@pytest.mark.slow
def test_a_module_refuses_a_bad_config_before_any_job(tmp_path):
    checkout = copy_workflow(tmp_path / "vivnes-checkout")
    project = tmp_path / "project"
    (project / "config").mkdir(parents=True)
    (project / "workflow").mkdir()
    cfg = tiny_config()
    cfg["physics"]["m"] = -1.0
    (project / "config" / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    (project / "workflow" / "Snakefile").write_text(
        DEPLOYED.format(snakefile=checkout / "workflow" / "Snakefile"))
    r = subprocess.run([sys.executable, "-m", "snakemake", "-j2", "-n"], cwd=project,
                       capture_output=True, text=True)
    assert r.returncode != 0
    assert "physics.m" in r.stdout + r.stderr
    assert not (project / "results").exists()
