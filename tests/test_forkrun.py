"""The tests' Snakemake commands forked from a process that has imported Snakemake (forkrun):
the same exit codes and output as a process of their own, in the test's environment."""
import os
import subprocess
import sys

import pytest

import forkrun
from wfhelp import smk_cmd

pytestmark = pytest.mark.slow  # runs Snakemake (README, "Conventions and CI")

PROBE = """import os, sys
with open(os.path.join(os.environ["FORKRUN_OUT"], "seen.txt"), "w") as f:
    print(os.environ.get("FORKRUN_PROBE"), os.getcwd(), sys.argv[0], sys.path[0], sep="\\n", file=f)
if os.environ.get("FORKRUN_FAIL"):
    raise ValueError("refused: FORKRUN_FAIL is set")
if os.environ.get("FORKRUN_HANG"):
    import time
    time.sleep(60)

rule all:
    output: "x.txt"
    shell: "echo made > {output}"
"""


@pytest.fixture
def probe(tmp_path, monkeypatch):
    d = tmp_path / "wf"
    (d / "workflow").mkdir(parents=True)
    (d / "workflow" / "Snakefile").write_text(PROBE)
    monkeypatch.setenv("FORKRUN_OUT", str(tmp_path))
    return d


def test_a_forked_command_sees_the_tests_environment_as_python_m_snakemake(probe, monkeypatch, tmp_path):
    monkeypatch.setenv("FORKRUN_PROBE", "42")
    cmd = smk_cmd(probe, "all")
    assert forkrun.forkable(cmd)
    r = forkrun.run(cmd)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (probe / "x.txt").read_text() == "made\n"  # its job ran
    seen = (tmp_path / "seen.txt").read_text()
    value, cwd, argv0, _ = seen.splitlines()
    assert value == "42" and cwd == str(probe) and argv0.endswith("snakemake/__main__.py")
    assert subprocess.run(cmd, capture_output=True, text=True).returncode == 0
    assert (tmp_path / "seen.txt").read_text() == seen  # as its own process saw them, sys.path[0] too
    monkeypatch.setenv("FORKRUN_PROBE", "43")  # each command takes the environment as it is then
    assert forkrun.run(smk_cmd(probe, "-n")).returncode == 0
    assert (tmp_path / "seen.txt").read_text().splitlines()[0] == "43"


def test_a_failing_command_gives_the_code_and_message_of_its_own_process(probe, monkeypatch):
    monkeypatch.setenv("FORKRUN_FAIL", "1")
    cmd = smk_cmd(probe, "-n")
    forked, alone = forkrun.run(cmd), subprocess.run(cmd, capture_output=True, text=True)
    assert forked.returncode == alone.returncode == 1
    assert "refused: FORKRUN_FAIL is set" in forked.stderr + forked.stdout
    assert forked.stdout == alone.stdout and forked.stderr.splitlines()[-3:] == alone.stderr.splitlines()[-3:]


def test_a_command_that_python_would_start_differently_runs_as_its_own_process(probe, monkeypatch):
    assert forkrun.run(smk_cmd(probe, "-n")).returncode == 0  # the server is up, in this environment
    monkeypatch.setenv("PYTHONSAFEPATH", "1")  # read by the interpreter at start-up
    assert not forkrun.forkable(smk_cmd(probe, "-n"))
    monkeypatch.delenv("PYTHONSAFEPATH")
    monkeypatch.setenv("VIVNES_TESTS_FORK", "0")
    assert not forkrun.forkable(smk_cmd(probe, "-n"))
    assert not forkrun.forkable([sys.executable, "-c", "pass"])


def test_a_hanging_command_is_ended_at_its_timeout_and_the_server_serves_the_next(probe, monkeypatch):
    monkeypatch.setenv("FORKRUN_HANG", "1")
    with pytest.raises(subprocess.TimeoutExpired):
        forkrun.run(smk_cmd(probe, "-n"), timeout=2)
    monkeypatch.delenv("FORKRUN_HANG")
    assert forkrun.run(smk_cmd(probe, "-n"), timeout=60).returncode == 0


def test_a_command_runs_in_the_directory_and_environment_it_is_given(probe, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)
    cmd = [sys.executable, "-m", "snakemake", "-j1", "all"]  # no --directory: its working directory's
    env = dict(os.environ, FORKRUN_PROBE="44")
    r = forkrun.run(cmd, cwd=probe, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (probe / "x.txt").read_text() == "made\n"
    seen = (tmp_path / "seen.txt").read_text()
    assert seen.splitlines()[:2] == ["44", str(probe)]
    assert subprocess.run(cmd, capture_output=True, text=True, cwd=probe, env=env).returncode == 0
    assert (tmp_path / "seen.txt").read_text() == seen  # as its own process saw them
    assert "FORKRUN_PROBE" not in os.environ and os.getcwd() == str(tmp_path)  # this process's are kept
    assert not forkrun.forkable(cmd, dict(env, PYTHONSAFEPATH="1"))  # one Python starts differently in
