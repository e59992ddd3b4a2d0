"""Helpers for the workflow tests: a copy of the workflow, a tiny config, Snakemake runs."""
import re
import shutil
import subprocess
import sys
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]


def tiny_config():
    cfg = yaml.safe_load((REPO / "config.yaml").read_text())
    cfg.pop("variants", None)  # tests/test_variants.py adds its own
    cfg["run"].update(tau_end=60.0, tau_permanent=30.0)
    cfg["regimes"]["scan_U"] = {"start": 1.2, "stop": 1.6, "n": 4}
    for sw in cfg["sweeps"].values():
        sw["values"] = sw["values"][:2]
        sw["U"] = {"start": 1.2, "stop": 1.6, "n": 6}
    pso = cfg["pso"]
    pso.update(n_particles=4, iterations=3, landscape={"n_m_r": 3, "n_r_r": 3},
               fig10_U={"start": 1.2, "stop": 1.6, "n": 4})
    pso["flows"]["band"]["n"] = 3
    cfg["maps"]["points_per_job"] = 5  # 12 points per map: 3 shards
    for m in ("rr", "mr"):
        cfg["maps"][m]["values"]["n"] = 3
        cfg["maps"][m]["U"] = {"start": 1.2, "stop": 1.6, "n": 4}
    cfg["basins"].update(points_per_job=4, theta0_n=4, theta_dot0={"start": -1.0, "stop": 1.0, "n": 3})
    cfg["hysteresis"]["U"] = {"start": 1.2, "stop": 1.6, "n": 4}
    cfg["frequency"].update(U={"start": 1.2, "stop": 1.6, "n": 4}, welch={"window": "hann", "nperseg": 128})
    cfg["absorbers"].update(m_r=[0.05, 0.2], detune=[-0.1, 0.2], landscape_n=3, figure_m_r=0.2,
                            variants=[], wide={"mode": "band", "Omega_lo": 0.6, "Omega_hi": 1.6, "n": 5})
    return cfg


def copy_workflow(d: Path, cfg: dict | None = None, kernels: Path | None = None) -> Path:
    """Snakefile, workflow/ and the library's source (the declared inputs) in ``d``,
    with ``cfg`` (default: the tiny config) as its config.yaml.  Without ``kernels`` the
    copy has no numba cache (a clean clone: its compile jobs compile); with a built
    workflow directory there, its cache is copied in and the compile jobs load it."""
    shutil.copy(REPO / "Snakefile", d)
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
    (d / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))


def smk_cmd(d, *args):
    return [sys.executable, "-m", "snakemake", "-j2", "--directory", str(d),
            "--snakefile", str(d / "Snakefile"), *args]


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
