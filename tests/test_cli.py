import json

import pandas as pd
import pytest

from vivnes.io import read_metadata, read_parquet


def test_simulate_writes_parquet_and_json(tmp_path, vivnes_cli):
    out = tmp_path / "run.parquet"
    r = vivnes_cli("simulate", "--m-r", "0.1", "--r-r", "0.05", "--zeta-theta", "0.05", "--U", "1.35",
                   "--tau-end", "300", "--tau-permanent", "150", "--out", str(out))
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)
    for key in ("A", "A_LO", "S", "regime", "E_LO", "E_NES", "E", "nes_share", "U", "Omega", "D",
                "m_r", "r_r", "zeta_theta", "dt", "tau_end", "tau_permanent", "c_l", "c_d"):
        assert key in res
    assert res["S"] == pytest.approx(1 - res["A"] / res["A_LO"])
    df = pd.read_parquet(out)
    assert list(df.columns[:7]) == ["tau", "eta", "eta_dot", "theta", "theta_dot", "q", "q_dot"]
    assert {"E_LO", "E_NES", "E", "nes_share"} <= set(df.columns)
    assert len(df) == 3001 and df.tau.iloc[-1] == pytest.approx(300.0)


def test_baseline_keeps_theta_frozen(tmp_path, vivnes_cli):
    out = tmp_path / "lo.parquet"
    r = vivnes_cli("simulate", "--baseline", "--tau-end", "300", "--tau-permanent", "150", "--out", str(out))
    assert r.returncode == 0, r.stderr
    df = pd.read_parquet(out)
    assert (df.theta == df.theta.iloc[0]).all() and (df.theta_dot == 0).all()
    res = json.loads(r.stdout)
    assert res["A"] == res["A_LO"] and res["S"] == 0.0


@pytest.mark.parametrize("args, word", [
    (["--r-r", "0"], "--r-r"), (["--r-r", "-1"], "--r-r"), (["--m-r", "-0.1"], "--m-r"),
    (["--dt", "0"], "--dt"), (["--U", "nan"], "--U"), (["--dt", "abc"], "--dt"),
    # a flag twice kept the last value; an initial state past the trusted range "diverged" (rc 0)
    (["--U", "1.35", "--U", "1.4"], "--U given twice"), (["--theta0", "1e300"], "--theta0 = 1e+300"),
    (["--absorber", "tmd", "--f", "1", "--zeta-a", "0.05", "--xi0=-2e6"], "--xi0 = -2000000.0"),
])
def test_bad_input_one_line_no_output(tmp_path, vivnes_cli, args, word):
    out = tmp_path / "x.parquet"
    r = vivnes_cli("simulate", *args, "--out", str(out))
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and word in r.stderr and "Traceback" not in r.stderr
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_unwritable_out(tmp_path, vivnes_cli):
    r = vivnes_cli("simulate", "--out", str(tmp_path / "missing" / "x.parquet"))
    assert r.returncode == 2 and "--out" in r.stderr and r.stderr.count("\n") == 1


def test_a_255_character_out_name_is_written(tmp_path, vivnes_cli):
    out = tmp_path / ("a" * 247 + ".parquet")
    assert len(out.name) == 255
    r = vivnes_cli("simulate", "--tau-end", "40", "--tau-permanent", "20", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert read_parquet(out).tau.iloc[-1] == pytest.approx(40.0)
    assert [p.name for p in tmp_path.iterdir()] == [out.name]  # no temporary file left


@pytest.mark.parametrize("out, word", [("", "empty"), ("newname/", "names a directory"),
                                       ("newname/.", "names a directory")])
def test_out_naming_no_file_is_refused(tmp_path, monkeypatch, vivnes_cli, out, word):
    monkeypatch.chdir(tmp_path)
    r = vivnes_cli("simulate", "--tau-end", "40", "--tau-permanent", "20", "--out", out)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--out" in r.stderr, r.stderr
    assert word in r.stderr and "is a directory" not in r.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("flag, text", [("--U", "1_3"), ("--m-r", "0_1"), ("--max-memory-gib", "1_0")])
def test_numbers_with_underscores_are_refused(tmp_path, vivnes_cli, flag, text):
    out = tmp_path / "x.parquet"
    r = vivnes_cli("simulate", flag, text, "--out", str(out))
    assert r.returncode == 2 and flag in r.stderr and text in r.stderr, r.stderr
    assert r.stderr.count("\n") == 1 and not out.exists()


def test_version_is_the_package_version_even_when_not_installed(monkeypatch, capsys):
    import importlib.metadata

    import vivnes
    from vivnes.cli import build_parser

    def missing(name):
        raise importlib.metadata.PackageNotFoundError(name)

    monkeypatch.setattr(importlib.metadata, "version", missing)
    with pytest.raises(SystemExit):
        build_parser().parse_args(["--version"])
    out = capsys.readouterr().out.strip()
    assert out.startswith(f"vivnes {vivnes.__version__} (library: ") and vivnes.__version__ == "0+unknown"


@pytest.mark.parametrize("params, words", [
    ("[Parameters(), {'m_r': 0.1}]", ["params[1]", "dict", "Parameters"]),
    ("'1.3'", ["str", "Parameters"]),
    ("1.3", ["float", "Parameters"]),
    ("{'m_r': 0.1}", ["dict", "Parameters"]),
    ("[Parameters(), Parameters(), None]", ["params[2]", "NoneType"]),
])
def test_simulate_names_what_is_not_parameters(params, words):
    from vivnes import Parameters, simulate  # noqa: F401  (used by eval)

    with pytest.raises(TypeError) as err:
        simulate(eval(params))
    for w in words:
        assert w in str(err.value), str(err.value)


@pytest.fixture(scope="module")
def short_run(tmp_path_factory, vivnes_cli):
    """A short `simulate` output and its JSON (chaotic design, tau 0-40)."""
    out = tmp_path_factory.mktemp("run") / "run.parquet"
    r = vivnes_cli("simulate", "--m-r", "0.1", "--r-r", "0.05", "--zeta-theta", "0.05", "--tau-end", "40",
                   "--tau-permanent", "20", "--out", str(out))
    assert r.returncode == 0, r.stderr
    return out, json.loads(r.stdout)


def test_simulate_records_the_baseline_the_figure_needs(short_run):
    out, res = short_run
    df = read_parquet(out)
    assert "eta_LO" in df.columns and not (df.eta_LO == df.eta).all()
    assert df.eta_LO.iloc[0] == df.eta.iloc[0]  # the same start, then the NES makes them differ
    # A_LO is the baseline's amplitude: sqrt(2) std of eta_LO over the permanent regime
    perm = df.eta_LO[df.tau >= res["tau_permanent"]]
    assert res["A_LO"] == pytest.approx(2 ** 0.5 * perm.std(ddof=0), rel=1e-3)
    meta = read_metadata(out)
    assert meta == res  # the file's metadata is the printed JSON


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_plot_writes_a_valid_pdf_and_png(short_run, tmp_path, vivnes_cli):
    out, _ = short_run
    pdf = tmp_path / "fig.pdf"
    r = vivnes_cli("plot", str(out), "-o", str(pdf))
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == [str(pdf), str(tmp_path / "fig.png")]
    data = pdf.read_bytes()
    assert data.startswith(b"%PDF") and b"%%EOF" in data[-32:]
    png = (tmp_path / "fig.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 20_000  # three panels drawn


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_plot_without_o_writes_into_the_current_directory(short_run, tmp_path, vivnes_cli, monkeypatch):
    out, _ = short_run
    (tmp_path / "runs").mkdir()
    run_copy = tmp_path / "runs" / "mine.parquet"
    run_copy.write_bytes(out.read_bytes())
    monkeypatch.chdir(tmp_path)
    r = vivnes_cli("plot", str(run_copy))
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.pdf", "mine.png", "runs"]


def test_plot_of_a_file_without_the_baseline_is_one_line(short_run, tmp_path, vivnes_cli):
    """A time series without eta_LO (a vivnes Parquet file, but not a simulate output)."""
    from vivnes.io import write_parquet

    out, res = short_run
    old = tmp_path / "old.parquet"
    write_parquet(read_parquet(out).drop(columns="eta_LO"), old, metadata=res)
    r = vivnes_cli("plot", str(old), "-o", str(tmp_path / "x.pdf"))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "Traceback" not in r.stderr
    assert "eta_LO" in r.stderr and str(old) in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.parquet"]


@pytest.mark.parametrize("content, word", [(b"not parquet at all\n", "Parquet"), (None, "No such file")])
def test_plot_of_what_is_no_run_is_one_line(tmp_path, content, word, vivnes_cli):
    bad = tmp_path / "bad.parquet"
    if content is not None:
        bad.write_bytes(content)
    r = vivnes_cli("plot", str(bad))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and word in r.stderr, r.stderr
    assert "Traceback" not in r.stderr


def test_plot_refuses_an_output_that_is_not_pdf(short_run, tmp_path, vivnes_cli):
    out, _ = short_run
    r = vivnes_cli("plot", str(out), "-o", str(tmp_path / "fig.svg"))
    assert r.returncode == 2 and ".pdf" in r.stderr and r.stderr.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_every_number_in_the_json_has_its_unit(short_run):
    _, res = short_run
    units = res["units"]
    numbers = {k for k, v in res.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
    assert numbers <= set(units)
    assert units["nes_share"] == "%" and units["U"] == "m/s" and units["D"] == "m"
    assert units["omega0"] == units["omega"] == "rad/s" and units["lyapunov"] == "1/tau"
    assert units["A"] == units["S"] == units["m_r"] == "-"
    assert 0 <= res["nes_share"] <= 100  # a percentage, as its unit says


def test_units_refuse_a_number_they_do_not_know():
    from vivnes.present.design_plot import units

    with pytest.raises(KeyError):
        units({"A": 0.1, "not_a_quantity": 1.0})


def test_plot_never_overwrites_the_run_file(short_run, tmp_path, vivnes_cli):
    out, _ = short_run
    named_png = tmp_path / "run.png"  # a run file named as the figure's PNG would be
    named_png.write_bytes(out.read_bytes())
    r = vivnes_cli("plot", str(named_png), "-o", str(tmp_path / "run.pdf"))
    assert r.returncode == 2 and "overwrite" in r.stderr and r.stderr.count("\n") == 1
    assert named_png.read_bytes() == out.read_bytes() and not (tmp_path / "run.pdf").exists()


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_plot_of_a_translational_absorber_run_draws_it(tmp_path, vivnes_cli):
    out = tmp_path / "tmd.parquet"
    r = vivnes_cli("simulate", "--absorber", "tmd", "--m-r", "0.1", "--f", "0.95", "--zeta-a", "0.17",
                   "--U", "1.3", "--tau-end", "40", "--tau-permanent", "20", "--out", str(out))
    assert r.returncode == 0, r.stderr
    r = vivnes_cli("plot", str(out), "-o", str(tmp_path / "tmd.pdf"))
    assert r.returncode == 0 and r.stderr == "", r.stderr  # xi' and the TMD's share (test_cli_explore)
    assert (tmp_path / "tmd.pdf").is_file() and (tmp_path / "tmd.png").is_file()
