"""The tests' Snakemake commands, each run in a fork of a process that has imported Snakemake.

A dry run of the tiny workflow spends about half its CPU importing Snakemake, its plugins (the
SLURM executor's imports pandas) and the libraries they load, the same in every command; the
tests run about a hundred of them (docs/performance.md, "The test suite").  So :func:`run` hands
``python -m snakemake ...`` to a server: a Python process, started at the first command, that
has imported those, every other module a dry run of the tiny workflow imports outside vivnes
(the report's templates, requests, smart_open, ...) and every plugin registry, and nothing of
vivnes (each workflow copy's Snakefile imports its own checkout's library, and refuses one
imported before it ran) nor numba (which reads its ``NUMBA_*`` settings as it is imported).
For each command the server forks a child that takes the test's environment and working
directory, sends its output to files and runs Snakemake's ``main`` on the arguments, as
``python -m snakemake`` does; the server waits for it and returns its exit code.

:func:`wfhelp.smk` (and so ``planned``) uses it, and the few tests that run a command in a
directory or an environment of its own (``run(cmd, cwd=, env=)``); the builds, and every test
that starts Snakemake itself (to interrupt it, to time it, ...), run it as a process of its own.  A command
runs as its own process too when its environment differs from the server's in a variable Python
reads at start-up (``PYTHON*``), and every command does with ``VIVNES_TESTS_FORK=0``.
"""
from __future__ import annotations

import atexit
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import threading

#: The server: import what every Snakemake command imports, then one child per request line.
SERVER = r"""
import json, os, signal, sys, traceback
import snakemake, snakemake.api, snakemake.cli, snakemake.dag, snakemake.workflow
import snakemake.assets, snakemake.profiles, snakemake.report.html_reporter, snakemake.storage
from snakemake.scheduling import job_scheduler
from snakemake_interface_executor_plugins.registry import ExecutorPluginRegistry
from snakemake_interface_logger_plugins.registry import LoggerPluginRegistry
from snakemake_interface_report_plugins.registry import ReportPluginRegistry
from snakemake_interface_scheduler_plugins.registry import SchedulerPluginRegistry
from snakemake_interface_storage_plugins.registry import StoragePluginRegistry
import dpath, jsonschema, numpy, pandas, pyarrow, pyarrow.parquet, requests, smart_open, yaml, yte
# each registry imports every installed plugin of its kind, as each command's parser would
for registry in (ExecutorPluginRegistry, LoggerPluginRegistry, ReportPluginRegistry,
                 SchedulerPluginRegistry, StoragePluginRegistry):
    registry()
# nothing of vivnes (each copy imports its own), nor numba (it reads NUMBA_* as it is imported)
assert not any(m.partition(".")[0] in ("vivnes", "numba") for m in sys.modules)
MAIN = os.path.join(os.path.dirname(snakemake.__file__), "__main__.py")


def child(req):
    code = 1
    try:
        os.chdir(req["cwd"])
        os.environ.clear()
        os.environ.update(req["env"])
        os.dup2(os.open(os.devnull, os.O_RDONLY), 0)
        for fd, path in ((1, req["out"]), (2, req["err"])):
            os.dup2(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600), fd)
        sys.argv = [MAIN, *req["argv"]]
        sys.path[0] = os.getcwd()  # python -m puts the working directory first
        if req["timeout"]:
            signal.alarm(req["timeout"])  # SIGALRM's default action ends the child
        try:
            snakemake.cli.main(req["argv"])
            code = 0
        except SystemExit as e:  # as the interpreter reads it
            if e.code is None or isinstance(e.code, int):
                code = e.code or 0
            else:
                print(e.code, file=sys.stderr)
        except BaseException:
            traceback.print_exc()
        sys.stdout.flush()
        sys.stderr.flush()
    finally:
        os._exit(code)


print(json.dumps({"ready": True}), flush=True)
for line in sys.stdin:
    req = json.loads(line)
    pid = os.fork()
    if pid == 0:
        child(req)
    _, status = os.waitpid(pid, 0)
    print(json.dumps({"rc": os.waitstatus_to_exitcode(status)}), flush=True)
"""

_LOCK = threading.Lock()
_SERVER: dict = {}


def _startup_env(env) -> dict:
    return {k: v for k, v in env.items() if k.startswith("PYTHON")}


def _server() -> subprocess.Popen:
    proc = _SERVER.get("proc")
    if proc is None or proc.poll() is not None:
        proc = subprocess.Popen([sys.executable, "-c", SERVER], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                text=True, env=dict(os.environ))
        line = proc.stdout.readline()
        if not line:
            raise RuntimeError(f"the Snakemake fork server did not start (exit code {proc.wait()})")
        _SERVER.update(proc=proc, env=_startup_env(os.environ))
    return proc


@atexit.register
def stop() -> None:
    """End the server, if one runs (its input closed), and reap it, so that its CPU and its
    children's count as this process's children's (``/usr/bin/time``, ``RUSAGE_CHILDREN``).
    The session's end calls it (tests/conftest.py), and this process's exit."""
    proc = _SERVER.pop("proc", None)
    _SERVER.pop("env", None)
    if proc is None or proc.poll() is not None:
        return
    proc.stdin.close()
    try:
        proc.wait(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def forkable(cmd, env=None) -> bool:
    """Whether :func:`run` forks ``cmd`` (in the environment ``env``, default this process's)
    from the server (else it runs it as a process)."""
    env = os.environ if env is None else env
    return (
        list(cmd[:3]) == [sys.executable, "-m", "snakemake"]
        and os.environ.get("VIVNES_TESTS_FORK") != "0"
        # the server's start-up environment, or the one it would start in
        and _SERVER.get("env", _startup_env(os.environ)) == _startup_env(env)
    )


def run(cmd, timeout: int | None = None, cwd=None, env=None) -> subprocess.CompletedProcess:
    """``subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=cwd, env=env)``
    (default: this process's environment and working directory), for a ``python -m snakemake``
    command forked from the server.  ``timeout`` [s, whole] guards against a hang: past it the
    child is ended by SIGALRM and :class:`subprocess.TimeoutExpired` raised, as
    ``subprocess.run`` would."""
    if not forkable(cmd, env):
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=cwd, env=env)
    with _LOCK, tempfile.TemporaryDirectory() as tmp:
        out, err = os.path.join(tmp, "out"), os.path.join(tmp, "err")
        proc = _server()
        req = {"argv": list(cmd[3:]), "cwd": os.path.abspath(cwd or os.getcwd()),
               "env": dict(os.environ if env is None else env), "out": out, "err": err,
               "timeout": int(math.ceil(timeout)) if timeout else 0}
        proc.stdin.write(json.dumps(req) + "\n")
        proc.stdin.flush()
        line = proc.stdout.readline()
        if not line:
            raise RuntimeError(f"the Snakemake fork server exited (code {proc.wait()}) running {cmd}")
        rc = json.loads(line)["rc"]
        if timeout and rc == -signal.SIGALRM:
            raise subprocess.TimeoutExpired(cmd, timeout)
        with open(out) as o, open(err) as e:
            return subprocess.CompletedProcess(cmd, rc, o.read(), e.read())
