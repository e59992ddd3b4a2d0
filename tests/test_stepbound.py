"""Time steps the integrator cannot take (issue 38, item 7): the RK4 bound of docs/model.md
§7.5, refused in the config checks before any job and in ``vivnes simulate``, with an
explicit override that the outputs then name, and ``simulate --check`` at dt/2."""
import hashlib
import json
import math
import time

import numpy as np
import pytest

from vivnes import Parameters
from vivnes.config.checks import config_problems
from vivnes.io import read_metadata
from vivnes.present.reports import claims_markdown
from vivnes.config.checks import step_problems
from vivnes.model.stepbound import (RK4_IMAG_LIMIT, RK4_REAL_LIMIT, _R, dt_bound, frequency_error,
                              numerical_damping, override_note, time_scales)
from wfhelp import copy_workflow, smk, tiny_config


def test_the_rk4_stability_limits_and_the_leading_order_errors():
    assert abs(_R(1j * RK4_IMAG_LIMIT)) == pytest.approx(1.0, abs=1e-12)
    assert _R(-RK4_REAL_LIMIT) == pytest.approx(1.0, abs=1e-12) and abs(_R(-RK4_REAL_LIMIT - 1e-3)) > 1
    for y in (0.05, 0.1, 0.2):
        assert numerical_damping(y) == pytest.approx(y ** 5 / 144, rel=0.05)
        assert frequency_error(y) == pytest.approx(y ** 4 / 120, rel=0.05)


def _rk4_oscillator(w, zeta, dt, n):
    """x'' + 2 zeta w x' + w^2 x = 0 by classical RK4: the amplitude's decay rate [1/tau]."""
    def f(s):
        return np.array([s[1], -2 * zeta * w * s[1] - w * w * s[0]])
    s = np.array([1.0, 0.0])
    for _ in range(n):
        k1 = f(s)
        k2 = f(s + dt / 2 * k1)
        k3 = f(s + dt / 2 * k2)
        k4 = f(s + dt * k3)
        s = s + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    energy = s[1] ** 2 + (w * s[0]) ** 2  # w^2 x0^2 at the start
    return -math.log(energy / w ** 2) / 2 / (n * dt)


def test_at_the_bound_rk4_adds_rel_tol_times_the_structures_own_damping():
    """The bound's premise, measured: an undamped oscillation at the structure's frequency,
    integrated at the bound, decays at rel_tol x (zeta + c_d / 2) x its frequency."""
    p = Parameters(m_r=0.3, U=1.3)
    bound, why = dt_bound(p, 0.01)
    assert "structure" in why
    w = math.sqrt(1 + p.m_r)
    rate = _rk4_oscillator(w, 0.0, bound, 20000)
    assert rate == pytest.approx(0.01 * (p.zeta + p.c_d / 2) * w, rel=0.02)
    assert dt_bound(p, 0.04)[0] > bound  # a looser accuracy allows a larger step


def test_the_time_scales_name_the_wake_the_structure_and_the_nes():
    names = " ".join(n for n, *_ in time_scales(Parameters(m_r=0.3, U=1.3, zeta_theta=0.5)))
    assert "structure" in names and "Omega" in names and "zeta_theta" in names
    # a fast wake sets the bound: Omega grows with U
    assert "wake" in dt_bound(Parameters(m_r=0.01, U=6.0), 0.01)[1]
    # a strongly damped NES is a decay rate: stable up to 2.785 / (2 zeta_theta)
    assert dt_bound(Parameters(zeta_theta=2.0, r_r=0.1), 1.0)[0] <= RK4_REAL_LIMIT / 4.0 + 1e-12


def test_the_griffin_studys_cylinders_are_held_to_the_bound_too():
    cfg = tiny_config()
    assert step_problems(cfg) == []
    cfg["griffin"]["U_r"]["stop"] = 40.0  # the wake at U_r 40: Omega = 8, a bound of 0.089 at rel_tol 0.01
    (msg,) = step_problems(cfg)
    assert msg.startswith("run.dt = 0.1 is past the RK4 accuracy bound dtau <= 0.0891, set by the wake")
    assert "griffin.U_r.stop" in msg and "griffin (a bare cylinder)" in msg


def test_the_absorber_studys_bounds_are_held_to_the_bound_too():
    cfg = tiny_config()
    cfg["absorbers"]["bounds"]["rotational_nes"]["zeta_theta"] = [0.0, 20.0]  # 2 zeta_theta = 40
    (msg,) = step_problems(cfg)
    assert msg.startswith("run.dt = 0.1 is past the RK4 accuracy bound dtau <= 0.0696, set by the NES "
                          "damping")
    assert "absorbers.bounds.rotational_nes.zeta_theta[1]" in msg


def test_the_default_step_is_inside_the_bound_and_dt_2_is_not():
    cfg = tiny_config()
    assert config_problems(cfg) == []
    cfg["run"]["dt"] = 2.0
    problems = config_problems(cfg)
    assert len(problems) == 1, problems
    msg = problems[0]
    assert msg.startswith("run.dt = 2.0 is past the RK4 accuracy bound dtau <= ")
    assert "run.dt_override: true" in msg and "review.accuracy.rel_tol" in msg and "§7.5" in msg
    cfg["run"]["dt_override"] = True
    assert config_problems(cfg) == [] and step_problems(cfg) == []


def test_the_claims_report_names_the_override():
    import pandas as pd

    note = override_note({"dt": 2.0, "dt_override": True})
    assert "run.dt = 2" in note and "run.dt_override: true" in note
    assert override_note({"dt": 0.1}) == ""
    t = pd.DataFrame({"claim": ["c"], "where": ["w"], "evidence": ["e"], "rule": ["r"],
                      "verdict": ["partly"]})
    assert note in claims_markdown(t, 0.05, note) and "dt_override" not in claims_markdown(t, 0.05)


def _hashes(root):
    return {p: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.mark.slow
def test_the_workflow_refuses_dt_2_before_any_job_and_keeps_the_results(tmp_path):
    cfg = tiny_config()
    cfg["run"]["dt"] = 2.0
    d = copy_workflow(tmp_path, cfg)
    (d / "results" / "tables").mkdir(parents=True)
    (d / "results" / "claims.md").write_text("earlier claims\n")
    (d / "results" / "tables" / "claims.csv").write_text("claim,verdict\n")
    before = _hashes(d / "results")
    t = time.perf_counter()
    r = smk(d, "-n", "all", timeout=120)
    text = r.stdout + r.stderr
    assert r.returncode != 0 and "run.dt = 2.0 is past the RK4 accuracy bound" in text, text[-2000:]
    assert "Traceback" not in text and time.perf_counter() - t < 60  # a guard against a hang
    assert _hashes(d / "results") == before


def test_cli_refuses_a_step_past_the_bound_in_one_line(tmp_path, vivnes_cli):
    out = tmp_path / "x.parquet"
    r = vivnes_cli("simulate", "--U", "1.35", "--dt", "2", "--out", str(out))
    assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
    assert "--dt = 2 is past the RK4 accuracy bound" in r.stderr and "--dt-override" in r.stderr
    assert not out.exists()


def test_cli_override_is_named_in_the_json_and_the_file(tmp_path, vivnes_cli):
    out = tmp_path / "x.parquet"
    r = vivnes_cli("simulate", "--U", "1.35", "--dt", "0.5", "--tau-end", "100", "--tau-permanent", "50",
                   "--dt-override", "--out", str(out))
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)
    assert res["dt_override"] is True and res["dt_bound"] < 0.5
    assert read_metadata(out)["dt_override"] is True


def test_cli_check_reruns_at_half_the_step_and_states_the_difference(tmp_path, vivnes_cli):
    out = tmp_path / "x.parquet"
    r = vivnes_cli("simulate", "--U", "1.35", "--dt", "0.1", "--tau-end", "200", "--tau-permanent", "100",
                   "--check", "--out", str(out))
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)
    assert res["check_dt"] == 0.05 and "dt_override" not in res
    assert res["check_dA"] == pytest.approx(abs(res["check_A"] - res["A"]) / res["check_A"])
    assert res["check"].startswith("at dt/2 = 0.05: A ") and "relative difference" in res["check"]


@pytest.mark.slow
def test_under_the_override_the_workflow_plans_and_says_so(tmp_path):
    cfg = tiny_config()
    cfg["run"].update(dt=2.0, dt_override=True)
    d = copy_workflow(tmp_path, cfg)
    r = smk(d, "-n", "all", timeout=120)
    assert r.returncode == 0, (r.stdout + r.stderr)[-2000:]
    assert "run.dt = 2.0 runs under run.dt_override: true" in r.stderr
