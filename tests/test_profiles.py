"""The profiles as Snakemake reads them: profiles/default is the workflow's profile, applied
over a --profile key by key, so it must not set a key the SLURM profile sets otherwise."""
import pytest
import yaml

from wfhelp import REPO


def _args(monkeypatch, *argv):
    from snakemake.cli import parse_args

    monkeypatch.chdir(REPO)
    return parse_args(list(argv))[1]


@pytest.mark.slow
def test_the_slurm_profile_keeps_its_settings_under_the_workflow_profile(monkeypatch):
    slurm = yaml.safe_load((REPO / "profiles" / "slurm" / "config.yaml").read_text())
    args = _args(monkeypatch, "--profile", "profiles/slurm", "-n", "all")
    assert args.rerun_incomplete is slurm["rerun-incomplete"] is True
    assert args.executor == "slurm" and args.jobs == slurm["jobs"] and args.retries == slurm["retries"]
    local = _args(monkeypatch, "-n", "all")
    assert local.cores == 2 and local.scheduler == "greedy" and local.executor is None
    # no key of the default profile overrules one the SLURM profile sets
    default = yaml.safe_load((REPO / "profiles" / "default" / "config.yaml").read_text())
    assert not {k for k in default if k in slurm and default[k] != slurm[k]}
