"""Where two integrators disagree: integrator error, coexisting attractors, a long transient,
an unsettled window, or chaos (docs/model.md, "Integrator error or multistability").

The accuracy review (:func:`vivnes.study.accuracy.compare`) integrates each point by RK4 at the run's
step Delta-tau and by the DOP853 reference.  Where their amplitudes A differ, the difference
alone cannot say why: RK4's error, two attractors that both exist (each integrator lands on
one), a window [tau_permanent, tau_end] that one integrator spent on a transient, or chaotic
motion, on which no two integrators stay together.  :func:`crosscheck` tells them apart by
re-running each end state with both integrators (a *continuation*: the same equations from
the state reached at tau_end, for another tau_end) and by perturbing the initial state
(``perturbed_starts`` starts by the reference, each at distance ``perturbation`` from the
run's start in the 6-component state); :func:`outcome` applies the rule to the numbers, so it
can be tested on constructed cases.

Tolerances: ``rel_tol`` is *relative*, |A_x - A_y| <= rel_tol |A_y|, where A_y is the answer
being tested (the reference's A for the first test); ``perturbation`` is *absolute*, in the
state's own units (eta, theta [rad], q and their tau-derivatives); ``lyapunov_min`` is absolute
[1/tau].
"""
from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pandas as pd

from vivnes.model.params import Parameters

AGREE = "agree"
ERROR = "integrator error"
MULTISTABLE = "coexisting attractors (multistable)"
CHAOTIC_AGREE = "chaotic: statistics agree"
CHAOTIC_DISAGREE = "chaotic: statistics disagree"
TRANSIENT_REF = "long transient (reference)"
TRANSIENT_RK4 = "long transient (RK4)"
NOT_SETTLED = "not settled"
#: every outcome
OUTCOMES = (AGREE, CHAOTIC_AGREE, MULTISTABLE, TRANSIENT_REF, TRANSIENT_RK4, CHAOTIC_DISAGREE,
            NOT_SETTLED, ERROR)
#: the outcomes whose RK4 number should not be trusted (``integrator_dependent``)
DEPENDENT = (ERROR, CHAOTIC_DISAGREE, TRANSIENT_RK4, NOT_SETTLED)
#: the seed of the perturbation directions (fixed: the same config gives the same bytes)
PERTURBATION_SEED = 20240611

#: the columns :func:`crosscheck` adds (NaN or 0 where the integrators agree)
COLUMNS = ("A_rk4_then_rk4", "A_rk4_then_dop853", "A_dop853_then_rk4", "A_dop853_then_dop853",
           "A_perturbed_min", "A_perturbed_max", "n_perturbed_at_rk4", "n_perturbed_at_dop853",
           "outcome")


def near(x: float, a: float, rel_tol: float) -> bool:
    """|x - a| <= rel_tol |a| (False where either is NaN)."""
    return bool(np.isfinite(x) and np.isfinite(a) and abs(x - a) <= rel_tol * abs(a))


def reaches(x: float, a: float, b: float, rel_tol: float) -> bool:
    """x is near a (:func:`near`) and not near b: it tells answer a from answer b."""
    return near(x, a, rel_tol) and not near(x, b, rel_tol)


def outcome(A_rk4: float, A_ref: float, lyapunov: float, *, rel_tol: float, lyapunov_min: float,
            cont: dict | None = None, perturbed: Sequence[float] = ()) -> str:
    """The outcome of one point (one of :data:`OUTCOMES`), by this rule, in this order:

    1. A_rk4 within ``rel_tol`` of A_ref: *agree* (*chaotic: statistics agree* if the
       Lyapunov exponent exceeds ``lyapunov_min``).
    2. Chaotic (exponent above ``lyapunov_min``) and |A_rk4 - A_ref| no larger than the
       spread of A over the reference's re-runs (its continuation and its perturbed starts:
       what nearby starts under one integrator give): *chaotic: statistics agree*.
    3. Each answer persists under both integrators (its end state continued by RK4 and by
       DOP853 keeps its A within ``rel_tol``, and not within ``rel_tol`` of the other answer),
       or the reference's perturbed starts reach both answers (each in that sense):
       *coexisting attractors (multistable)*.
    4. One answer, continued by its own integrator, moves onto the other answer, which
       persists under both: a *long transient* of that integrator's window.
    5. Chaotic: *chaotic: statistics disagree*.
    6. An answer that its own integrator does not keep: *not settled* (A still drifts at
       tau_end; it depends on the run's length more than on the integrator).
    7. Otherwise: *integrator error* (each integrator keeps its own answer, and RK4's is not
       one the reference keeps, or the other way round).

    ``cont``: A of the continuations, keyed (from, by) with from, by in {"rk4", "dop853"};
    ``perturbed``: A of the reference from the perturbed starts.
    """
    chaotic = bool(lyapunov > lyapunov_min)
    if near(A_rk4, A_ref, rel_tol):
        return CHAOTIC_AGREE if chaotic else AGREE
    cont = cont or {}
    A = {"rk4": A_rk4, "dop853": A_ref}
    c = {k: cont.get(k, np.nan) for k in [(x, y) for x in A for y in A]}
    pert = np.asarray(perturbed, float)
    if chaotic and abs(A_rk4 - A_ref) <= _rerun_spread(c["dop853", "dop853"], pert):
        return CHAOTIC_AGREE
    return _settled_outcome(A, c, pert, chaotic, rel_tol)


def _rerun_spread(continued: float, perturbed: np.ndarray) -> float:
    """The spread (max - min) of A over the reference's re-runs: its continuation and its
    perturbed starts (0 if none is finite)."""
    reruns = np.concatenate([[continued], perturbed])
    reruns = reruns[np.isfinite(reruns)]
    return float(np.ptp(reruns)) if len(reruns) else 0.0


def _both_reached(A: dict, pert: np.ndarray, rel_tol: float) -> bool:
    """Whether the reference's perturbed starts reach each of the two answers."""
    return (any(reaches(a, A["rk4"], A["dop853"], rel_tol) for a in pert)
            and any(reaches(a, A["dop853"], A["rk4"], rel_tol) for a in pert))


def _settled_outcome(A: dict, c: dict, pert: np.ndarray, chaotic: bool, rel_tol: float) -> str:
    """Rules 3-7 of :func:`outcome`: ``A`` each integrator's answer, ``c`` the continuations
    keyed (from, by), ``pert`` the reference's perturbed starts."""
    other = {"rk4": "dop853", "dop853": "rk4"}
    keeps = {x: near(c[x, x], A[x], rel_tol) for x in A}
    persists = {x: reaches(c[x, x], A[x], A[other[x]], rel_tol)
                and reaches(c[x, other[x]], A[x], A[other[x]], rel_tol) for x in A}
    if (persists["rk4"] and persists["dop853"]) or _both_reached(A, pert, rel_tol):
        return MULTISTABLE
    for x, name in (("dop853", TRANSIENT_REF), ("rk4", TRANSIENT_RK4)):
        if persists[other[x]] and near(c[x, x], A[other[x]], rel_tol):
            return name
    if chaotic:
        return CHAOTIC_DISAGREE
    if not (keeps["rk4"] and keeps["dop853"]):
        return NOT_SETTLED
    return ERROR


def perturbed_states(start: np.ndarray, n: int, size: float) -> np.ndarray:
    """n starts at distance ``size`` (absolute, in the state's units) from ``start`` (6,),
    along fixed pseudo-random directions (seed :data:`PERTURBATION_SEED`)."""
    d = np.random.default_rng(PERTURBATION_SEED).standard_normal((n, 6))
    d /= np.linalg.norm(d, axis=1)[:, None]
    return np.asarray(start, float)[None, :] + size * d


def _A(res) -> np.ndarray:
    """A of a batch, NaN where the run blew up."""
    return np.where(np.asarray(res.blew_up, bool), np.nan, np.asarray(res.A, float))


def crosscheck(params: Sequence[Parameters], A_rk4, A_ref, final_rk4, final_ref, lyapunov, *,
               run_rk4: Callable, run_ref: Callable, rel_tol: float, lyapunov_min: float,
               perturbed_starts: int, perturbation: float) -> pd.DataFrame:
    """The :data:`COLUMNS` of each point: continuations, perturbed starts and :func:`outcome`.

    Parameters
    ----------
    params : the points (their own start is what is perturbed)
    A_rk4, A_ref : each point's A by RK4 at the run's step and by the reference [-]
    final_rk4, final_ref : (N, 6) the two runs' end states
    lyapunov : RK4's largest Lyapunov exponent [1/tau]
    run_rk4, run_ref : ``run(params, initial_states)`` -> a result with ``A``, ``blew_up``
        (:func:`vivnes.numerics.integrate.simulate`, :func:`vivnes.numerics.dop853.simulate_dop853` with their
        options bound); each is called at most once, on every point that needs it
    rel_tol, lyapunov_min : as :func:`outcome`
    perturbed_starts, perturbation : how many perturbed starts per point, and their
        distance from the start (absolute, state units)

    Only the points whose integrators disagree (rule 1 fails) are re-run.
    """
    params = list(params)
    n = len(params)
    A_rk4, A_ref, lam = (np.asarray(v, float) for v in (A_rk4, A_ref, lyapunov))
    out = pd.DataFrame({c: np.full(n, np.nan) for c in COLUMNS[:6]})
    out["n_perturbed_at_rk4"] = 0
    out["n_perturbed_at_dop853"] = 0
    todo = [i for i in range(n) if not near(A_rk4[i], A_ref[i], rel_tol)]
    pert = {i: np.array([]) for i in todo}
    if todo:
        _rerun(out, pert, todo, params, A_rk4, A_ref, final_rk4, final_ref, run_rk4, run_ref, rel_tol,
               perturbed_starts, perturbation)
    out["outcome"] = [outcome(A_rk4[i], A_ref[i], lam[i], rel_tol=rel_tol, lyapunov_min=lyapunov_min,
                              cont=_continuations(out.iloc[i]), perturbed=pert.get(i, ()))
                      for i in range(n)]
    return out


def _continuations(r) -> dict:
    """A row of :func:`crosscheck`'s table as :func:`outcome`'s ``cont``, keyed (from, by)."""
    return {("rk4", "rk4"): r.A_rk4_then_rk4, ("rk4", "dop853"): r.A_rk4_then_dop853,
            ("dop853", "rk4"): r.A_dop853_then_rk4, ("dop853", "dop853"): r.A_dop853_then_dop853}


def _rerun(out: pd.DataFrame, pert: dict, todo: list[int], params, A_rk4, A_ref, final_rk4, final_ref,
           run_rk4: Callable, run_ref: Callable, rel_tol: float, perturbed_starts: int,
           perturbation: float) -> None:
    """Re-run the points ``todo`` of :func:`crosscheck` (one call of each integrator), into
    ``out``'s continuation and perturbed-start columns and ``pert`` (A of each point's
    perturbed starts)."""
    ends = np.concatenate([np.asarray(final_rk4, float)[todo], np.asarray(final_ref, float)[todo]])
    twice = [params[i] for i in todo] * 2
    by_rk4 = _A(run_rk4(twice, ends))
    k = len(todo)
    starts = [perturbed_states(params[i].initial_state, perturbed_starts, perturbation) for i in todo]
    ref_params = twice + [params[i] for i in todo for _ in range(perturbed_starts)]
    by_ref = _A(run_ref(ref_params, np.concatenate([ends, *starts])))
    for j, i in enumerate(todo):
        out.loc[i, list(COLUMNS[:4])] = [by_rk4[j], by_ref[j], by_rk4[k + j], by_ref[k + j]]
        pert[i] = by_ref[2 * k + j * perturbed_starts: 2 * k + (j + 1) * perturbed_starts]
        if len(pert[i]) and np.isfinite(pert[i]).any():
            out.loc[i, "A_perturbed_min"] = np.nanmin(pert[i])
            out.loc[i, "A_perturbed_max"] = np.nanmax(pert[i])
        out.loc[i, "n_perturbed_at_rk4"] = sum(reaches(a, A_rk4[i], A_ref[i], rel_tol) for a in pert[i])
        out.loc[i, "n_perturbed_at_dop853"] = sum(reaches(a, A_ref[i], A_rk4[i], rel_tol) for a in pert[i])
