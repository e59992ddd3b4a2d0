"""PSO of (m_r, r_r): cost functions, determinism, bounds, reported optimum."""

import numpy as np
import pytest

from vivnes import Parameters
from vivnes.study.metrics import summarize
from vivnes.study.objective import (CRITERIA, Flow, Objective, cost_nes_share, cost_S, cost_total_energy,
                                    landscape)
from vivnes.study.swarm import run_pso

SHORT = Parameters(tau_end=120.0, tau_permanent=60.0)
BOUNDS = {"m_r": (0.01, 0.3), "r_r": (0.05, 0.5)}
SWARM = dict(n_particles=6, iterations=4, c1=0.5, c2=0.3, w=0.9, seed=7, bounds=BOUNDS)


def constructed(a_eta, a_theta_dot, m_r=0.25, r_r=0.1):
    """eta = a sin(tau), theta = a_theta_dot * tau (steady rotation)."""
    p = Parameters(m_r=m_r, r_r=r_r)
    tau = np.arange(20001) * 0.1
    th = a_theta_dot * tau
    states = np.column_stack([a_eta * np.sin(tau), a_eta * np.cos(tau), th,
                              np.full_like(tau, a_theta_dot), 0 * tau, 0 * tau])
    return p, summarize(tau, states, p)


def test_cost_functions_against_hand_computed_values():
    # band of two points: eta amplitudes 0.2 and 0.4, NES still (theta' = 0)
    (p, s1), (_, s2) = constructed(0.2, 0.0), constructed(0.4, 0.0)
    a = p.a
    # E_LO = (1-a) eta'^2/2 + eta^2/2 averages to (1-a) A^2/4 + A^2/4; E_NES = a eta'^2/2 -> a A^2/4
    E = lambda A: (1 - a) * A ** 2 / 4 + A ** 2 / 4 + a * A ** 2 / 4  # noqa: E731
    E_band = np.array([[s1["E"], s2["E"]]])
    assert cost_total_energy(E_band)[0] == pytest.approx((E(0.2) + E(0.4)) / 2, rel=1e-3)
    # S over the band: 1 - mean(A) / mean(A_LO), A = sqrt(2) std = amplitude
    assert cost_S(np.array([[s1["A"], s2["A"]]]), np.array([[0.5, 0.7]]))[0] == \
        pytest.approx(-(1 - 0.3 / 0.6), rel=1e-3)
    # NES share with the NES still: E_NES / E = a eta'^2 / (eta'^2 + eta^2) -> mean a/2 ... in %
    share = np.array([[s1["nes_share"], s2["nes_share"]]])
    assert cost_nes_share(share)[0] == pytest.approx(-100 * a / 2, rel=1e-3)
    # with the NES spinning fast its share grows: the cost must move
    _, s3 = constructed(0.2, 2.0)
    assert cost_nes_share(np.array([[s3["nes_share"]]]))[0] < cost_nes_share(share)[0]


def test_flow_band_speeds_follow_each_design_resonance():
    f = Flow("band", 0.9, 1.1, 3)
    for m_r in (0.01, 0.3):
        p = [SHORT.replace(m_r=m_r, U=float(u)) for u in f.speeds(SHORT, m_r)]
        assert [q.Omega for q in p] == pytest.approx([0.9, 1.0, 1.1])
    assert Flow("omega1").n_flow == 1 and Flow("fixed_U", U=(1.2, 1.3)).n_flow == 2
    # a pso.flows entry as YAML gives it (U a list of ints and floats) makes the same Flow
    from_yaml = Flow(**{"mode": "fixed_U", "U": [1, 1.3]})
    assert from_yaml == Flow("fixed_U", U=(1.0, 1.3)) and from_yaml.U == (1.0, 1.3)
    assert hash(from_yaml) == hash(Flow("fixed_U", U=(1.0, 1.3)))


def test_swarm_is_deterministic_bounded_and_honest(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    obj = Objective(SHORT, 0.1, Flow("band", 0.9, 1.2, 3))
    a = run_pso(obj, "S", **SWARM)
    b = run_pso(Objective(SHORT, 0.1, Flow("band", 0.9, 1.2, 3)), "S", **SWARM)
    assert (a.best_m_r, a.best_r_r, a.best_cost) == (b.best_m_r, b.best_r_r, b.best_cost)
    assert a.history.equals(b.history)
    h = a.history
    assert h.m_r.between(*BOUNDS["m_r"]).all() and h.r_r.between(*BOUNDS["r_r"]).all()
    assert len(h) == SWARM["n_particles"] * SWARM["iterations"]
    fresh = Objective(SHORT, 0.1, Flow("band", 0.9, 1.2, 3)).cost("S", np.array([[a.best_m_r, a.best_r_r]]))
    assert fresh[0] == a.best_cost
    assert a.best_cost == h.cost.min() == h.best_cost.iloc[-1]
    assert not (tmp_path / "report.log").exists()
    # a different seed explores differently
    c = run_pso(Objective(SHORT, 0.1, Flow("band", 0.9, 1.2, 3)), "S", **{**SWARM, "seed": 8})
    assert not c.history.m_r.equals(a.history.m_r)


def test_swarm_leaves_numpy_global_state_alone():
    np.random.seed(123)
    expected = np.random.random()
    np.random.seed(123)
    run_pso(Objective(SHORT, 0.1, Flow("omega1")), "nes_share", **SWARM)
    assert np.random.random() == expected


def test_landscape_equals_pointwise_evaluation():
    obj = Objective(SHORT, 0.1, Flow("band", 0.9, 1.2, 3))
    grid = landscape(obj, np.array([0.05, 0.2]), np.array([0.05, 0.3, 0.5]))
    assert len(grid) == 6
    one = Objective(SHORT, 0.1, Flow("band", 0.9, 1.2, 3)).evaluate(0.2, 0.3).iloc[0]
    row = grid[(grid.m_r == 0.2) & (grid.r_r == 0.3)].iloc[0]
    for c in ("A", "A_LO", "S", "E", "nes_share", "cost_S"):
        assert row[c] == one[c]
    # the baselines were integrated once per (m_r, U): 2 m_r x 3 Omega
    assert obj.n_integrated == 6 * 3 + 2 * 3


def test_bounds_must_be_ordered():
    with pytest.raises(ValueError, match="ordered"):
        run_pso(Objective(SHORT, 0.1, Flow("omega1")), "S",
                **{**SWARM, "bounds": {"m_r": (0.3, 0.01), "r_r": (0.05, 0.5)}})


def test_evaluation_integrates_baselines_only_for_S():
    flow = Flow("band", 0.9, 1.2, 3)
    X = np.array([[0.05, 0.1], [0.2, 0.3], [0.05, 0.4]])  # two designs share m_r (and so U)
    full = Objective(SHORT, 0.1, flow).evaluate(X[:, 0], X[:, 1])
    for crit in ("total_energy", "nes_share"):
        obj = Objective(SHORT, 0.1, flow)
        c = obj.cost(crit, X)
        assert obj.n_integrated == 3 * 3  # the designs alone
        np.testing.assert_array_equal(c, full[f"cost_{crit}"].to_numpy())  # bit for bit
    obj = Objective(SHORT, 0.1, flow)
    np.testing.assert_array_equal(obj.cost("S", X), full["cost_S"].to_numpy())
    assert obj.n_integrated == 3 * 3 + 2 * 3  # baselines once per distinct (m_r, U)
    obj.cost("S", X)
    assert obj.n_integrated == 3 * 3 + 2 * 3  # cached: no design and no baseline twice
    ev = Objective(SHORT, 0.1, flow).evaluate(X[:, 0], X[:, 1], ("nes_share",))
    assert ev.A_LO.isna().all() and list(ev.filter(like="cost_").columns) == ["cost_nes_share"]


def test_a_revisited_design_costs_the_same_without_a_second_integration():
    """A swarm held at a bound revisits designs exactly: each distinct design is
    integrated once per Objective (at every flow point), in whatever batch it comes,
    and its cost is bit for bit the one a fresh Objective computes."""
    flow = Flow("band", 0.9, 1.2, 3)
    X = np.array([[0.05, 0.1], [0.2, 0.3]])
    again = np.array([[0.2, 0.3], [0.3, 0.05], [0.2, 0.3], [0.05, 0.1]])  # repeats, a new one, a repeat
    for crit in CRITERIA:
        obj = Objective(SHORT, 0.1, flow)
        first = obj.cost(crit, X)
        n_first = obj.n_integrated
        second = obj.cost(crit, again)
        # one new design (3 flow points), plus for S its 3 baselines (a new m_r)
        assert obj.n_integrated - n_first == (6 if crit == "S" else 3)
        fresh = Objective(SHORT, 0.1, flow).cost(crit, again)
        np.testing.assert_array_equal(second, fresh)
        np.testing.assert_array_equal(second[[0, 2, 3]], first[[1, 1, 0]])
    # the whole swarm: the history of one with the cache equals the costs evaluated afresh
    res = run_pso(Objective(SHORT, 0.1, flow), "nes_share", **SWARM)
    h = res.history
    assert len(h.drop_duplicates(["m_r", "r_r"])) < len(h)  # the swarm did revisit
    fresh = Objective(SHORT, 0.1, flow).cost("nes_share", h[["m_r", "r_r"]].to_numpy())
    np.testing.assert_array_equal(h.cost.to_numpy(), fresh)


def test_a_swarm_whose_every_particle_blew_up_stops_with_one_line():
    """run.blowup_bound 3.0: pyswarms crashed with "operands could not be broadcast together"."""
    from vivnes.io.logs import JobError
    from vivnes.study.swarm import SwarmBlewUp

    obj = Objective(SHORT, 0.1, Flow("band", 0.9, 1.2, 3), {"blowup_bound": 1e-3})
    with pytest.raises(SwarmBlewUp, match=r"criterion S: every one of the 6 particles") as exc:
        run_pso(obj, "S", **SWARM)
    assert isinstance(exc.value, JobError) and "\n" not in str(exc.value)
    assert "run.blowup_bound" in str(exc.value) and "run.dt" in str(exc.value)
