"""Helpers for the workflow tests: a copy of the workflow, a tiny config, Snakemake runs."""
import os
import re
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import yaml

import forkrun
import workers

REPO = Path(__file__).resolve().parents[1]


def tiny_config():
    """The tiny configuration, ``.test/config/config.yaml`` (the catalog's test config)."""
    return yaml.safe_load((REPO / ".test" / "config" / "config.yaml").read_text())


def copy_workflow(d: Path, cfg: dict | None = None, kernels: Path | None = None) -> Path:
    """workflow/ (its Snakefile too) and the library's source (the declared inputs) in
    ``d``, with ``cfg`` (default: the tiny config) as its config/config.yaml.  Without ``kernels`` the
    copy has no numba cache (a clean clone: its compile jobs compile); with a built
    workflow directory there, its cache is copied in and the compile jobs load it."""
    shutil.copytree(REPO / "workflow", d / "workflow")
    shutil.copytree(REPO / "src" / "vivnes", d / "src" / "vivnes",
                    ignore=shutil.ignore_patterns("__pycache__"))
    write_config(d, cfg or tiny_config())
    if kernels is not None:
        copy_kernel_cache(kernels, d)
    return d


KERNEL_CACHE = ("*.nbi", "*.nbc", "vivnes-sources*.sha256")  # numba's files, vivnes.numerics.cache' stamps


def copy_kernel_cache(src: Path, dst: Path) -> None:
    """The compiled kernels of the workflow directory ``src`` into ``dst``'s cache.  numba
    keys a cached kernel by its source file's mtime and size, which the copies keep (the
    sources are copied with their mtimes); vivnes.numerics.cache' stamps, by the sources' digest."""
    package = src / "src" / "vivnes"
    for pattern in KERNEL_CACHE:
        for f in package.glob(f"**/__pycache__/{pattern}"):
            cache = dst / "src" / "vivnes" / f.parent.relative_to(package)
            cache.mkdir(parents=True, exist_ok=True)
            shutil.copy2(f, cache)


def compile_here() -> None:
    """Every kernel the workflow's three compile jobs compile, compiled (or loaded) in this
    process, by the same calls (workflow/scripts/compile_kernels.py, compile_reference.py,
    absorbers_compile.py), into this checkout's numba cache; the cache was refreshed at the
    session's start (tests/conftest.py), so nothing stale is loaded.  The test process needs
    them anyway (the absorber study's tests integrate a TMD and a cubic NES)."""
    from vivnes.model.params import Parameters
    from vivnes.numerics.dop853 import simulate_dop853
    from vivnes.numerics.integrate import simulate
    from vivnes.numerics.lyapunov import tangent_lyapunov
    from vivnes.study.cases import run_with_baseline

    p = Parameters(tau_end=2.0, tau_permanent=1.0)
    run_with_baseline([p], record=True)
    run_with_baseline([p])
    run_with_baseline([p], lyapunov=False)
    simulate_dop853(p)
    tangent_lyapunov(p)
    tangent_lyapunov(p, trajectory="rk4")
    simulate([p.replace(absorber="tmd", f=1.0, zeta_a=0.1),
              p.replace(absorber="cubic", zeta_a=0.1, kappa=1.0)])


class Started:
    """``work(run, *args)`` in a thread from the moment it is started, so that a session build
    runs while the tests that need none run in the test process (one core each on 2 cores);
    :meth:`result` waits for it and returns its value or raises its error.  ``run`` is
    subprocess.run's capture of one command, as :func:`smk`; :meth:`stop` ends the commands
    still running (the session's end, a ^C)."""

    def __init__(self, work, *args, publish: Path | None = None):
        self._procs, self._stopped = [], False
        self._value = self._error = None
        self._publish = publish  # where the other workers of a pytest-xdist run read its value
        self._thread = threading.Thread(target=self._work, args=(work, args), daemon=True)
        self._thread.start()

    def _work(self, work, args):
        try:
            self._value = work(self.run, *args)
        except BaseException as exc:  # handed to the fixture that waits for it
            self._error = exc
        if self._publish is not None:
            workers.publish(self._publish, self._value, self._error)

    def run(self, cmd, **kw) -> subprocess.CompletedProcess:
        if self._stopped:
            raise RuntimeError("the session ended before this build")
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
        self._procs.append(proc)
        out, err = proc.communicate()
        return subprocess.CompletedProcess(cmd, proc.returncode, out, err)

    def result(self):
        self._thread.join()
        if self._error is not None:
            raise self._error
        return self._value

    def wait(self) -> None:
        self._thread.join()

    def stop(self) -> None:
        self._stopped = True
        for proc in self._procs:
            if proc.poll() is None:
                proc.terminate()
                proc.wait()


def start_tiny(tmp_path_factory, name: str, publish: Path | None = None) -> Started:
    """A copy of the workflow with the tiny config, ``snakemake all`` started in it; the
    Started's value is (directory, CompletedProcess).  Its compile jobs load the kernels this
    process compiled (:func:`compile_here`, copied in), so that the session compiles them
    once; a clean rebuild that compiles from an empty cache is :func:`start_elsewhere`'s."""
    compile_here()
    if workers.WORKER:
        workers.mark_compiled(tmp_path_factory)
    d = copy_workflow(tmp_path_factory.mktemp(name), kernels=REPO)
    return Started(lambda run: (d, run(smk_cmd(d, "all"))), publish=publish)


def start_absorbers(tiny: Started, dst: Path, publish: Path | None = None) -> Started:
    """``snakemake absorbers`` in a copy (``dst``) of the tiny build ``tiny`` once that is
    built: the Started's value is (directory, CompletedProcess)."""
    def work(run):
        d, r = tiny.result()
        assert r.returncode == 0, r.stdout + r.stderr
        copy_run(d, dst)
        return dst, run(smk_cmd(dst, "absorbers"))

    return Started(work, publish=publish)


#: the session's builds (tests/conftest.py's fixtures of these names), each run once, in the
#: background from the session's first test (:func:`start_session_builds`)
SESSION_BUILDS = ("tiny_build", "tiny_absorbers", "tiny_elsewhere")
#: a test module's own builds from a session build, started in the background as soon as that
#: is built (:func:`early`): {module.function: (session build, work)}
EARLY = {}
_started: dict[str, Started] = {}


def early(after: str):
    """Decorator of ``work(run, base, tmp)``, a test module's build that starts from the session
    build ``after`` (one of SESSION_BUILDS): started in the background as soon as ``after`` is
    built, if the session runs a test of that module that needs ``after``; ``base`` is that
    build's directory, ``tmp`` a fresh directory and ``run`` :meth:`Started.run`.  The
    module's fixture takes its value with :func:`early_result`."""
    def register(work):
        EARLY[f"{work.__module__}.{work.__name__}"] = (after, work)
        return work

    return register


def early_result(work, tmp_path_factory):
    """The value of the :func:`early` build ``work`` (waited for; started now if it was not)."""
    return _start(f"{work.__module__}.{work.__name__}", tmp_path_factory).result()


def session_build(name: str, tmp_path_factory):
    """The value of the session build ``name`` (waited for; started now if it was not)."""
    return _start(name, tmp_path_factory).result()


def start_session_builds(items, tmp_path_factory) -> None:
    """The builds the session's tests ``items`` need, started in the background: the rebuild
    elsewhere (the longest), then the tiny build (after this process compiled the kernels it
    copies in), the absorber study in a copy of it, and the test modules' :func:`early`
    builds, each as soon as the build it starts from is ready.  In a pytest-xdist run one
    worker builds them and the others wait for its values (tests/workers.py)."""
    needed = {(getattr(getattr(item, "module", None), "__name__", None), name) for item in items
              for name in set(getattr(item, "fixturenames", ())) & set(SESSION_BUILDS)}
    names = [name for name in SESSION_BUILDS if name in {n for _, n in needed}]
    names += [name for name, (after, _) in EARLY.items()  # a module's test that needs ``after`` runs
              if (name.rpartition(".")[0], after) in needed]
    if names and workers.WORKER and not workers.become_builder(tmp_path_factory):
        for name in names:
            _started[name] = workers.Remote(name, tmp_path_factory)
        if "tiny_build" in names:  # the builder compiles the kernels first: none compiled twice
            workers.wait_compiled(tmp_path_factory)
        return
    for name in names:
        _start(name, tmp_path_factory)


def wait_session_builds() -> None:
    """Every build this process started, waited for (in a pytest-xdist run the other workers
    may still need them)."""
    for build in _started.values():
        if isinstance(build, Started):
            build.wait()


def stop_session_builds() -> None:
    for build in _started.values():
        build.stop()


def _base(build: Started) -> Path:
    d, r = build.result()
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return d


def _published(name: str, tmp_path_factory) -> Path | None:
    """Where the builder of a pytest-xdist run publishes the build ``name`` (None without workers)."""
    return workers.published(name, tmp_path_factory) if workers.WORKER else None


def _start(name: str, tmp_path_factory) -> Started:
    if name not in _started:
        publish = _published(name, tmp_path_factory)
        if name == "tiny_elsewhere":
            _started[name] = start_elsewhere(tmp_path_factory, publish)
        elif name == "tiny_build":
            _started[name] = start_tiny(tmp_path_factory, "tiny", publish)
        elif name == "tiny_absorbers":
            tiny = _start("tiny_build", tmp_path_factory)
            dst = tmp_path_factory.mktemp("tiny_absorbers") / "work"
            _started[name] = start_absorbers(tiny, dst, publish)
        else:
            after, work = EARLY[name]
            base, tmp = _start(after, tmp_path_factory), tmp_path_factory.mktemp(work.__name__.strip("_"))
            _started[name] = Started(lambda run: work(run, _base(base), tmp), publish=publish)
    return _started[name]


DEPLOYED = """configfile: "config/config.yaml"


module vivnes:
    snakefile:
        "{snakefile}"
    config:
        config


use rule * from vivnes as vivnes_*
"""


def deployed_project(project: Path, checkout: Path, cfg: dict | None = None) -> Path:
    """A project that uses the workflow of ``checkout`` as a Snakemake module, as the catalog's
    standardized usage (and ``snakedeploy deploy-workflow``) sets it up: its own
    ``config/config.yaml`` (default: the tiny config) and a ``workflow/Snakefile`` with a
    ``module`` block and ``use rule *``."""
    (project / "workflow").mkdir(parents=True)
    write_config(project, cfg or tiny_config())
    (project / "workflow" / "Snakefile").write_text(
        DEPLOYED.format(snakefile=checkout / "workflow" / "Snakefile"))
    return project


def start_elsewhere(tmp_path_factory, publish: Path | None = None) -> Started:
    """The tiny config's ``all`` and ``absorbers`` built a second time, from scratch, as unlike
    the session's build as one run can be: by a project that uses a fresh copy of the workflow
    as a module (a space in its path), and with no kernel cache, compiled for numba's generic
    x86-64 CPU (SSE2, no AVX).  The Started's value is the project and the CompletedProcess.
    One build for the tests that each need a clean rebuild elsewhere (tests/test_module.py,
    the archive's verify and the generic CPU's bytes in tests/test_archive.py), in place of
    one clean rebuild each."""
    base = tmp_path_factory.mktemp("elsewhere")
    checkout = copy_workflow(base / "vivnes-checkout")  # no kernel cache: its compile jobs compile
    project = deployed_project(base / "my project", checkout)
    env = dict(os.environ, NUMBA_CPU_NAME="generic")
    cmd = [sys.executable, "-m", "snakemake", "-j2", "vivnes_all", "vivnes_absorbers"]
    return Started(lambda run: (project, run(cmd, cwd=project, env=env)), publish=publish)


def write_config(d, cfg):
    (d / "config").mkdir(exist_ok=True)
    (d / "config" / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))


def smk_cmd(d, *args):
    return [sys.executable, "-m", "snakemake", "-j2", "--directory", str(d),
            "--snakefile", str(d / "workflow" / "Snakefile"), *args]


def smk(d, *args, timeout: int | None = None):
    """``snakemake -j2 ... args`` in ``d``, its output captured (forked from a process that has
    imported Snakemake: :mod:`forkrun`); ``timeout`` [s] only guards against a hang."""
    return forkrun.run(smk_cmd(d, *args), timeout=timeout)


def planned(d, *args, target="all"):
    """{rule: count} of the jobs a dry run of ``target`` would execute."""
    r = smk(d, "-n", target, *args)
    assert r.returncode == 0, r.stdout + r.stderr
    jobs = {}
    m = re.search(r"Job stats:\n(.*?)\n\n", r.stdout + "\n\n", re.S)
    if m is None:
        assert "Nothing to be done" in r.stdout, r.stdout
        return jobs
    for line in m.group(1).splitlines()[2:]:
        name, count = line.split()
        if name != "total":
            jobs[name] = int(count)
    return jobs


def planned_after(d, edit, target="all"):
    """The jobs a dry run of ``target`` plans in ``d`` after ``edit(cfg)`` of the tiny config
    (then restored)."""
    cfg = tiny_config()
    edit(cfg)
    write_config(d, cfg)
    try:
        return planned(d, target=target)
    finally:
        write_config(d, tiny_config())


def outputs(d: Path) -> dict[str, bytes]:
    """Every final output (Parquet, CSV, Markdown, PDF) under results/, by relative path."""
    res = d / "results"
    return {str(p.relative_to(res)): p.read_bytes() for p in sorted(res.rglob("*"))
            if p.suffix in (".parquet", ".csv", ".md", ".pdf", ".png") and not p.name.startswith(".")}


def snapshot(d: Path) -> dict[str, tuple[bytes, int, int]]:
    """Every file under results/ (logs and hidden files included): bytes, mode, mtime."""
    res = d / "results"
    if not res.exists():
        return {}
    return {str(p.relative_to(res)): (p.read_bytes(), p.stat().st_mode, p.stat().st_mtime_ns)
            for p in sorted(res.rglob("*")) if p.is_file()}


def copy_run(src: Path, dst: Path) -> Path:
    """A copy of a workflow directory with its results and Snakemake's metadata (mtimes kept)."""
    shutil.copytree(src, dst, symlinks=True)
    return dst
