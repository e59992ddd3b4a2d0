"""Regime maps (sharding), continuation sweeps, basins of attraction."""
import io

import numpy as np
import pandas as pd
import pytest

from vivnes import Parameters
from vivnes.study.cases import baseline_key, continuation, continuations, run_with_baseline, sweep
from vivnes.study.maps import basin_points, evaluate, map_points, map_shard
from vivnes.config.shards import n_shards

SHORT = Parameters(tau_end=200.0, tau_permanent=100.0)


def parquet_bytes(df):
    buf = io.BytesIO()
    df.to_parquet(buf, index=False)
    return buf.getvalue()


def test_sharding_does_not_change_the_gathered_table():
    U, V, fixed = {"start": 1.2, "stop": 1.7, "n": 7}, {"start": 0.05, "stop": 0.5, "n": 3}, {
        "m_r": 0.3, "zeta_theta": 0.1}
    pts = map_points(np.linspace(1.2, 1.7, 7), "r_r", np.linspace(0.05, 0.5, 3), fixed)
    whole = evaluate(pts, SHORT)
    for size in (1, 4, 8, 21, 100):
        parts = [evaluate(map_shard(U, "r_r", V, fixed, size, k), SHORT)
                 for k in range(n_shards(len(pts), size))]
        gathered = pd.concat(parts, ignore_index=True)
        assert parquet_bytes(gathered) == parquet_bytes(whole), size
    assert len(whole) == 21 and set(whole.regime) <= {"locked", "periodic", "SMR", "rotation",
                                                      "chaotic", "diverged"}


def test_continuation_hands_the_final_state_on():
    lo = SHORT.replace(m_r=0.1, theta0=0.0)
    U = np.linspace(1.55, 1.75, 5)
    for direction in ("up", "down"):
        params, res, init = continuation(lo, U, direction, locked=True)
        assert [p.U for p in params] == sorted(U)
        order = range(len(U)) if direction == "up" else range(len(U) - 1, -1, -1)
        order = list(order)
        np.testing.assert_array_equal(init[order[0]], lo.initial_state)
        for a, b in zip(order[:-1], order[1:]):
            handed = res.final_state[a].copy()
            handed[2] = np.mod(handed[2], 2 * np.pi)
            np.testing.assert_array_equal(init[b], handed)


def test_chains_in_lockstep_are_each_chain_alone_bit_for_bit():
    nes = SHORT.replace(m_r=0.1, r_r=0.1, zeta_theta=0.0)  # chaotic points on the way
    chains = [(nes, "up", False), (nes, "down", False), (baseline_key(nes), "up", True),
              (baseline_key(nes), "down", True)]
    U = np.linspace(1.2, 1.7, 6)
    together = continuations(chains, U, lyapunov=True)
    for (base, direction, locked), (params, res, init) in zip(chains, together):
        p1, r1, i1 = continuation(base, U, direction, locked=locked, lyapunov=True)
        assert params == p1
        np.testing.assert_array_equal(init, i1)
        for name in ("A", "lyapunov", "final_state", "peaks", "blew_up"):
            np.testing.assert_array_equal(getattr(res, name), getattr(r1, name))
    assert np.isnan(together[2][1].lyapunov).all() and np.isfinite(together[0][1].lyapunov).all()
    with pytest.raises(ValueError, match="sideways"):
        continuations([(nes, "sideways", False)], U)


def test_continuation_differs_at_the_lock_in_edge_and_not_far_from_it():
    # above the baseline's upper lock-in edge (~1.65 m/s for m_r = 0.1) the upward sweep
    # stays on the locked-in branch; the paper's fixed start does not
    base = Parameters(m_r=0.1, r_r=0.05, zeta_theta=0.1)
    U = np.round(np.arange(1.50, 1.76, 0.025), 4)
    up = sweep(base, U, start="up")
    fixed = sweep(base, U)
    edge = up.U >= 1.70
    assert (up.A_LO[edge] > 0.3).all() and (fixed.A_LO[edge] < 0.05).all()
    # far below lock-in there is one attractor: both starts agree
    far = np.round(np.arange(0.90, 1.01, 0.05), 4)
    a, b = sweep(base, far, start="up"), sweep(base, far)
    np.testing.assert_allclose(a.A_LO, b.A_LO, rtol=1e-2)  # transients of a lightly damped LO


def test_basin_point_equals_a_single_simulation():
    design = dict(m_r=0.1, r_r=0.05, zeta_theta=0.05, U=1.64)
    pts = basin_points(np.array([0.0, 1.0, 2.0]), np.array([-1.0, 0.5]), design)
    table = evaluate(pts, SHORT)
    row = table.iloc[3]  # theta0 = 1.0, theta_dot0 = 0.5
    assert (row.theta0, row.theta_dot0) == (1.0, 0.5)
    p = SHORT.replace(theta0=1.0, theta_dot0=0.5, **design)
    one = run_with_baseline([p])
    assert row.A == one.nes.A[0] and row.regime == one.regime[0] and row.A_LO == one.A_LO[0]


def test_shard_index_out_of_range():
    U, V = {"start": 1.0, "stop": 2.0, "n": 2}, {"start": 0.1, "stop": 0.1, "n": 1}
    assert len(map_shard(U, "r_r", V, {}, 2, 0)) == 2
    for k in (1, -1):
        with pytest.raises(IndexError):
            map_shard(U, "r_r", V, {}, 2, k)
