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


def pytest_sessionstart(session):
    """This checkout's numba cache refreshed before any test loads a kernel, as the
    workflow's compile jobs refresh it (vivnes.numerics.cache.refresh_cache): after an edit of a
    module the kernels inline, the session compiles them afresh instead of loading stale
    machine code; unchanged sources remove nothing.  Its kernels are copied into the
    session's tiny build (wfhelp.start_tiny), so that they are compiled once."""
    import fcntl

    from vivnes.numerics.cache import REFERENCE_MODULES, refresh_cache

    package = os.open(Path(_SRC) / "vivnes", os.O_RDONLY)  # a pytest-xdist run's workers one at a time
    try:
        fcntl.flock(package, fcntl.LOCK_EX)
        refresh_cache(exclude=REFERENCE_MODULES)
        refresh_cache(REFERENCE_MODULES)
    finally:
        os.close(package)


def pytest_collection_modifyitems(config, items):
    """docs/tutorial.md's doctest integrates and draws for seconds: ``slow`` like the tests
    that do (left out of the quick loop, run by CI).  The test files that need none of the
    session's builds run first, while the builds run in the background (``_session_builds``),
    then those that read the tiny build, the absorber study, and last the rebuild elsewhere
    (the longest build); a file with a build of its own (``wfhelp.early``) comes after the
    files that read the build it starts from, which is ready before it; each file's tests
    keep their order and stay together."""
    from wfhelp import EARLY, SESSION_BUILDS

    for item in items:
        if item.nodeid.endswith("tutorial.md::tutorial.md"):
            item.add_marker(pytest.mark.slow)
    order = {name: i + 1 for i, name in enumerate(SESSION_BUILDS)}  # tiny, absorbers, elsewhere
    own = {}  # module: the rank of the session build its early build starts from, and a half
    for name, (after, _) in EARLY.items():
        module = name.rpartition(".")[0]
        own[module] = max(own.get(module, 0), order[after] + 0.5)
    rank = {}
    for item in items:
        uses = set(getattr(item, "fixturenames", ())) & set(SESSION_BUILDS)
        r = max([0, *(order[u] for u in uses)])
        if uses:
            r = max(r, own.get(getattr(getattr(item, "module", None), "__name__", None), 0))
        rank[item.path] = max(rank.get(item.path, 0), r)
    items.sort(key=lambda item: rank[item.path])


@pytest.fixture(scope="session", autouse=True)
def _session_builds(request, tmp_path_factory):
    """The builds that the session's tests need, started at its first test in the background
    (wfhelp.start_session_builds); each build's fixture waits for it, and on 2 cores the tests
    that need none run meanwhile.  Those still running at the session's end are stopped; in a
    pytest-xdist run the worker that builds them waits for them first (tests/workers.py)."""
    import forkrun
    from wfhelp import start_session_builds, stop_session_builds, wait_session_builds
    from workers import WORKER

    start_session_builds(request.session.items, tmp_path_factory)
    try:
        yield
        if WORKER:
            wait_session_builds()
    finally:
        stop_session_builds()
        forkrun.stop()  # the server of the tests' Snakemake commands, reaped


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
    """The tiny config's ``snakemake all``, run once per session in a clean copy (its compile
    jobs load the kernels the test process compiled, wfhelp.start_tiny; the rebuild from an
    empty cache is ``tiny_elsewhere``'s).  Shared: a test
    only reads it; one that edits, reruns or deletes works on a copy (wfhelp.copy_run),
    and a fresh copy of the workflow takes its compiled kernels (wfhelp.copy_workflow's
    ``kernels``)."""
    from wfhelp import session_build

    d, r = session_build("tiny_build", tmp_path_factory)
    assert r.returncode == 0, r.stdout + r.stderr
    return d


@pytest.fixture(scope="session")
def tiny_absorbers(tmp_path_factory, tiny_build):
    """The session's tiny build with the main run's absorber study added (``snakemake
    absorbers`` in a copy of it, wfhelp.start_absorbers): built once for the study's tests
    and the variants' (whose robustness table needs it).  Read-only like ``tiny_build``."""
    from wfhelp import session_build

    d, r = session_build("tiny_absorbers", tmp_path_factory)
    assert r.returncode == 0, r.stdout + r.stderr
    return d


@pytest.fixture(scope="session")
def tiny_elsewhere(tmp_path_factory):
    """(project, CompletedProcess): the tiny config's ``all`` and ``absorbers`` rebuilt from
    scratch by a project that uses a fresh copy of the workflow as a module, its kernels
    compiled for the generic x86-64 CPU (wfhelp.start_elsewhere).  Read-only; its
    returncode is asserted by the tests that use it."""
    from wfhelp import session_build

    return session_build("tiny_elsewhere", tmp_path_factory)
