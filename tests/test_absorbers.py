"""The two translational absorbers (linear TMD, cubic NES; docs/model.md §16) through the
one RK4 kernel and the DOP853 reference: conservation, the TMD's linear modes, DOP853,
the shared locked baseline, the energy balance, batching across absorbers."""
import numpy as np
import pytest

from vivnes import Parameters, simulate
from vivnes.study.cases import run_with_baseline
from vivnes.numerics.dop853 import simulate_dop853
from vivnes.study.metrics import energy_series, springs, summarize
from vivnes.model.params import ParameterError
from vivnes.analysis.regimes import classify

TMD = dict(absorber="tmd", f=0.95, zeta_a=0.17)
CUBIC = dict(absorber="cubic", zeta_a=0.1, kappa=2.0)
WAKE_OFF = dict(zeta=0.0, rho=0.0, A0=0.0)  # rho = 0: c_d = c_l = 0; A0 = 0: q decoupled


@pytest.mark.parametrize("kind", [TMD, CUBIC], ids=["tmd", "cubic"])
def test_energy_conserved_in_conservative_limit(kind):
    p = Parameters(**WAKE_OFF, **{**kind, "zeta_a": 0.0}, m_r=0.2, U=1.3, eta0=0.3, xi0=-0.2,
                   xi_dot0=0.5, tau_end=200.0, tau_permanent=0.0, dt=0.01)
    r = simulate(p, record=True)
    E = energy_series(r.states[0], p.a, p.r_r, springs(p))["E"]
    assert np.abs(E - E[0]).max() / E[0] < 1e-7
    # the absorber really moves, and with its damper on the same start loses energy
    assert np.ptp(r.states[0][:, 2]) > 0.1
    r = simulate(p.replace(zeta_a=0.05), record=True)
    E2 = energy_series(r.states[0], p.a, p.r_r, springs(p))["E"]
    assert E2[-1] < 0.9 * E2[0]


def test_tmd_free_vibration_matches_the_eigenvalues_of_its_linear_system():
    """Wake off, the TMD is linear: x = (eta, xi), M x'' + C x' + K x = 0 with
    M = [[1, a], [1, 1]], C = diag(2 zeta, 2 zeta_a f), K = diag(1, f^2).  The RK4
    trajectory is the sum of the four modes exp(lambda t) of its 4x4 first-order matrix."""
    p = Parameters(**{**WAKE_OFF, "zeta": 0.01}, **TMD, m_r=0.1, U=1.0, eta0=0.05, xi0=0.02,
                   tau_end=60.0, tau_permanent=0.0, dt=0.01)
    a, f, za = p.a, p.f, p.zeta_a
    M = np.array([[1.0, a], [1.0, 1.0]])
    C = np.diag([2 * p.zeta, 2 * za * f])
    K = np.diag([1.0, f * f])
    Mi = np.linalg.inv(M)
    Asys = np.block([[np.zeros((2, 2)), np.eye(2)], [-Mi @ K, -Mi @ C]])
    lam, V = np.linalg.eig(Asys)
    # two damped modes, frequencies either side of 1 (the TMD splits the resonance)
    freqs = np.sort(np.abs(lam.imag))[::2]
    assert freqs[0] < 1.0 < freqs[1] and (lam.real < 0).all()
    r = simulate(p, record=True)
    x0 = np.array([p.eta0, p.xi0, p.eta_dot0, p.xi_dot0])
    coef = np.linalg.solve(V, x0)
    exact = ((V * coef) @ np.exp(np.outer(lam, r.tau))).real  # (4, n): eta, xi, eta', xi'
    got = r.states[0][:, [0, 2, 1, 3]].T
    np.testing.assert_allclose(got, exact, rtol=0, atol=1e-8 * np.abs(x0).max())


@pytest.mark.parametrize("kind, U", [(TMD, 1.3), (CUBIC, 1.4)], ids=["tmd", "cubic"])
def test_agrees_with_dop853_on_a_periodic_point(kind, U):
    p = Parameters(**kind, m_r=0.1, U=U, tau_end=600.0, tau_permanent=300.0, dt=0.05)
    rk, ref = simulate(p, lyapunov=True), simulate_dop853(p)
    assert abs(rk.lyapunov[0]) < 0.01  # a periodic point
    for name in ("A", "E_LO", "E_NES", "dissipated", "fluid_work", "peak_max"):
        np.testing.assert_allclose(getattr(rk, name), getattr(ref, name), rtol=1e-5, err_msg=name)


def test_a_locked_absorber_of_any_kind_is_the_same_baseline_bit_for_bit():
    base = Parameters(m_r=0.15, U=1.35, tau_end=300.0, tau_permanent=150.0)
    designs = [base, base.replace(**TMD), base.replace(**CUBIC)]
    cr = run_with_baseline(designs)
    assert len(cr.lo) == 1 and (cr.lo_index == 0).all()  # one shared baseline run
    lo = simulate(designs, locked=True)
    for name in ("A", "E_LO", "E_NES", "E", "peaks", "fluid_work", "final_state"):
        v = getattr(lo, name)
        for i in (1, 2):
            np.testing.assert_array_equal(v[i][np.r_[0, 1, 4, 5]] if name == "final_state" else v[i],
                                          v[0][np.r_[0, 1, 4, 5]] if name == "final_state" else v[0])
    assert (lo.dissipated == 0.0).all()
    # and a free absorber changes the response (the test above can fail)
    assert not np.allclose(cr.nes.A, cr.A_LO)


@pytest.mark.parametrize("kind", [TMD, CUBIC, {}], ids=["tmd", "cubic", "rotational"])
def test_dissipated_energy_matches_the_recorded_series(kind):
    p = Parameters(**kind, m_r=0.1, U=1.3, tau_end=400.0, tau_permanent=200.0)
    r = simulate(p, record=True)
    ref = summarize(r.tau, r.states[0], p)
    for name in ("dissipated", "fluid_work", "dissipated_share", "A", "E_NES"):
        assert getattr(r, name)[0] == pytest.approx(ref[name], rel=1e-12), name
    # the balance: the fluid's work goes to the two dampers and the change of energy
    s = r.states[0][r.tau >= p.tau_permanent]
    structural = p.dt * np.sum(2 * p.zeta * s[:, 1] ** 2)
    E = energy_series(s, p.a, p.r_r, springs(p))["E"]
    balance = r.fluid_work[0] - r.dissipated[0] - structural - (E[-1] - E[0])
    assert abs(balance) < 0.02 * r.fluid_work[0]
    assert 0 < r.dissipated_share[0] < 100


def test_dop853_dissipation_matches_rk4():
    p = Parameters(**TMD, m_r=0.1, U=1.3, tau_end=400.0, tau_permanent=200.0)
    a, b = simulate(p), simulate_dop853(p)
    assert a.dissipated_share[0] == pytest.approx(b.dissipated_share[0], rel=1e-5)


def test_batched_equals_one_at_a_time_bit_for_bit_mixing_absorbers():
    base = Parameters(m_r=0.1, tau_end=200.0, tau_permanent=100.0)
    ps = [base.replace(U=1.3, **TMD), base.replace(U=1.5), base.replace(U=1.4, **CUBIC),
          base.replace(U=1.2, f=1.05, zeta_a=0.05, absorber="tmd"), base.replace(U=1.35, **CUBIC),
          base.replace(U=1.25)]
    locked = [False, False, False, True, False, True]
    for integrate, kw in ((simulate, dict(lyapunov=True)), (simulate_dop853, {})):
        together = integrate(ps, locked=locked, **kw)
        for i, p in enumerate(ps):
            alone = integrate(p, locked=locked[i], **kw)
            for name in ("A", "E_NES", "dissipated", "fluid_work", "peaks", "final_state", "lyapunov",
                         "theta_min", "n_peaks"):
                np.testing.assert_array_equal(getattr(together, name)[i], getattr(alone, name)[0],
                                              err_msg=f"{integrate.__name__} row {i} {name}")


def test_translational_rows_are_never_rotation_and_lock_only_when_locked():
    """Revolutions and theta's range mean nothing for xi: a fast-moving cubic NES whose
    xi drifts is not a rotation, and a tiny xi range is not 'locked'."""
    fake = dict(blew_up=[False] * 3, locked=[False, False, True], lyapunov=[0.0, 0.0, np.nan],
                theta_min=[0.0, 0.0, 0.0], theta_max=[0.05, 20.0, 0.0], theta_dot_mean=[1.0, 1.0, 0.0],
                theta_dot_std=[0.01, 0.01, 0.0], revolutions=[3.0, 3.0, 0.0],
                peak_min=[0.1, 0.1, 0.1], peak_max=[0.1, 0.1, 0.1])
    assert list(classify(fake, absorber="cubic")) == ["periodic", "periodic", "locked"]
    assert list(classify(fake)) == ["locked", "rotation", "locked"]
    fake.update(peak_min=[0.02] * 3, peak_max=[0.1] * 3)
    assert list(classify(fake, absorber=["tmd", "cubic", "tmd"])) == ["SMR", "SMR", "locked"]


def test_an_absorber_needs_its_own_parameters():
    with pytest.raises(ParameterError, match=r"^f \(allowed: > 0\) is required"):
        Parameters(absorber="tmd", zeta_a=0.1)
    with pytest.raises(ParameterError, match=r"kappa \(allowed: >= 0\) is required"):
        Parameters(absorber="cubic", zeta_a=0.1)
    with pytest.raises(ParameterError, match="not an absorber"):
        Parameters(absorber="pendulum")
    with pytest.raises(ParameterError, match="f = -1"):
        Parameters(absorber="tmd", f=-1.0, zeta_a=0.1)
    p = Parameters(**TMD)
    assert p.initial_state[2:4] == (0.0, 0.0)  # xi0, xi_dot0, not theta0
    assert p.replace(absorber="rotational").initial_state[2] == Parameters().theta0


def test_case_table_carries_the_energy_flow_on_request():
    base = Parameters(m_r=0.1, U=1.3, tau_end=40.0, tau_permanent=20.0)
    cr = run_with_baseline([base, base.replace(**TMD)], lyapunov=False)
    assert "dissipated_share" not in cr.table().columns  # the paper's tables as they were
    t = cr.table(energy_flow=True)
    assert list(t.absorber) == ["rotational", "tmd"] and t.f[1] == 0.95
    np.testing.assert_array_equal(t.dissipated_share, cr.nes.dissipated_share)


def test_cli_simulates_a_tmd_and_names_the_flag_it_misses(tmp_path, capsys):
    import json

    from vivnes.cli import main
    out = tmp_path / "tmd.parquet"
    args = ["simulate", "--absorber", "tmd", "--m-r", "0.1", "--f", "0.95", "--zeta-a", "0.17",
            "--U", "1.3", "--tau-end", "40", "--tau-permanent", "20", "--out", str(out)]
    assert main(args) == 0
    rec = json.loads(capsys.readouterr().out)
    assert rec["absorber"] == "tmd" and rec["f"] == 0.95 and "r_r" not in rec and out.exists()
    assert main(args[:5] + args[7:]) == 2  # no --f
    assert "--f (allowed: > 0) is required" in capsys.readouterr().err
    assert main(["simulate", "--absorber", "pendulum", "--out", str(out)]) == 2
    assert "--absorber = 'pendulum'" in capsys.readouterr().err
