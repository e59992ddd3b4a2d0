"""The largest Lyapunov exponent, checked by a second method, and by time window.

The regime classifier's chaos indicator is the two-trajectory (Benettin)
estimate of :func:`vivnes.numerics.integrate.simulate` (``lyapunov=True``): a shadow
trajectory ``lyap_d0`` away, renormalised every ``lyap_renorm`` RK4 steps, the
logarithmic growth accumulated over tau >= tau_permanent.  This module gives

* :func:`tangent_lyapunov`, an independent estimate of the same exponent: the
  variational (tangent-linear) equations ``v' = J(x) v``, with the Jacobian
  ``J`` derived by sympy from Eq. (2) itself (:func:`~vivnes.numerics.symbolic.equations`: the two
  coupled accelerations solved symbolically from the equations as written,
  not from :func:`vivnes.model.equations.eom_nes`; printed once as the cached kernel
  :func:`vivnes.numerics.jacobian.fj`, so that no run imports sympy), integrated with the state
  and renormalised after every step.  ``trajectory="dop853"`` (default)
  integrates state and tangent with DOP853 (scipy's method, compiled) along
  its *own* trajectory; ``trajectory="rk4"`` applies the exact linearisation
  of the kernel's RK4 map along the *same* RK4 trajectory (the state is
  advanced by :func:`~vivnes.model.equations.eom_nes` with the kernel's arithmetic), a
  check of the kernel's finite separation and renormalisation alone.  On a
  chaotic orbit the RK4 and DOP853 trajectories part after a few hundred tau,
  so they agree only statistically over the same window.  Where the chaos is
  a transient (Fig 6's is), its end moves with any perturbation, roundoff
  included: one trajectory may leave it inside the window while another
  does not.  :func:`review_table` therefore also compares the two over nearby
  starts, as a mean over the starts that are chaotic in the window.
* :func:`window_exponents`, finite-time exponents of the kernel over a list
  of windows [a, b] (one batched :func:`~vivnes.numerics.integrate.simulate` call:
  the run with tau_permanent = a, tau_end = b gives the window [a, b]), and
  :func:`review_table`, the review's numbers as one long table (its verdicts and
  where a chaotic transient ends: :mod:`vivnes.analysis.lyapunov_review`; its prose:
  :func:`vivnes.present.reports.lyapunov_markdown`).

All exponents are per unit of dimensionless time: [1/tau].
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np
import pandas as pd

from vivnes.numerics.dop853 import N_STAGES, accept_step, make_dop853
from vivnes.numerics.jacobian import fj
from vivnes.numerics.symbolic import COEFFICIENTS, equations
from vivnes.numerics.integrate import simulate
from vivnes.model.equations import eom_nes
from vivnes.model.params import Parameters
from vivnes.jit.target import njit


def coefficients(p: Parameters) -> tuple[float, ...]:
    """The values of :data:`COEFFICIENTS` for ``p``."""
    return tuple(float(getattr(p, k)) for k in COEFFICIENTS)


def rhs_and_jacobian(p: Parameters, y) -> tuple[np.ndarray, np.ndarray]:
    """dx/dtau (6,) and its Jacobian (6, 6) at the state ``y``, from :func:`equations`."""
    out = np.array(fj(*(float(v) for v in y), *coefficients(p)))
    return out[:6], out[6:].reshape(6, 6)


@njit(cache=True, error_model="numpy")
def _aug_rhs(y, c, out):
    """d/dtau of (x, v), (f(x), J(x) v), into out (c: the values of :data:`COEFFICIENTS`)."""
    r = fj(y[0], y[1], y[2], y[3], y[4], y[5], c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8])
    for i in range(6):
        out[i] = r[i]
        s = 0.0
        for k in range(6):
            s += r[6 + 6 * i + k] * y[6 + k]
        out[6 + i] = s


@njit(cache=True, error_model="numpy")
def _f_state(y, c):
    """d/dtau of the state by the kernel's own accelerations (eom_nes)."""
    e, t, qq = eom_nes(y[0], y[1], y[2], y[3], y[4], y[5],
                       c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8])
    out = np.empty(6)  # element by element: np.array of a list compiles a list and its copy
    out[0], out[1], out[2], out[3], out[4], out[5] = y[1], e, y[3], t, y[5], qq
    return out


@njit(cache=True, error_model="numpy")
def _jv(x, v, c):
    r = fj(x[0], x[1], x[2], x[3], x[4], x[5], c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8])
    out = np.empty(6)
    for i in range(6):
        s = 0.0
        for k in range(6):
            s += r[6 + 6 * i + k] * v[k]
        out[i] = s
    return out


@njit(cache=True, error_model="numpy")
def _rk4_tangent(x, v, c, h, edges, renorm):
    """RK4 of (x, v) from step 0 to edges[-1]: the state stages are the kernel's
    (same arithmetic), the tangent stages their exact linearisation.  The
    tangent is renormalised every ``renorm`` steps; the log growth of the
    renormalisations at steps edges[i] + renorm, ..., edges[i + 1] is summed
    into segment i, as the kernel does for its window.  Returns the mean
    growth rate of each segment.  (Element by element throughout: whole-array
    expressions compile numba's shape-mismatch error paths, seconds of compile time.)"""
    hh = 0.5 * h
    s6 = h / 6.0
    step = (0.0, hh, hh, h)
    nseg = edges.shape[0] - 1
    total = np.zeros(nseg)
    t_acc = np.zeros(nseg)
    x, v = x.copy(), v.copy()
    xs, vs = np.empty(6), np.empty(6)
    S = np.empty((4, 6))  # state stages
    V = np.empty((4, 6))  # tangent stages
    for k in range(1, edges[-1] + 1):
        for st in range(4):  # one call site each: short compile
            for i in range(6):
                xs[i] = x[i] + step[st] * S[st - 1, i] if st > 0 else x[i]
                vs[i] = v[i] + step[st] * V[st - 1, i] if st > 0 else v[i]
            fs, jv = _f_state(xs, c), _jv(xs, vs, c)
            for i in range(6):
                S[st, i] = fs[i]
                V[st, i] = jv[i]
        for i in range(6):
            x[i] = x[i] + s6 * (S[0, i] + 2.0 * (S[1, i] + S[2, i]) + S[3, i])
            v[i] = v[i] + s6 * (V[0, i] + 2.0 * (V[1, i] + V[2, i]) + V[3, i])
        if k % renorm == 0:
            n2 = 0.0
            for i in range(6):
                n2 += v[i] * v[i]
            n = math.sqrt(n2)
            for i in range(nseg):
                if k >= edges[i] + renorm and k <= edges[i + 1]:
                    total[i] += math.log(n)
                    t_acc[i] += renorm * h
            for i in range(6):
                v[i] = v[i] / n
    for i in range(nseg):
        total[i] /= t_acc[i]
    return total


_initial_step, _step, _ = make_dop853(_aug_rhs, reset_h_abs=True)  # as scipy.integrate.DOP853


@njit(cache=True, error_model="numpy")
def _dop853_tangent(y, c, t, edges, rtol, atol):
    """scipy's DOP853 (its tableau, error norm and step control: :mod:`vivnes.numerics.dop853`'s
    step) for (x, v), compiled; v renormalised after every accepted step.  From
    tau = t to edges[-1]; returns the mean log-growth rate of v over each segment
    [edges[i], edges[i + 1]] (NaN if the step size underflows or more than
    :data:`vivnes.numerics.dop853.MAX_STEPS` steps are tried)."""
    n = y.shape[0]
    nseg = edges.shape[0] - 1
    out = np.zeros(nseg)
    y = y.copy()
    y_new = np.empty(n)
    ytmp = np.empty(n)
    K = np.empty((N_STAGES + 1, n))
    _aug_rhs(y, c, K[0])
    h_abs = _initial_step(y, K[0], c, edges[-1] - t, rtol, atol)
    seg = -1 if t < edges[0] else 0
    bound = edges[0] if seg < 0 else edges[1]
    n_tried = np.int64(0)
    while True:
        t, _, h_abs, n_tried, ok = _step(y, t, h_abs, bound, c, rtol, atol, K, y_new, ytmp, n_tried)
        if not ok:
            for i in range(nseg):
                out[i] = np.nan
            return out
        accept_step(y, y_new, K)
        # v' = J(x) v is linear in v: scaling v and the v-part of f changes nothing else
        nv2 = 0.0
        for i in range(6, n):
            nv2 += y[i] ** 2
        nv = math.sqrt(nv2)
        if seg >= 0:
            out[seg] += math.log(nv)
        for i in range(6, n):
            y[i] /= nv
            K[0, i] /= nv
        if t >= bound:
            seg += 1
            if seg >= nseg:
                break
            bound = edges[seg + 1]
    for i in range(nseg):
        out[i] /= edges[i + 1] - edges[i]
    return out


def _unit(v0) -> np.ndarray:
    v = np.full(6, 1.0) if v0 is None else np.array(v0, dtype=float)
    if v.shape != (6,) or not np.linalg.norm(v) > 0:
        raise ValueError("tangent_lyapunov: v0 must be a non-zero vector of 6 numbers")
    return v / np.linalg.norm(v)


def tangent_lyapunov(p: Parameters, tau_window: tuple[float, float] | None = None, *,
                     trajectory: str = "dop853", v0=None, rtol: float = 1e-10, atol: float = 1e-12,
                     renorm: int = 10) -> float:
    """Largest Lyapunov exponent of the NES system from the variational equations.

    The state starts at ``p.initial_state`` and the unit tangent vector ``v0``
    at tau = 0 (so that, as the kernel's shadow, it has aligned with the most
    unstable direction by the window); the exponent is the mean logarithmic
    growth rate of ``|v|`` over ``tau_window``.  ``v' = J(x) v`` is exact
    (linear): renormalising ``v`` only keeps it finite, the interval is no
    parameter of the estimate (unlike the kernel's finite separation).

    Parameters
    ----------
    p : the design, flow and run (``p.dt`` for the rk4 trajectory)
    tau_window : (a, b), the window in tau; default (p.tau_permanent, p.tau_end)
    trajectory : ``"dop853"``: state and tangent integrated together by
        DOP853 (``rtol``, ``atol``) along its own trajectory, the tangent
        renormalised after every step: scipy's method (tableau, error norm,
        step control) compiled with numba; ``"scipy"``: the same through
        ``scipy.integrate.DOP853`` itself (slow; a check of the compiled one);
        ``"rk4"``: the exact tangent of the
        kernel's RK4 map at step ``p.dt`` along the kernel's own trajectory,
        renormalised every ``renorm`` steps, accumulated as the kernel does
        (the window is then the step range ceil(a/dt) .. ceil(b/dt))
    v0 : initial tangent direction (normalised here); default (1, ..., 1), the
        direction of the kernel's shadow displacement

    Returns
    -------
    float
        the finite-time largest Lyapunov exponent over the window [1/tau]
    """
    w = (p.tau_permanent, p.tau_end) if tau_window is None else tuple(map(float, tau_window))
    return float(tangent_window_exponents(p, [w], trajectory=trajectory, v0=v0, rtol=rtol,
                                          atol=atol, renorm=renorm)[0])


def tangent_window_exponents(p: Parameters, windows: Sequence[tuple[float, float]], *,
                             trajectory: str = "dop853", v0=None, rtol: float = 1e-10,
                             atol: float = 1e-12, renorm: int = 10) -> np.ndarray:
    """:func:`tangent_lyapunov` over several consecutive windows of one trajectory.

    ``windows`` must be consecutive ((a0, b0), (b0, b1), ...); one integration
    to the last b gives them all.  Other arguments as :func:`tangent_lyapunov`.

    Returns
    -------
    numpy.ndarray
        the finite-time exponent of each window [1/tau]
    """
    if p.absorber != "rotational":
        raise ValueError(f"tangent_lyapunov: the variational equations here are the rotational NES's; "
                         f"absorber = {p.absorber!r} has none (its exponent is the RK4 kernel's shadow "
                         f"trajectory: simulate(..., lyapunov=True))")
    edges = [float(windows[0][0])] + [float(b) for _, b in windows]
    if any(float(a) != e for (a, _), e in zip(windows, edges[:-1])) or not 0.0 <= edges[0]:
        raise ValueError("tangent_window_exponents: windows must be consecutive and start at tau >= 0")
    if not all(b > a for a, b in zip(edges[:-1], edges[1:])):
        raise ValueError(f"tangent_window_exponents: empty window in {list(windows)}")
    c = np.array(coefficients(p))
    x0 = np.array(p.initial_state, dtype=float)
    v = _unit(v0)
    if trajectory == "rk4":
        k = np.array([math.ceil(e / p.dt - 1e-9) for e in edges], dtype=np.int64)
        if (np.diff(k) < renorm).any():
            raise ValueError("tangent_window_exponents: a window is shorter than one renormalisation")
        return _rk4_tangent(x0, v, c, float(p.dt), k, int(renorm))
    y = np.concatenate([x0, v])
    if trajectory == "dop853":
        return _dop853_tangent(y, c, 0.0, np.array(edges), float(rtol), float(atol))
    if trajectory != "scipy":
        raise ValueError(f"trajectory {trajectory!r}: expected 'dop853', 'scipy' or 'rk4'")
    return _scipy_window_exponents(_aug_rhs, c, y, edges, rtol, atol)


def _scipy_window_exponents(aug_rhs, c, y, edges: list[float], rtol: float, atol: float) -> np.ndarray:
    """``trajectory="scipy"`` of :func:`tangent_window_exponents`: the augmented state y
    (state and unit tangent at tau = 0) through ``scipy.integrate.DOP853``, the tangent
    renormalised after every step; the mean log-growth rate over each [edges[i], edges[i + 1]]."""
    from scipy.integrate import DOP853

    def fun(t, y):
        out = np.empty(12)
        aug_rhs(y, c, out)
        return out

    out = []
    for i, (t0, t1) in enumerate(zip([0.0] + edges[:-1], edges)):
        total = 0.0
        if t1 > t0:
            solver = DOP853(fun, t0, y, t1, rtol=rtol, atol=atol)
            while solver.status == "running":
                solver.step()
                n = float(np.linalg.norm(solver.y[6:]))
                total += math.log(n)
                solver.y[6:] /= n
                solver.f[6:] /= n
            if solver.status != "finished":
                raise RuntimeError(f"tangent_lyapunov: DOP853 failed at tau={solver.t}")
            y = solver.y.copy()
        if i > 0:
            out.append(total / (t1 - t0))
    return np.array(out)


def window_exponents(params: Parameters | Sequence[Parameters], windows: Sequence[tuple[float, float]],
                     **simulate_kw) -> np.ndarray:
    """Finite-time Benettin exponents of the RK4 kernel over each window, batched.

    The kernel accumulates the exponent over tau_permanent <= tau <= tau_end,
    so the window [a, b] is the run with tau_permanent = a, tau_end = b (every
    run starts from the same initial state, so its trajectory up to b is the
    same in every window's run).  All runs go into one
    :func:`~vivnes.numerics.integrate.simulate` call; the cost is the sum of the b's.

    Parameters
    ----------
    params : one design or several (their own tau_permanent and tau_end are replaced)
    windows : the (a, b) pairs [tau]
    simulate_kw : ``lyap_d0``, ``lyap_renorm``, ``blowup_bound``, ... for simulate

    Returns
    -------
    numpy.ndarray
        (n_params, n_windows) exponents [1/tau]; NaN where a run blew up
    """
    plist = [params] if isinstance(params, Parameters) else list(params)
    runs = [p.replace(tau_permanent=float(a), tau_end=float(b)) for p in plist for a, b in windows]
    kw = {k: v for k, v in simulate_kw.items() if k not in ("lyapunov", "record", "locked")}
    res = simulate(runs, lyapunov=True, **kw)
    return res.lyapunov.reshape(len(plist), len(windows))


def chaotic_sample(maps: dict, n: int, regime: str = "chaotic") -> pd.DataFrame:
    """Up to ``n`` points of each regime map whose ``regime`` is ``regime``,
    evenly spread over the map's rows in order (deterministic).

    ``maps``: map name -> table with the design columns (U, m_r, r_r,
    zeta_theta), ``regime`` and ``lyapunov``.  Returns those rows with a ``map``
    column in front.
    """
    parts = []
    for name, df in maps.items():
        hit = df[df.regime == regime]
        hit = hit.assign(row=hit.index).reset_index(drop=True)
        if len(hit) > n:
            hit = hit.iloc[np.unique(np.linspace(0, len(hit) - 1, n).round().astype(int))]
        hit = hit.copy()
        hit.insert(0, "map", name)
        parts.append(hit)
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()


#: Columns of :func:`review_table`.
REVIEW_COLUMNS = ("kind", "case", "expected", "m_r", "r_r", "zeta_theta", "U", "method",
                  "tau_start", "tau_end", "lyapunov")


def _row(kind, case, expected, p, method, w, lam) -> tuple:
    """One row of :func:`review_table` (:data:`REVIEW_COLUMNS`)."""
    return (kind, case, expected, p.m_r, p.r_r, p.zeta_theta, p.U, method, float(w[0]), float(w[1]),
            float(lam))


def _nearby(p: Parameters, m: int, rel: float) -> list[Parameters]:
    """``m`` starts near ``p``'s: eta(0) scaled by 1 + k ``rel``, k = 1..m."""
    return [p.replace(eta0=p.eta0 * (1 + k * rel)) for k in range(1, m + 1)]


def _check_rows(cases: dict, cw: tuple, tol: dict, log, simulate_kw: dict) -> list[tuple]:
    """Every case over the check window ``cw`` by the three methods."""
    names = list(cases)
    kern = window_exponents([cases[n][1] for n in names], [cw], **simulate_kw)[:, 0]
    renorm = int(simulate_kw.get("lyap_renorm", 10))
    rows = []
    for n, lam in zip(names, kern):
        expected, p = cases[n]
        rows += [_row("check", n, expected, p, "kernel", cw, lam),
                 _row("check", n, expected, p, "rk4_tangent", cw,
                      tangent_lyapunov(p, cw, trajectory="rk4", renorm=renorm)),
                 _row("check", n, expected, p, "dop853_tangent", cw, tangent_lyapunov(p, cw, **tol))]
        if log is not None:
            log.info("check %s: %s", n, [round(r[-1], 5) for r in rows[-3:]])
    return rows


def _member_rows(cases: dict, cw: tuple, members: int, rel: float, tol: dict, log,
                 simulate_kw: dict) -> list[tuple]:
    """The nearby starts ``<case>~k`` of the chaotic cases over ``cw``, by the kernel and DOP853."""
    rows = []
    for n, (expected, p) in cases.items():
        if expected != "chaotic" or members < 1:
            continue
        starts = _nearby(p, members, rel)
        kern = window_exponents(starts, [cw], **simulate_kw)[:, 0]
        for k, (q, lam) in enumerate(zip(starts, kern), start=1):
            rows += [_row("check", f"{n}~{k}", expected, q, "kernel", cw, lam),
                     _row("check", f"{n}~{k}", expected, q, "dop853_tangent", cw,
                          tangent_lyapunov(q, cw, **tol))]
        if log is not None:
            log.info("check %s: %d nearby starts", n, members)
    return rows


def _window_rows(cases: dict, sample: dict, windows: list, ensemble: int, rel: float,
                 dop853_windows: bool, tol: dict, simulate_kw: dict) -> list[tuple]:
    """The kernel by window for the chaotic cases, the sample and the ensemble (one batch),
    then DOP853's own trajectory by window for the chaotic cases if ``dop853_windows``."""
    chaotic = [n for n, (expected, _) in cases.items() if expected == "chaotic"]
    runs = [(n, "window", "chaotic", cases[n][1]) for n in chaotic]
    runs += [(label, "window", reg, p) for label, (reg, p) in sample.items()]
    runs += [(f"{n}~{k}", "ensemble", "chaotic", q)
             for n in chaotic for k, q in enumerate(_nearby(cases[n][1], ensemble, rel), 1)]
    lam = window_exponents([r[3] for r in runs], windows, **simulate_kw)
    rows = [_row(kind, n, reg, p, "kernel", w, v)
            for (n, kind, reg, p), row in zip(runs, lam) for w, v in zip(windows, row)]
    for n in chaotic if dop853_windows else []:
        p = cases[n][1]
        rows += [_row("window", n, "chaotic", p, "dop853_tangent", w, v)
                 for w, v in zip(windows, tangent_window_exponents(p, windows, **tol))]
    return rows


def review_table(cases: dict, sample: dict, *, check_window=(1000.0, 2000.0),
                 windows: Sequence[tuple[float, float]] = (), ensemble: int = 0,
                 ensemble_rel: float = 1e-6, check_members: int = 0, dop853_windows: bool = False,
                 rtol: float = 1e-10, atol: float = 1e-12, log=None, **simulate_kw) -> pd.DataFrame:
    """The Lyapunov review: the independent check, finite-time exponents by window,
    and an ensemble of nearby starts, as one long table (:data:`REVIEW_COLUMNS`).

    Rows by ``kind``:

    * ``check``: every case of ``cases`` over ``check_window``, by the three
      methods ``kernel``, ``rk4_tangent`` and ``dop853_tangent`` (the kernel's run
      with tau_permanent, tau_end = the window; :data:`vivnes.present.reports.LYAPUNOV_METHODS`);
      for a case expected chaotic also its nearby starts ``<name>~k``,
      k = 1..``check_members`` (see ``ensemble``), by the kernel and DOP853: a
      chaotic transient may end inside the window on one trajectory and not
      on another, so the exponent is compared as a statistic over these starts;
    * ``window``: the kernel's exponent in each of ``windows`` for the cases
      expected chaotic and for every point of ``sample`` (also DOP853's own
      trajectory for the chaotic cases if ``dop853_windows``: slow);
    * ``ensemble``: the kernel's exponent by window for ``ensemble`` starts of
      each chaotic case with eta(0) scaled by 1 + k ``ensemble_rel``, k = 1..ensemble
      (case ``<name>~k``).

    Parameters
    ----------
    cases : name -> (expected regime, :class:`Parameters`)
    sample : label -> (regime found by the map, :class:`Parameters`)
    simulate_kw : ``lyap_d0``, ``lyap_renorm``, ... for the kernel

    Returns
    -------
    pandas.DataFrame
        one row per (case, method, window); ``lyapunov`` in [1/tau]
    """
    cw = tuple(map(float, check_window))
    tol = {"rtol": rtol, "atol": atol}
    rows = _check_rows(cases, cw, tol, log, simulate_kw)
    rows += _member_rows(cases, cw, check_members, ensemble_rel, tol, log, simulate_kw)
    windows = [tuple(map(float, w)) for w in windows]
    if windows:
        rows += _window_rows(cases, sample, windows, ensemble, ensemble_rel, dop853_windows, tol,
                             simulate_kw)
    return pd.DataFrame(rows, columns=list(REVIEW_COLUMNS))


__all__ = ["COEFFICIENTS", "equations", "coefficients", "rhs_and_jacobian", "tangent_lyapunov",
           "tangent_window_exponents", "window_exponents", "chaotic_sample",
           "review_table", "REVIEW_COLUMNS"]
