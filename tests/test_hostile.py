"""Hostile inputs: every check that can run before any job does, names the key path
and the allowed range, and a refused run changes nothing under results/.

The real outputs are built once (module fixture, tiny config); every refusal is a
Snakemake run on that directory whose results/ must stay byte for byte (and mode
and mtime) as it was.
"""
import json
import math
import os
import stat
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest
import yaml
from wfhelp import (REPO, copy_workflow, early, early_result, outputs, smk, smk_cmd, snapshot,
                    tiny_config, write_config)

from vivnes import ParameterError, Parameters

from vivnes.config import checks

from vivnes.config import settings
from vivnes.io import atomic_path, read_metadata
from vivnes.io.atomic import _host
from vivnes.study.maps import basin_points, basin_shard, linspace_at, map_points, map_shard

TARGETS = ["results/fig02.pdf", "results/fig03.pdf", "results/fig07.pdf",
           "results/data/sweeps/fig08/m_r=0.123457.parquet"]


def fixture_config():
    cfg = tiny_config()
    cfg["regimes"]["fig03"]["U"] = 50.0  # RK4 at dtau = 0.1 blows up: a regime example as data
    cfg["run"]["dt_override"] = True  # past the RK4 bound (docs/model.md §7.5), on purpose
    cfg["sweeps"]["fig08"]["values"] = [0.01, 0.123456789]  # a value the file name rounds
    return cfg


@early("tiny_build")
def _hostile_build(run, tiny_build, tmp):
    """The module's outputs, built in the background as soon as the session's build is."""
    d = copy_workflow(tmp, fixture_config(), kernels=tiny_build)
    return d, run(smk_cmd(d, *TARGETS), umask=0o022)


@pytest.fixture(scope="module")
def built(tmp_path_factory, tiny_build):
    d, r = early_result(_hostile_build, tmp_path_factory)
    assert r.returncode == 0, r.stderr[-3000:]
    return d


def validate_schema(cfg):
    from snakemake.utils import validate

    validate(cfg, str(REPO / "workflow/schemas/config.schema.yaml"))


def edited(edit):
    cfg = fixture_config()
    edit(cfg)
    return cfg


def refused(d, cfg=None, *args, text=None, raw=None, dry=True):
    """Run Snakemake on ``d`` with a bad config (``cfg`` dict, YAML ``text`` or ``raw``
    bytes), check it fails and changes nothing under results/, restore the config;
    return the combined output."""
    before = snapshot(d)
    good = (d / "config" / "config.yaml").read_bytes()
    try:
        if cfg is not None:
            write_config(d, cfg)
        elif text is not None:
            (d / "config" / "config.yaml").write_text(text)
        elif raw is not None:
            (d / "config" / "config.yaml").write_bytes(raw)
        r = smk(d, *(["-n"] if dry else []), *(args or ["all"]))
    finally:
        (d / "config" / "config.yaml").write_bytes(good)
    out = r.stdout + r.stderr
    assert r.returncode != 0, out[-2000:]
    assert snapshot(d) == before, "a refused run changed results/"
    assert "Traceback (most recent call last)" not in out, out[-3000:]
    return out


def yaml_text(cfg):
    return yaml.safe_dump(cfg, sort_keys=False)


# ---- 1. non-finite numbers, binary config, implausible derived quantities -----------

NONFINITE = [
    ("physics.m", lambda c: c["physics"].update(m=math.nan)),
    ("run.tau_end", lambda c: c["run"].update(tau_end=math.inf)),
    ("run.initial.eta0", lambda c: c["run"]["initial"].update(eta0=-math.inf)),
    ("regimes.fig04.U", lambda c: c["regimes"]["fig04"].update(U=math.nan)),
    ("pso.zeta_theta", lambda c: c["pso"].update(zeta_theta=math.nan)),
    ("pso.flows.band.Omega_hi", lambda c: c["pso"]["flows"]["band"].update(Omega_hi=math.inf)),
    ("plot.fontsize", lambda c: c["plot"].update(fontsize=math.nan)),
    ("sweeps.fig07.values[1]", lambda c: c["sweeps"]["fig07"]["values"].__setitem__(1, math.nan)),
    ("classifier.lyapunov_min", lambda c: c["classifier"].update(lyapunov_min=math.nan)),
]


@pytest.mark.parametrize("key, edit", NONFINITE, ids=[k for k, _ in NONFINITE])
def test_nonfinite_value_named_by_key_path(key, edit):
    assert f"{key}: must be a finite number" in "\n".join(checks.precheck_problems(edited(edit)))


@pytest.mark.slow
def test_nonfinite_values_refused_before_any_job(built):
    cfg = fixture_config()
    for _, edit in NONFINITE:
        edit(cfg)
    out = refused(built, cfg)
    for key, _ in NONFINITE:
        assert f"{key}: must be a finite number" in out, (key, out[-3000:])


@pytest.mark.slow
def test_nan_from_yaml_text_refused_even_on_a_real_run(built):
    # the repro: `.nan` typed into the file, then a real (not dry) run
    text = (built / "config" / "config.yaml").read_text().replace("  m: 0.044", "  m: .nan", 1)
    assert ".nan" in text
    out = refused(built, text=text, dry=False)
    assert "physics.m: must be a finite number, got nan" in out
    assert (built / "results/fig02.pdf").exists()


@pytest.mark.slow
def test_binary_config_is_one_clear_line(built):
    out = refused(built, raw=b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe junk")
    assert "config.yaml: not a UTF-8 text file" in out
    assert "UnicodeDecodeError" not in out


@pytest.mark.slow
def test_derived_quantities_refused_by_key_path(built):
    out = refused(built, edited(lambda c: c["physics"].update(omega0=1e-300)))
    assert "derived c_l" in out and "physics.omega0 = 1e-300" in out and "finite positive" in out


def test_every_configured_case_is_built_up_front():
    # a sweep value valid for the schema but not with the others: tau_end / dt steps
    cfg = fixture_config()
    cfg["review"]["accuracy"]["dt_fine"] = 1e-9
    msgs = checks.config_problems(cfg)
    assert any("review.accuracy.dt_fine" in m and "RK4 steps" in m for m in msgs), msgs
    cfg = fixture_config()
    cfg["physics"]["D"] = 1e-320  # omega_f = 2 pi St U / D overflows
    msgs = checks.config_problems(cfg)
    assert len(msgs) == 1 and "derived omega_f" in msgs[0] and "physics.D = 1e-320" in msgs[0], msgs


# ---- 2. `all` rebuilds a missing intermediate; stale temporary files -----------------


@pytest.mark.slow
def test_all_rebuilds_a_missing_intermediate(built, tmp_path):
    curve = built / "results/data/sweeps/fig07/r_r=0.05.parquet"
    assert "Nothing to be done" in smk(built, "-n", "results/fig07.pdf").stdout
    curve.rename(tmp_path / "aside.parquet")  # removed; put back (same mtime) afterwards
    try:
        r = smk(built, "-n", "all")
    finally:
        (tmp_path / "aside.parquet").rename(curve)
    assert r.returncode == 0, r.stderr[-2000:]
    # before: fig07.pdf is up to date, so `all` never rebuilt the missing curve
    assert "output: results/data/sweeps/fig07/r_r=0.05.parquet\n" in r.stdout


@pytest.mark.slow
def test_all_lists_every_declared_data_file(built):
    r = smk(built, "-n", "all")
    for f in ("results/data/maps/rr/chunk2.parquet", "results/data/basins/fig04/chunk1.parquet",
              "results/data/pso/omega1/landscape.parquet", "results/tables/claims.csv",
              "results/data/accuracy/fig10.parquet"):
        assert f in r.stdout, f


@pytest.mark.slow
def test_stale_temp_files_removed_at_the_next_run(built):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    host = _host()  # the host name as the writer records it
    res = built / "results"
    stale = res / f".fig10.pdf.{host}.{dead.pid}.0badf00d.tmp"
    legacy = res / ".fig09.pdf.abcd1234.tmp"  # the old mkstemp naming, hours old
    live = res / f".fig02.pdf.{host}.{os.getpid()}.0000beef.tmp"
    other = res / f".fig02.pdf.othernode.{dead.pid}.1111beef.tmp"
    for p in (stale, legacy, live, other):
        p.write_bytes(b"")
    os.utime(legacy, (time.time() - 7200, time.time() - 7200))
    assert not any(".tmp" in k for k in outputs(built))  # never counted as outputs
    try:
        r = smk(built, "results/data/sweeps/fig08/m_r=0.01.parquet")
        assert r.returncode == 0, r.stderr[-2000:]
        assert not stale.exists() and not legacy.exists()
        assert live.exists() and other.exists()  # a live writer's, another host's: left alone
    finally:
        for p in (stale, legacy, live, other):
            p.unlink(missing_ok=True)


# ---- 3. --out only to a regular file or a new path ---------------------------------


QUICK = ["--tau-end", "40", "--tau-permanent", "20"]


@pytest.mark.parametrize("kind", ["symlink", "directory", "fifo", "device", "dangling"])
def test_out_refuses_anything_but_a_regular_file(tmp_path, vivnes_cli, kind):
    target = tmp_path / "precious.txt"
    target.write_text("keep me")
    out = tmp_path / "out.parquet"
    if kind == "symlink":
        out.symlink_to(target)
    elif kind == "dangling":
        out.symlink_to(tmp_path / "nowhere")
    elif kind == "directory":
        out.mkdir()
    elif kind == "fifo":
        os.mkfifo(out)
    else:
        out = "/dev/null"
    r = vivnes_cli("simulate", *QUICK, "--out", str(out))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--out" in r.stderr, r.stderr
    assert "Traceback" not in r.stderr
    assert target.read_text() == "keep me"
    if kind == "device":
        assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    else:
        assert os.path.lexists(out) and not (tmp_path / "nowhere").exists()


def test_out_replaces_a_regular_file(tmp_path, vivnes_cli):
    out = tmp_path / "old.parquet"
    out.write_text("old")
    r = vivnes_cli("simulate", *QUICK, "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert pd.read_parquet(out).tau.iloc[-1] == pytest.approx(40.0)


# ---- 4. size guards ----------------------------------------------------------------


def test_shard_builds_only_its_own_points():
    for a, b, n in [(0.9, 2.0, 200), (0.05, 0.5, 40), (-2.0, 2.0, 7), (1.0, 1.0, 3), (0.3, 0.1, 5)]:
        assert np.array_equal(linspace_at(a, b, n, np.arange(n)), np.linspace(a, b, n))
    U, V = {"start": 0.9, "stop": 2.0, "n": 23}, {"start": 0.05, "stop": 0.5, "n": 7}
    full = map_points(np.linspace(0.9, 2.0, 23), "r_r", np.linspace(0.05, 0.5, 7), {"m_r": 0.3})
    TD = {"start": -2.0, "stop": 2.0, "n": 9}
    basins = basin_points(np.arange(5) * (2 * np.pi / 5), np.linspace(-2, 2, 9), {"m_r": 0.1})
    for k in range(4):  # chunk k of the whole grid: its rows k*size .. (k+1)*size - 1
        assert map_shard(U, "r_r", V, {"m_r": 0.3}, 50, k).equals(full.iloc[k * 50:(k + 1) * 50])
        assert basin_shard(5, TD, {"m_r": 0.1}, 12, k).equals(basins.iloc[k * 12:(k + 1) * 12])
    t = time.perf_counter()  # a 4e9-point map: the last shard, without the grid
    part = map_shard({"start": 0.9, "stop": 2.0, "n": 10 ** 8}, "r_r", V | {"n": 40}, {}, 2000,
                     2 * 10 ** 6 - 1)
    assert len(part) == 2000 and part.U.iloc[-1] == 2.0 and time.perf_counter() - t < 1.0


@pytest.mark.slow
def test_dry_run_of_a_large_map_takes_seconds(built, tmp_path):
    d = copy_workflow(tmp_path, edited(lambda c: (
        c["maps"].update(points_per_job=2000),
        c["maps"]["rr"]["U"].update(n=2000), c["maps"]["rr"]["values"].update(n=400))))
    t = time.perf_counter()
    r = smk(d, "-n", "all")
    took = time.perf_counter() - t
    assert r.returncode == 0, r.stderr[-2000:]
    assert "results/data/maps/rr/chunk399.parquet" in r.stdout
    assert "chunk400.parquet" not in r.stdout.replace("mr/chunk400", "")
    assert took < 60, f"dry run of 400 shards took {took:.0f} s"


SIZES = [
    (lambda c: c["maps"]["rr"]["U"].update(n=10_000_000), ["maps.rr", "30,000,000 points", "limits.points"]),
    (lambda c: c["run"].update(max_peaks=10 ** 9), ["run.max_peaks = 1,000,000,000", "GiB",
                                                     "limits.job_memory_gib"]),
    (lambda c: c["run"].update(tau_end=1e7), ["run.tau_end / run.dt", "GiB", "raise run.dt"]),
    (lambda c: (c["maps"].update(points_per_job=1), c["maps"]["rr"]["U"].update(n=5000)),
     ["15,000 jobs", "limits.jobs", "maps.points_per_job = 1"]),
    (lambda c: c.update(limits={"job_memory_gib": 0.0001}), ["limits.job_memory_gib", "0.0001 GiB"]),
]


@pytest.mark.parametrize("edit, words", SIZES, ids=["points", "max_peaks", "tau_end", "jobs", "custom-limit"])
@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_size_guards_give_the_estimate_and_the_key(edit, words):
    cfg = edited(edit)
    validate_schema(cfg)
    out = "\n".join(checks.config_problems(cfg))
    for w in words:
        assert w in out, (w, out)


@pytest.mark.slow
def test_size_guard_refuses_before_any_job(built):
    out = refused(built, edited(SIZES[1][0]), dry=False)
    assert "run.max_peaks = 1,000,000,000" in out and "limits.job_memory_gib" in out


@pytest.mark.parametrize("args, words", [
    (["--U", "1.35", "--tau-end", "1e7"], ["--tau-end", "GiB", "--max-memory-gib"]),
    (["--tau-end", "1e9"], ["--tau-end", "RK4 steps", "1e+09"]),
])
def test_cli_refuses_a_run_too_big(tmp_path, vivnes_cli, args, words):
    out = tmp_path / "x.parquet"
    r = vivnes_cli("simulate", *args, "--out", str(out))
    assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
    assert all(w in r.stderr for w in words), r.stderr
    assert not out.exists()


# ---- 5. outputs follow the umask ----------------------------------------------------


@pytest.mark.slow
def test_outputs_follow_the_umask(built, tmp_path):
    for rel in ("fig02.pdf", "data/regimes/fig02.parquet", "data/sweeps/fig07/r_r=0.05.parquet"):
        assert stat.S_IMODE((built / "results" / rel).stat().st_mode) == 0o644, rel
    old = os.umask(0o027)
    try:
        with atomic_path(tmp_path / "a.txt") as tmp:
            tmp.write_text("x")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.txt").stat().st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


# ---- 6. a regime example far outside the physical range; one that blows up -----------


@pytest.mark.slow
def test_implausible_flow_speed_is_refused(built):
    out = refused(built, edited(lambda c: c["regimes"]["fig02"].update(U=1000.0)), "results/fig02.pdf")
    assert "regimes.fig02.U = 1000.0 m/s is implausible" in out and "allowed: U <=" in out


@pytest.mark.slow
def test_blown_up_example_is_data_and_plotted(built):
    meta = read_metadata(built / "results/data/regimes/fig03.parquet")
    assert meta["blew_up"] is True and meta["tau_blowup"] > 0 and meta["regime"] == "diverged"
    assert math.isnan(meta["A"])
    assert (built / "results/fig03.pdf").read_bytes().startswith(b"%PDF")
    assert "blow-up at tau=" in (built / "results/logs/regime_example/fig03.log").read_text()


# ---- 7. the CLI: extreme finite values, flags in messages, --version -----------------


@pytest.mark.parametrize("args, flag", [
    (["--omega0", "1e-300"], "--omega0"), (["--dt", "1e-300"], "--dt"),
    (["--tau-end", "1e308", "--tau-permanent", "1e307"], "--tau-end"),
    (["--tau-end", "100", "--tau-permanent", "200"], "--tau-permanent"),
    (["--U", "inf"], "--U"), (["--D", "1e-320"], "--D"),
])
def test_cli_extreme_values_one_line_naming_the_flag(tmp_path, vivnes_cli, args, flag):
    out = tmp_path / "x.parquet"
    r = vivnes_cli("simulate", *args, "--out", str(out))
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr and flag in r.stderr, r.stderr
    assert "tau_end" not in r.stderr and not out.exists()


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_version():
    """The one test of `python -m vivnes` (and the installed script) as a process; the other
    tests of the command line call its entry point in the test process (conftest.vivnes_cli)."""
    from importlib.metadata import version

    script = os.path.join(os.path.dirname(sys.executable), "vivnes")
    cmds = [[sys.executable, "-m", "vivnes", "--version"]] + ([[script, "--version"]]
                                                              if os.path.exists(script) else [])
    for cmd in cmds:
        r = subprocess.run(cmd, capture_output=True, text=True)
        # the version, then the library loaded (an editable install may point at another clone)
        assert r.returncode == 0 and r.stdout.startswith(f"vivnes {version('vivnes')} (library: "), r


# ---- 8. sweep values: the configured value is simulated; no two values per name ------


@pytest.mark.slow
def test_curve_runs_at_the_configured_value(built):
    p = built / "results/data/sweeps/fig08/m_r=0.123457.parquet"
    assert read_metadata(p)["design"]["m_r"] == 0.123456789
    assert (pd.read_parquet(p).m_r == 0.123456789).all()


@pytest.mark.slow
def test_two_values_one_name_refused(built):
    out = refused(built, edited(lambda c: c["sweeps"]["fig07"].update(values=[0.1, 0.1000001])))
    assert "sweeps.fig07.values[0]" in out and "sweeps.fig07.values[1]" in out and "one curve" in out


def test_curve_values():
    sw = {"vary": "r_r", "values": [0.123456789, 0.5]}
    assert settings.curve_values(sw) == {"r_r=0.123457": 0.123456789, "r_r=0.5": 0.5}
    with pytest.raises(ValueError, match=r"sweeps.fig07.values\[0\].*values\[1\]"):
        settings.curve_values({"vary": "m_r", "values": [0.1, 0.1000001]}, "sweeps.fig07")


# ---- 9. classifier thresholds have bounds ----------------------------------------------


@pytest.mark.parametrize("key, value, word", [
    ("lyapunov_min", -1, "minimum"), ("lyapunov_min", 0, "minimum"), ("lyapunov_min", 5, "maximum"),
    ("smr_modulation_min", 2.0, "maximum"), ("rotation_cv_max", -0.1, "minimum"),
    ("locked_theta_range_max", 100.0, "maximum"),
])
def test_classifier_thresholds_bounded(key, value, word):
    with pytest.raises(Exception, match=word):
        validate_schema(edited(lambda c: c["classifier"].update({key: value})))


@pytest.mark.slow
def test_classifier_threshold_refused_before_any_job(built):
    out = refused(built, edited(lambda c: c["classifier"].update(lyapunov_min=-1)))
    assert "lyapunov_min" in out and "minimum of 0" in out and "classifier" in out, out[-2000:]


# ---- 10. odd targets and names --------------------------------------------------------


ODD_TARGETS = [
    ("results/fig99.pdf", ["no such figure fig99", "fig02"]),
    ("results/data/sweeps/fig07/r_r=-1.parquet",
     ["no such curve r_r=-1 in sweeps.fig07.values (configured: r_r=0.05, r_r=0.1)"]),
    ("results/data/sweeps/fig07/r_r=0.1000001.parquet", ["no such curve r_r=0.1000001"]),
    ("results/data/sweeps/fig10/XX.parquet", ["no such curve XX of fig10 in pso.criteria"]),
    ("results/data/accuracy/fig99.parquet", ["no such accuracy table fig99", "fig07, fig08, fig10"]),
    ("results/data/maps/rr/chunk99999.parquet", ["no such shard chunk99999 of maps.rr", "3 shards"]),
    ("results/data/basins/fig99/chunk0.parquet", ["no such basin fig99 in basins.cases"]),
    ("results/data/pso/nowhere/S.parquet", ["no such flow nowhere in pso.flows"]),
    ("results/data/regimes/fig09.parquet", ["no such regime example fig09 in regimes"]),
]


@pytest.mark.slow
def test_odd_targets_named_by_their_config_key(built):
    before = snapshot(built)
    r = smk(built, *[t for t, _ in ODD_TARGETS], "results/fig02.pdf")
    out = r.stdout + r.stderr
    assert r.returncode != 0, out[-2000:]
    for target, words in ODD_TARGETS:
        assert all(w in out for w in words), (target, out[-3000:])
    assert "results/fig02.pdf" not in out.split("Building DAG")[-1]  # a good target is not named
    assert snapshot(built) == before


@pytest.mark.slow
def test_unsafe_flow_name_refused(built):
    out = refused(built, edited(lambda c: c["pso"]["flows"].update({"a/b": {"mode": "omega1"}})))
    assert "pso.flows: 'a/b' is not a safe name" in out
    for name in ("..", ".hidden", "-x", "a b"):
        cfg = edited(lambda c: c["pso"]["flows"].update({name: {"mode": "omega1"}}))
        assert any(f"{name!r} is not a safe name" in m for m in checks.precheck_problems(cfg))


# ---- 11. YTE templating is refused before it runs ---------------------------------------


@pytest.mark.slow
def test_yte_config_refused_before_any_code_runs(built):
    marker = built / "PWNED"
    text = ("__use_yte__: true\n" + yaml_text(fixture_config())
            + f"x: ?__import__('os').system('touch {marker}')\n")
    out = refused(built, text=text)
    assert "__use_yte__" in out and "refused" in out and "plain data" in out
    assert not marker.exists()


@pytest.mark.slow
def test_yte_configfile_on_the_command_line_refused(built, tmp_path):
    # Snakemake reads --configfile files before the Snakefile runs: the run is refused, but
    # a template there has already been evaluated (documented; not preventable from the workflow)
    extra = tmp_path / "extra.yaml"
    extra.write_text("__use_yte__: true\nplot:\n  fontsize: 7.0\n")
    before = snapshot(built)
    r = smk(built, "-n", "all", "--configfile", str(extra))
    out = r.stdout + r.stderr
    assert r.returncode != 0 and "extra.yaml: line 1: __use_yte__" in out, out[-2000:]
    assert snapshot(built) == before


# ---- 12. numpy numbers are numbers ----------------------------------------------------------


@pytest.mark.parametrize("value", [np.int64(1), np.float32(0.25), np.float64(0.1), np.int8(2), 3])
def test_numpy_scalars_accepted(value):
    p = Parameters(m_r=value)
    assert type(p.m_r) is float and p.m_r == float(value)
    assert json.dumps(p.asdict())  # plain floats: JSON-ready


@pytest.mark.parametrize("value", [True, np.bool_(True), "0.1", None, np.float64("nan"), 10 ** 400])
def test_non_numbers_refused(value):
    with pytest.raises(ParameterError, match="m_r"):
        Parameters(m_r=value)
