"""Run NES designs together with their locked baselines, and tabulate the results.

:func:`run_with_baseline` is what a sweep, a swarm or the CLI calls: one
batched integration holding every NES row and the locked-NES baseline ("LO")
of each distinct (structure, flow, m_r, run) - the baseline does not depend
on r_r or zeta_theta, so designs that share m_r and U share one baseline run.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import pandas as pd

from vivnes.numerics.integrate import BatchResult, concat, simulate
from vivnes.study.metrics import energy_series, springs, suppression
from vivnes.model.params import STATE_NAMES, Parameters
from vivnes.analysis.regimes import RegimeThresholds, classify, modulation


UNCLASSIFIED = "unclassified"  # the regime of a row integrated without the chaos indicator


def baseline_key(p: Parameters) -> Parameters:
    """The parameters that define p's locked baseline (absorber-only fields normalised: the
    locked baseline is the same rigid mass m_r m for every absorber, docs/model.md §16.5)."""
    return p.replace(absorber="rotational", r_r=1.0, zeta_theta=0.0, theta0=0.0, theta_dot0=0.0,
                     f=math.nan, zeta_a=math.nan, kappa=math.nan, xi0=0.0, xi_dot0=0.0)


@dataclass
class CaseResults:
    """NES results, the matching baseline amplitude A_LO, S and the regime, row by row."""

    params: list[Parameters]
    nes: BatchResult
    lo: BatchResult
    lo_index: np.ndarray  # row i's baseline is lo row lo_index[i]
    regime: np.ndarray

    @property
    def A_LO(self) -> np.ndarray:
        return self.lo.A[self.lo_index]

    @property
    def S(self) -> np.ndarray:
        return suppression(self.nes.A, self.A_LO)

    def table(self, energy_flow: bool = False) -> pd.DataFrame:
        """One row per design: inputs, derived Omega, and every summary quantity; with
        ``energy_flow`` also the absorber, its parameters and the energy balance
        (``dissipated``, ``fluid_work``, ``dissipated_share``, docs/model.md §16.4)."""
        r = self.nes
        df = pd.DataFrame({
            "m_r": [p.m_r for p in self.params], "r_r": [p.r_r for p in self.params],
            "zeta_theta": [p.zeta_theta for p in self.params],
            "U": [p.U for p in self.params], "Omega": [p.Omega for p in self.params],
            "A": r.A, "A_LO": self.A_LO, "S": self.S, "regime": self.regime,
            "E_LO": r.E_LO, "E_NES": r.E_NES, "E": r.E, "nes_share": r.nes_share,
            "nes_share_max": r.nes_share_max, "theta_dot_abs_mean": r.theta_dot_abs_mean,
            "revolutions": r.revolutions, "modulation": modulation(r.peak_min, r.peak_max),
            "lyapunov": r.lyapunov, "n_peaks": r.n_peaks,
            "peaks_truncated": r.peaks_truncated,
            "blew_up": r.blew_up, "tau_blowup": r.tau_blowup,
            "lo_blew_up": self.lo.blew_up[self.lo_index],
        })
        df["eta_maxima"] = [r.peaks_of(i).tolist() for i in range(len(r))]
        df["lo_eta_maxima"] = [self.lo.peaks_of(int(j)).tolist() for j in self.lo_index]
        if energy_flow:
            for name in ("absorber", "f", "zeta_a", "kappa"):
                df[name] = [getattr(p, name) for p in self.params]
            df["dissipated"], df["fluid_work"] = r.dissipated, r.fluid_work
            df["dissipated_share"] = r.dissipated_share
        return df


def run_with_baseline(params: Sequence[Parameters], *, thresholds: RegimeThresholds | None = None,
                      record: bool = False, lyapunov: bool = True, **kw) -> CaseResults:
    """Integrate the designs ``params`` and their locked baselines in one batched call.

    Keywords go to :func:`vivnes.numerics.integrate.simulate` (``max_peaks`` etc.).  With
    ``lyapunov`` (default) the designs carry the Lyapunov shadow trajectory the
    classifier needs; ``lyapunov=False`` about halves the designs' cost for a
    caller that needs no regime: ``regime`` is then ``UNCLASSIFIED`` on every row.
    """
    params = list(params)
    keys: dict[Parameters, int] = {}
    lo_index = np.array([keys.setdefault(baseline_key(p), len(keys)) for p in params], dtype=np.int64)
    lo_params = list(keys)
    allp = params + lo_params
    locked = np.r_[np.zeros(len(params), bool), np.ones(len(lo_params), bool)]
    res = simulate(allp, locked=locked, record=record, lyapunov=lyapunov, **kw)
    nes = res.take(slice(0, len(params)))
    lo = res.take(slice(len(params), None))
    if lyapunov:
        regime = classify(nes, thresholds or RegimeThresholds(), [p.absorber for p in params])
    else:
        regime = np.full(len(params), UNCLASSIFIED)
    return CaseResults(params, nes, lo, lo_index, regime)


def states_frame(tau: np.ndarray, states: np.ndarray, a: float, r_r: float,
                 spring: tuple[float, float] | None = None) -> pd.DataFrame:
    """A recorded trajectory as a table: tau, the six states and the energies (of a
    translational absorber with ``spring`` = (k_1, k_3), see :func:`vivnes.study.metrics.energy_series`)."""
    df = pd.DataFrame(states, columns=list(STATE_NAMES))
    df.insert(0, "tau", tau)
    for k, v in energy_series(states, a, r_r, spring).items():
        df[k] = v
    return df


def summary_record(cr: CaseResults, i: int = 0) -> dict:
    """Results of row i with every parameter used, derived ones included
    (JSON-ready: non-finite numbers become None)."""
    row = cr.table().iloc[i]
    p = cr.params[i]
    out = {"A": row.A, "A_LO": row.A_LO, "S": row.S, "regime": str(row.regime),
           "E_LO": row.E_LO, "E_NES": row.E_NES, "E": row.E, "nes_share": row.nes_share,
           "lyapunov": row.lyapunov, "revolutions": row.revolutions,
           "blew_up": bool(row.blew_up), "tau_blowup": row.tau_blowup,
           **p.record(), **p.derived()}
    clean = {}
    for k, v in out.items():
        if isinstance(v, (np.floating, float)):
            v = float(v)
            v = v if np.isfinite(v) else None
        clean[k] = v
    return clean


def example(p: Parameters, thresholds: RegimeThresholds | None = None, **kw) -> tuple[pd.DataFrame, dict]:
    """One design's full time series (with the baseline's eta as ``eta_LO``) and
    its :func:`summary_record`."""
    cr = run_with_baseline([p], thresholds=thresholds, record=True, **kw)
    df = states_frame(cr.nes.tau, cr.nes.states[0], p.a, p.r_r, springs(p))
    df["eta_LO"] = cr.lo.states[0][:, 0]
    return df, summary_record(cr)


def continuations(chains: Sequence[tuple[Parameters, str, bool]], U: np.ndarray,
                  **kw) -> list[tuple[list[Parameters], BatchResult, np.ndarray]]:
    """Several continuation sweeps over the flow speeds ``U`` [m/s] at once: each chain
    ``(base, direction, locked)`` sweeps U upward (``up``) or downward (``down``), each
    point started from the final state of its neighbour (Facchinetti et al. 2004), the
    first from ``base``'s initial state.  theta is handed over modulo 2 pi (only sin and
    cos of it enter the equations; a translational absorber's xi is handed over as it is);
    a point that blows up hands over ``base``'s initial
    state instead.  Sequential along U by nature, so the chains advance in lockstep:
    step i integrates the i-th point of every chain in one batched call (each
    trajectory's numbers are those it has alone: the kernel's batch contract).

    Returns one (parameters, results, initial states) per chain, in the order of ``U``
    sorted ascending, whatever the direction.
    """
    for _, direction, _ in chains:
        if direction not in ("up", "down"):
            raise ValueError(f"direction {direction!r}: expected 'up' or 'down'")
    U = np.asarray(U, float)
    up = np.argsort(U, kind="stable")
    orders = [up if direction == "up" else up[::-1] for _, direction, _ in chains]
    locked = [lk for _, _, lk in chains]
    starts = np.array([base.initial_state for base, _, _ in chains], float).reshape(len(chains), 6)
    angle = np.array([base.absorber == "rotational" for base, _, _ in chains])  # x is theta
    state = starts.copy()
    parts, inits, params = [], [], []
    for step in range(len(U)):
        ps = [base.replace(U=float(U[order[step]])) for (base, _, _), order in zip(chains, orders)]
        r = simulate(ps, locked=locked, initial_states=state, **kw)
        parts.append(r)
        inits.append(state.copy())
        params.append(ps)
        state = np.where(r.blew_up[:, None], starts, r.final_state)
        state[angle, 2] = np.mod(state[angle, 2], 2.0 * np.pi)
    return [_chain_in_U_order(c, params, parts, inits) for c in range(len(chains))]


def _chain_in_U_order(c: int, params: list, parts: list[BatchResult], inits: list[np.ndarray]):
    """Chain ``c`` of :func:`continuations`' lockstep steps: (parameters, results, initial
    states), sorted by ascending U."""
    chain = [ps[c] for ps in params]
    idx = np.argsort([p.U for p in chain], kind="stable")
    res = concat([r.take(slice(c, c + 1)) for r in parts]).take(idx)
    return [chain[j] for j in idx], res, np.array([s[c] for s in inits])[idx]


def continuation(base: Parameters, U: np.ndarray, direction: str, locked: bool = False,
                 **kw) -> tuple[list[Parameters], BatchResult, np.ndarray]:
    """One continuation sweep (:func:`continuations` with a single chain)."""
    return continuations([(base, direction, locked)], U, **kw)[0]


def sweep(base: Parameters, U: np.ndarray, thresholds: RegimeThresholds | None = None,
          log=None, start: str = "fixed", lyapunov: bool = True, **kw) -> pd.DataFrame:
    """The design ``base`` at every flow speed of ``U`` [m/s], one row per U
    (:meth:`CaseResults.table`) and per start: ``fixed`` (every point from the
    paper's initial state, one batched call), ``up``/``down`` (continuation,
    design and baseline each continued), or ``both`` (up and down rows).
    ``lyapunov=False`` skips the chaos indicator (regime ``UNCLASSIFIED``).
    Blown-up points are kept, flagged, and named in ``log`` (a
    :class:`logging.Logger`); if every point blows up this raises ``RuntimeError``."""
    if start == "both":
        return pd.concat([sweep(base, U, thresholds, log, s, lyapunov, **kw) for s in ("up", "down")],
                         ignore_index=True)
    if start == "fixed":
        cr = run_with_baseline([base.replace(U=float(u)) for u in U], thresholds=thresholds,
                               lyapunov=lyapunov, **kw)
    else:
        (params, nes, _), (_, lo, _) = continuations(
            [(base, start, False), (baseline_key(base), start, True)], U, lyapunov=lyapunov, **kw)
        regime = (classify(nes, thresholds or RegimeThresholds(), base.absorber) if lyapunov
                  else np.full(len(params), UNCLASSIFIED))
        cr = CaseResults(params, nes, lo, np.arange(len(params)), regime)
    table = cr.table()
    table.insert(0, "start", start)
    bad = table[table.blew_up | table.lo_blew_up]
    if log is not None:
        for _, row in bad.iterrows():
            log.warning("blow-up at tau=%s: m_r=%g r_r=%g zeta_theta=%g U=%g (baseline blew up: %s)",
                        row.tau_blowup, row.m_r, row.r_r, row.zeta_theta, row.U, row.lo_blew_up)
    if len(bad) == len(table):
        msg = (f"every point blew up: m_r={base.m_r:g} r_r={base.r_r:g} "
               f"zeta_theta={base.zeta_theta:g}, U in [{min(U):g}, {max(U):g}]")
        if log is not None:
            log.error("%s", msg)
        raise RuntimeError(msg)
    return table
