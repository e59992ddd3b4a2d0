"""Helpers for the workflow tests: a copy of the workflow, a tiny config, Snakemake runs."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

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


def built_tiny(tmp_path_factory, name: str) -> Path:
    """A copy of the workflow with the tiny config, ``snakemake all`` run once in it.  Its
    compile jobs load the kernels this process compiled (:func:`compile_here`, copied in),
    so that the session compiles them once; a clean rebuild that compiles from an empty
    cache is :func:`built_elsewhere`'s."""
    compile_here()
    d = copy_workflow(tmp_path_factory.mktemp(name), kernels=REPO)
    r = smk(d, "all")
    assert r.returncode == 0, r.stdout + r.stderr
    return d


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


def built_elsewhere(tmp_path_factory):
    """The tiny config's ``all`` and ``absorbers`` built a second time, from scratch, as unlike
    the session's build as one run can be: by a project that uses a fresh copy of the workflow
    as a module (a space in its path), and with no kernel cache, compiled for numba's generic
    x86-64 CPU (SSE2, no AVX).  Returns the project and the CompletedProcess.  One build
    for the tests that each need a clean rebuild elsewhere (tests/test_module.py, the
    archive's verify and the generic CPU's bytes in tests/test_archive.py), in place of one
    clean rebuild each."""
    base = tmp_path_factory.mktemp("elsewhere")
    checkout = copy_workflow(base / "vivnes-checkout")  # no kernel cache: its compile jobs compile
    project = deployed_project(base / "my project", checkout)
    env = dict(os.environ, NUMBA_CPU_NAME="generic")
    r = subprocess.run([sys.executable, "-m", "snakemake", "-j2", "vivnes_all", "vivnes_absorbers"],
                       cwd=project, capture_output=True, text=True, env=env)
    return project, r


def write_config(d, cfg):
    (d / "config").mkdir(exist_ok=True)
    (d / "config" / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))


def smk_cmd(d, *args):
    return [sys.executable, "-m", "snakemake", "-j2", "--directory", str(d),
            "--snakefile", str(d / "workflow" / "Snakefile"), *args]


def smk(d, *args):
    return subprocess.run(smk_cmd(d, *args), capture_output=True, text=True)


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


def planned_after(d, edit):
    """The jobs a dry run plans in ``d`` after ``edit(cfg)`` of the tiny config (then restored)."""
    cfg = tiny_config()
    edit(cfg)
    write_config(d, cfg)
    try:
        return planned(d)
    finally:
        write_config(d, tiny_config())


def outputs(d: Path) -> dict[str, bytes]:
    """Every final output (Parquet, CSV, Markdown, PDF) under results/, by relative path."""
    res = d / "results"
    return {str(p.relative_to(res)): p.read_bytes() for p in sorted(res.rglob("*"))
            if p.suffix in (".parquet", ".csv", ".md", ".pdf", ".png") and not p.name.startswith(".")}


def smk_umask(d, umask, *args):
    """:func:`smk` with the given umask in the Snakemake process (and so its jobs)."""
    import os

    return subprocess.run(smk_cmd(d, *args), capture_output=True, text=True,
                          preexec_fn=lambda: os.umask(umask))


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
