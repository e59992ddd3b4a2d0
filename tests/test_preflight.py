"""Faults refused before any job, in one line, keeping every earlier result (issue 38, items
8 and 10): a file modified in the future, the SLURM profile without its commands, numba's
variables the integrator cannot run under, ``results`` that is not a directory; and the
kernel cache's stamp where numba keeps the cache (NUMBA_CACHE_DIR)."""
import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import time

import pytest

from vivnes.pipeline.preflight import (FUTURE_SLACK_S, environment_problems, executor_problem,
                                       future_mtime_problems, results_problem)
from wfhelp import REPO, copy_workflow, smk_cmd


# ---- the checks on their own ----------------------------------------------------------------

@pytest.mark.parametrize("env, words", [
    ({"NUMBA_DISABLE_JIT": "1"}, "NUMBA_DISABLE_JIT=1 is set"),
    ({"NUMBA_NUM_THREADS": "0"}, "NUMBA_NUM_THREADS='0' is out of range; allowed: a whole number >= 1"),
    ({"NUMBA_NUM_THREADS": "two"}, "NUMBA_NUM_THREADS='two' is out of range"),
])
def test_numba_variables_the_integrator_cannot_run_under(env, words):
    problems = environment_problems(env)
    assert len(problems) == 1 and words in problems[0]


def test_ordinary_numba_variables_pass():
    assert environment_problems({}) == []
    assert environment_problems({"NUMBA_DISABLE_JIT": "0", "NUMBA_NUM_THREADS": "2"}) == []


def test_results_must_be_a_directory(tmp_path):
    assert results_problem(tmp_path / "absent") is None and results_problem(tmp_path) is None
    f = tmp_path / "file"
    f.write_text("x")
    assert "is a file, not a directory" in results_problem(f)
    link = tmp_path / "link"
    link.symlink_to(tmp_path / "nowhere")
    assert "is a symbolic link to" in results_problem(link) and "does not exist" in results_problem(link)


def test_a_file_modified_in_the_future_is_named(tmp_path):
    (tmp_path / "a.py").write_text("x")
    late = tmp_path / "sub" / "b.py"
    late.parent.mkdir()
    late.write_text("x")
    now = time.time()
    os.utime(late, (now + 3600, now + 3600))
    problems = future_mtime_problems([tmp_path], now=now)
    assert len(problems) == 1 and problems[0].startswith(f"{late}: modified 3600 s in the future")
    assert f"`touch {late}`" in problems[0]
    os.utime(late, (now + FUTURE_SLACK_S / 2,) * 2)  # within the clocks' slack
    assert future_mtime_problems([tmp_path], now=now) == []


def test_the_slurm_executor_needs_sbatch_and_sacct_or_squeue(tmp_path):
    ns = argparse.Namespace
    profile = ns(executor=None, profile=["slurm"])
    msg = executor_problem(profile, REPO, which=lambda p: None)
    assert msg.startswith("--profile slurm submits every job through slurm, but sbatch is not on PATH and "
                          "neither sacct nor squeue is on PATH;")
    assert executor_problem(profile, REPO, which=lambda p: f"/usr/bin/{p}") is None
    slurm = ns(executor="slurm", profile=None)
    # without accounting the plugin asks squeue for the jobs' states (README: --slurm-status-command squeue)
    assert executor_problem(slurm, REPO, which=lambda p: None if p == "sacct" else p) is None
    msg = executor_problem(slurm, REPO, which=lambda p: None if p in ("sacct", "squeue") else p)
    assert "but neither sacct nor squeue is on PATH;" in msg and "sbatch" not in msg
    assert executor_problem(ns(executor=None, profile=None), REPO, which=lambda p: None) is None
    assert executor_problem(None, REPO) is None


# ---- before any job, in the workflow ---------------------------------------------------------

def _hashes(root):
    return {str(p): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(root.rglob("*")) if p.is_file()}


def _seeded(tmp_path):
    """A copy of the workflow whose results/ holds earlier outputs (made-up bytes)."""
    d = copy_workflow(tmp_path)
    shutil.copytree(REPO / "profiles", d / "profiles")
    for rel in ("claims.md", "tables/claims.csv", "data/regimes/fig02.parquet"):
        (d / "results" / rel).parent.mkdir(parents=True, exist_ok=True)
        (d / "results" / rel).write_text(f"earlier {rel}\n")
    return d


def _path_without(shadow, *programs: str) -> str:
    """$PATH with ``programs`` hidden: each directory that holds one is replaced by a shadow
    directory of links to everything else in it (where SLURM is installed, sbatch and sacct
    sit in /usr/bin beside `which`, which the SLURM plugin runs)."""
    out = []
    for k, p in enumerate(os.environ["PATH"].split(os.pathsep)):
        if not any(shutil.which(prog, path=p) for prog in programs):
            out.append(p)
            continue
        d = shadow / str(k)
        d.mkdir(parents=True)
        for entry in os.scandir(p):
            if entry.name not in programs:
                (d / entry.name).symlink_to(entry.path)
        out.append(str(d))
    return os.pathsep.join(out)


def _refused(d, *args, env=None):
    t = time.perf_counter()
    r = subprocess.run(smk_cmd(d, *args), capture_output=True, text=True, timeout=120,
                       env={**os.environ, **(env or {})})
    text = r.stdout + r.stderr
    assert r.returncode != 0 and "Traceback" not in text, text[-2000:]
    assert time.perf_counter() - t < 60  # a guard against a hang; the time is measured alone (report)
    return text


@pytest.mark.slow
def test_faults_are_refused_before_any_job_and_every_result_is_kept(tmp_path):
    d = _seeded(tmp_path)
    before = _hashes(d / "results")
    script = d / "workflow" / "scripts" / "claims.py"
    later = time.time() + 3600
    os.utime(script, (later, later))
    text = _refused(d, "all")  # a real run: nothing may start
    assert "workflow/scripts/claims.py: modified" in text and "in the future" in text, text[-1500:]
    os.utime(script, None)
    path = _path_without(tmp_path / "bin", "sbatch", "sacct")
    text = _refused(d, "--profile", "profiles/slurm", "--forcerun", "regime_example",
                    "results/data/regimes/fig02.parquet", env={"PATH": path})
    assert "--profile profiles/slurm submits every job through slurm, but sbatch" in text, text[-1500:]
    text = _refused(d, "all", env={"NUMBA_DISABLE_JIT": "1"})
    assert "NUMBA_DISABLE_JIT=1 is set" in text, text[-1500:]
    assert _hashes(d / "results") == before


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["file", "dangling symlink"])
def test_results_that_is_no_directory_is_one_line(tmp_path, kind):
    d = copy_workflow(tmp_path)
    if kind == "file":
        (d / "results").write_text("not a directory\n")
    else:
        (d / "results").symlink_to(tmp_path / "gone")
    text = _refused(d, "-n", "all")
    assert ("is a file, not a directory" if kind == "file" else "is a symbolic link to") in text, text[-1500:]


# ---- the command line ------------------------------------------------------------------------

@pytest.mark.parametrize("var, value, words", [
    ("NUMBA_DISABLE_JIT", "1", "NUMBA_DISABLE_JIT=1 is set"),
    ("NUMBA_NUM_THREADS", "0", "NUMBA_NUM_THREADS='0' is out of range"),
])
def test_cli_refuses_numba_variables_in_one_line(tmp_path, monkeypatch, vivnes_cli, var, value, words):
    monkeypatch.setenv(var, value)
    out = tmp_path / "x.parquet"
    r = vivnes_cli("simulate", "--tau-end", "50", "--tau-permanent", "20", "--out", str(out))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and words in r.stderr, r.stderr
    assert not out.exists()


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_cli_refuses_them_in_a_fresh_process_too(tmp_path):
    """In a process of its own numba reads NUMBA_NUM_THREADS when it loads: the check must
    come first (it was a ValueError traceback)."""
    r = subprocess.run([sys.executable, "-m", "vivnes", "simulate", "--out", str(tmp_path / "x.parquet")],
                       capture_output=True, text=True, timeout=120,
                       env={**os.environ, "NUMBA_NUM_THREADS": "0", "PYTHONPATH": str(REPO / "src")})
    assert r.returncode == 2 and "Traceback" not in r.stderr and "NUMBA_NUM_THREADS" in r.stderr, r.stderr


# ---- the kernel cache's stamp ----------------------------------------------------------------

@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_the_stamp_goes_where_numba_keeps_the_cache(tmp_path):
    pkg = tmp_path / "src" / "vivnes"
    shutil.copytree(REPO / "src" / "vivnes", pkg, ignore=shutil.ignore_patterns("__pycache__"))
    cache = tmp_path / "cache"
    code = "import vivnes.numerics.cache as k; k.refresh_cache(['fakemod']); print(k._stamp(['fakemod'], ()))"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                       env={**os.environ, "PYTHONPATH": str(tmp_path / "src"), "NUMBA_CACHE_DIR": str(cache)})
    assert r.returncode == 0, r.stderr
    stamp = r.stdout.strip()
    assert stamp.startswith(str(cache)) and os.path.isfile(stamp)
    assert not (pkg / "__pycache__").exists()  # nothing written into the source tree


def test_a_stamp_that_cannot_be_written_is_one_line(tmp_path, monkeypatch):
    from vivnes.numerics import cache as kernels
    from vivnes.io.logs import JobError

    blocker = tmp_path / "file"
    blocker.write_text("x")
    monkeypatch.setattr(kernels, "_stamp", lambda modules, exclude: str(blocker / "stamp"))
    monkeypatch.setattr(kernels, "clear_cache", lambda *a: 0)
    with pytest.raises(JobError, match="NUMBA_CACHE_DIR"):
        kernels.refresh_cache(["fakemod"])
