import json
import subprocess
import sys

import pandas as pd
import pytest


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
