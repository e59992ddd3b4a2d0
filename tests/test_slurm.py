"""The SLURM profile against a real single-node SLURM (Debian's packages, on loopback).

Skipped where SLURM is not installed, unless VIVNES_REQUIRE_SLURM=1 (set by .ci/run,
which installs it), where its absence is a failure.
"""
import os
import re
import subprocess
import time

import pytest

from local_slurm import LocalSlurm, available
from wfhelp import REPO, copy_workflow, outputs, smk_cmd

pytestmark = pytest.mark.slow  # runs Snakemake (README, "Conventions and CI")

TARGETS = ["results/fig07.pdf", "results/fig_regime_map_rr.pdf"]

if not available():
    if os.environ.get("VIVNES_REQUIRE_SLURM") == "1":
        raise RuntimeError("VIVNES_REQUIRE_SLURM=1 but slurmctld/slurmd/munge are not installed")
    pytest.skip("SLURM (slurmctld, slurmd, munge) is not installed", allow_module_level=True)


def test_workflow_through_slurm_matches_a_local_run(tmp_path, tiny_build):
    """Two figures through SLURM, every file byte for byte as the session's local run wrote it."""
    (tmp_path / "slurm").mkdir()
    cluster = copy_workflow(tmp_path / "slurm", kernels=tiny_build)
    with LocalSlurm(tmp_path / "cluster") as slurm:
        cmd = smk_cmd(cluster, *TARGETS)
        cmd[cmd.index("-j2")] = "-j8"
        cmd += ["--profile", str(REPO / "profiles" / "slurm"), "--slurm-no-account",
                "--slurm-status-command", "squeue", "--slurm-init-seconds-before-status-checks", "1",
                "--slurm-keep-successful-logs", "--latency-wait", "5"]
        t0 = time.perf_counter()
        r = subprocess.run(cmd, capture_output=True, text=True, env=slurm.env)
        t_slurm = time.perf_counter() - t0
        text = r.stdout + r.stderr
        assert r.returncode == 0, text[-4000:]
        ids = sorted(set(re.findall(r"SLURM jobid (\d+)", text)))
        # the jobs really ran through sbatch: SLURM knows each id, and it completed
        states = subprocess.run(["squeue", "-h", "-t", "all", "-o", "%i %T"], capture_output=True,
                                text=True, env=slurm.env).stdout.split("\n")
    known = dict(line.split() for line in states if line.strip())
    print(f"\nthrough SLURM {t_slurm:.1f} s; {len(ids)} jobs submitted")
    assert len(ids) >= 5, text[-3000:]
    assert all(known.get(i) == "COMPLETED" for i in ids), (ids, known)
    built, local = outputs(cluster), outputs(tiny_build)
    assert len(built) >= 4 and {k: local.get(k) for k in built} == built
