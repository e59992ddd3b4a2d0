import json
import subprocess
import sys

import pandas as pd
import pytest

from vivnes.io import read_parquet


def run(*args):
    return subprocess.run([sys.executable, "-m", "vivnes", "simulate", *args],
                          capture_output=True, text=True)


def test_simulate_writes_parquet_and_json(tmp_path):
    out = tmp_path / "run.parquet"
    r = run("--m-r", "0.1", "--r-r", "0.05", "--zeta-theta", "0.05", "--U", "1.35",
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


def test_baseline_keeps_theta_frozen(tmp_path):
    out = tmp_path / "lo.parquet"
    r = run("--baseline", "--tau-end", "300", "--tau-permanent", "150", "--out", str(out))
    assert r.returncode == 0, r.stderr
    df = pd.read_parquet(out)
    assert (df.theta == df.theta.iloc[0]).all() and (df.theta_dot == 0).all()
    res = json.loads(r.stdout)
    assert res["A"] == res["A_LO"] and res["S"] == 0.0


@pytest.mark.parametrize("args, word", [
    (["--r-r", "0"], "--r-r"), (["--r-r", "-1"], "--r-r"), (["--m-r", "-0.1"], "--m-r"),
    (["--dt", "0"], "--dt"), (["--U", "nan"], "--U"), (["--dt", "abc"], "--dt"),
])
def test_bad_input_one_line_no_output(tmp_path, args, word):
    out = tmp_path / "x.parquet"
    r = run(*args, "--out", str(out))
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and word in r.stderr and "Traceback" not in r.stderr
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_unwritable_out(tmp_path):
    r = run("--out", str(tmp_path / "missing" / "x.parquet"))
    assert r.returncode == 2 and "--out" in r.stderr and r.stderr.count("\n") == 1


def test_a_255_character_out_name_is_written(tmp_path):
    out = tmp_path / ("a" * 247 + ".parquet")
    assert len(out.name) == 255
    r = run("--tau-end", "40", "--tau-permanent", "20", "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert read_parquet(out).tau.iloc[-1] == pytest.approx(40.0)
    assert [p.name for p in tmp_path.iterdir()] == [out.name]  # no temporary file left


@pytest.mark.parametrize("out, word", [("", "empty"), ("newname/", "names a directory"),
                                       ("newname/.", "names a directory")])
def test_out_naming_no_file_is_refused(tmp_path, out, word):
    r = subprocess.run([sys.executable, "-m", "vivnes", "simulate", "--tau-end", "40",
                        "--tau-permanent", "20", "--out", out], capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "--out" in r.stderr, r.stderr
    assert word in r.stderr and "is a directory" not in r.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("flag, text", [("--U", "1_3"), ("--m-r", "0_1"), ("--max-memory-gib", "1_0")])
def test_numbers_with_underscores_are_refused(tmp_path, flag, text):
    out = tmp_path / "x.parquet"
    r = run(flag, text, "--out", str(out))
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
    assert capsys.readouterr().out.strip() == f"vivnes {vivnes.__version__}" == "vivnes 0+unknown"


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
