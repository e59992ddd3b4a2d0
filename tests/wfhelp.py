"""Helpers for the workflow tests: a copy of the workflow, a tiny config, Snakemake runs."""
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


def built_tiny(tmp_path_factory, name: str) -> Path:
    """A copy of the workflow with the tiny config, ``snakemake all`` run once in it."""
    d = copy_workflow(tmp_path_factory.mktemp(name))
    r = smk(d, "all")
    assert r.returncode == 0, r.stdout + r.stderr
    return d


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
