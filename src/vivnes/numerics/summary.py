"""The summary a trajectory reduces to: the contract both integrators fill.

Each integrator (:mod:`vivnes.numerics.integrate`, fixed-step RK4 in lockstep lanes, and
:mod:`vivnes.numerics.dop853`, adaptive DOP853 sampled by dense output) hands every sample
of the permanent regime tau >= tau_permanent to :func:`add_sample` and every local
maximum of eta to :func:`add_peak`, and builds its result with :func:`batch_result`:
so both produce the same :class:`BatchResult` from the same samples.

What the summary needs of a model is six numbers per sample besides the counts:
eta, the absorber's coordinate x and velocity x' (theta, theta' for the NES, xi, xi'
for the TMD and the cubic NES), the two energies (E_LO of the cylinder and wake,
E_abs of the absorber, both by k D^2; :func:`add_sample`) and two powers (the
absorber damper's dissipation and the fluid force's work on the cylinder, by
k D^2 omega; :func:`add_power`).  The energies are the model's to compute
(:func:`vivnes.model.equations.energies` for the NES, :func:`vivnes.model.equations.energies_translational`
for the others); the summary is the same for any absorber, so an absorber is a
choice of right-hand side and energy function.

Layouts (compile-time integer constants, for the compiled kernels):

* the per-trajectory coefficient row ``C_*`` (:func:`coefficients`): Eq. (2)'s
  coefficients, ``NCOEF`` of them;
* the accumulator array: ``NACC`` sums, minima and maxima per lane, flat, column c
  of lane j at ``c * LANES + j`` (one lane: j = 0).  A block of up to ``LANES``
  lanes shares one array (:mod:`vivnes.numerics.integrate`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from vivnes.model.equations import translational_coefficients
from vivnes.model.params import Parameters
from vivnes.jit.target import njit

# Columns of a trajectory's coefficient row (:func:`coefficients`): Eq. (2)'s, then the
# translational absorber's dashpot, linear and cubic spring (vivnes.model.equations.eom_translational;
# 0 for the rotational NES) and the damper's dissipation coefficient C_DAMP (docs/model.md §16.4).
C_A, C_RR, C_ZETA, C_CD, C_CL, C_ZT, C_LAM, C_OM, C_A0, C_DA, C_K1, C_K3, C_DAMP = range(13)
NCOEF = 13

#: The models a block of lanes runs (a compile-time choice of the kernels, docs/model.md §16.5).
ROTATIONAL, LOCKED, TRANSLATIONAL = range(3)

# Columns of the accumulators.  ETA_MEAN is the running mean of Welford's update for
# ETA_M2 (it is not reported); TD_* are theta' (the absorber's velocity), TH_* theta.
(N_SAMPLES, ETA_MEAN, ETA_M2, E_LO, E_NES, E_TOT, SHARE, SHARE_MAX,
 TD_MEAN, TD_M2, TD_ABS, TD_ABS_MAX,
 TH_START, TH_END, TH_MIN, TH_MAX, PK_MIN, PK_MAX, N_PEAKS,
 LYAP, LYAP_T, TAU_BLOWUP, W_DAMP, W_FLUID) = range(24)
NACC = 24

LANES = 64  # most lanes one accumulator array holds (the RK4 kernel's block width)


def coefficients(p: Parameters) -> np.ndarray:
    """The coefficient row (columns ``C_*``) of one parameter set."""
    row = np.empty(NCOEF)
    row[C_A], row[C_RR], row[C_ZETA], row[C_CD] = p.a, p.r_r, p.zeta, p.c_d
    row[C_CL], row[C_ZT], row[C_LAM], row[C_OM] = p.c_l, p.zeta_theta, p.lam, p.Omega
    row[C_A0] = p.A0
    if p.absorber == "rotational":
        row[C_DA], row[C_K1], row[C_K3] = 0.0, 0.0, 0.0
        row[C_DAMP] = 2.0 * p.zeta_theta * p.a * p.r_r ** 2
    else:
        row[C_DA], row[C_K1], row[C_K3] = translational_coefficients(p.absorber, p.f, p.zeta_a, p.kappa)
        row[C_DAMP] = p.a * row[C_DA]
    return row


def model_of(p: Parameters, locked: bool) -> int:
    """The model code (``ROTATIONAL``, ``LOCKED``, ``TRANSLATIONAL``) of one row: a locked
    row runs the locked baseline whatever its absorber."""
    if locked:
        return LOCKED
    return ROTATIONAL if p.absorber == "rotational" else TRANSLATIONAL


@njit(cache=True, error_model="numpy")
def _max(a, b):
    """max(a, b) as numba's builtin computes it (b if b > a else a), written out:
    the builtin kept LLVM from vectorising the lane loop (numba 0.68)."""
    return b if b > a else a


@njit(cache=True, error_model="numpy")
def _min(a, b):
    """min(a, b) as numba's builtin computes it (b if b < a else a); see :func:`_max`."""
    return b if b < a else a


@njit(cache=True, inline="always", error_model="numpy")
def add_sample(A, j, eta, x, x_d, e_lo, e_abs, inv_n, first):
    """Add one permanent-regime sample to the sums of lane j of A: eta [-], the
    absorber's coordinate x [rad] and velocity x_d [rad per unit tau], the energies
    e_lo, e_abs [-]; inv_n = 1 / (the sample's count), ``first`` for the first.
    Branch-free, so a loop over lanes vectorises."""
    d = eta - A[ETA_MEAN * LANES + j]
    A[ETA_MEAN * LANES + j] += d * inv_n
    A[ETA_M2 * LANES + j] += d * (eta - A[ETA_MEAN * LANES + j])
    e = e_lo + e_abs
    share = 100.0 * e_abs / e if e > 0.0 else 0.0
    A[E_LO * LANES + j] += e_lo
    A[E_NES * LANES + j] += e_abs
    A[E_TOT * LANES + j] += e
    A[SHARE * LANES + j] += share
    A[SHARE_MAX * LANES + j] = _max(A[SHARE_MAX * LANES + j], share)
    d = x_d - A[TD_MEAN * LANES + j]
    A[TD_MEAN * LANES + j] += d * inv_n
    A[TD_M2 * LANES + j] += d * (x_d - A[TD_MEAN * LANES + j])
    A[TD_ABS * LANES + j] += abs(x_d)
    A[TD_ABS_MAX * LANES + j] = _max(A[TD_ABS_MAX * LANES + j], abs(x_d))
    A[TH_START * LANES + j] = x if first else A[TH_START * LANES + j]
    A[TH_END * LANES + j] = x
    A[TH_MIN * LANES + j] = _min(A[TH_MIN * LANES + j], x)
    A[TH_MAX * LANES + j] = _max(A[TH_MAX * LANES + j], x)


@njit(cache=True, inline="always", error_model="numpy")
def add_power(A, j, p_damp, p_fluid):
    """Add one permanent-regime sample's powers to lane j of A: the absorber damper's
    dissipation p_damp and the fluid force's work rate p_fluid, both by k D^2 omega
    (:func:`vivnes.model.equations.damper_power`, :func:`vivnes.model.equations.fluid_power`)."""
    A[W_DAMP * LANES + j] += p_damp
    A[W_FLUID * LANES + j] += p_fluid


@njit(cache=True, error_model="numpy")
def is_peak(eta_m2, eta_m1, eta):
    """Is the middle of three consecutive eta samples a local maximum: above the
    earlier, not below the later (the rule of :func:`vivnes.study.metrics.local_maxima`)?
    Branch-free (``&``, not ``and``), so a loop over lanes vectorises."""
    return (eta_m1 > eta_m2) & (eta_m1 >= eta)


@njit(cache=True, error_model="numpy")
def add_peak(A, j, peaks, row, npk, eta_max):
    """Record the npk-th local maximum eta_max of lane j: stored in peaks[row] while
    there is room, always counted in A's extrema.  Returns the new count.  (Not
    inlined: it runs once per oscillation, and the per-lane loop that tests for
    maxima stays free of array arguments, whose reference counting cost more
    than the test.)"""
    if npk < peaks.shape[1]:
        peaks[row, npk] = eta_max
    A[PK_MIN * LANES + j] = _min(A[PK_MIN * LANES + j], eta_max)
    A[PK_MAX * LANES + j] = _max(A[PK_MAX * LANES + j], eta_max)
    return npk + 1


@njit(cache=True, error_model="numpy")
def init_acc(A):
    """The accumulators' starting values (identities of their sums, minima and maxima)
    in every lane of the flat (NACC * LANES) array A."""
    A[:] = 0.0
    for j in range(LANES):
        A[SHARE_MAX * LANES + j] = -math.inf
        A[TD_ABS_MAX * LANES + j] = -math.inf
        A[TH_MIN * LANES + j] = math.inf
        A[TH_MAX * LANES + j] = -math.inf
        A[PK_MIN * LANES + j] = math.inf
        A[PK_MAX * LANES + j] = -math.inf
        A[TAU_BLOWUP * LANES + j] = math.nan


@dataclass
class BatchResult:
    """Summary (and optionally full states) of N trajectories, in input order.

    All per-trajectory arrays have length N; quantities are over the permanent regime
    tau >= tau_permanent and dimensionless (lengths by D, energies by k D^2, tau = omega t).

    Attributes
    ----------
    A : ndarray of float, shape (N,)
        sqrt(2) std(eta), the characteristic amplitude A/D [-] (paper Sec. 3).
    E_LO, E_NES, E : ndarray of float, shape (N,)
        Mean energies [-] (E_NES: the absorber's, whichever it is).
    nes_share, nes_share_max : ndarray of float, shape (N,)
        Mean and maximum of the instantaneous absorber share 100 E_NES / E [%].
    theta_dot_mean, theta_dot_std, theta_dot_abs_mean, theta_dot_abs_max : ndarray of float, shape (N,)
        Statistics of theta' [rad per unit tau].
    theta_min, theta_max : ndarray of float, shape (N,)
        Range of theta [rad].
    revolutions : ndarray of float, shape (N,)
        Net turns (theta_end - theta_start) / 2 pi [-].
    n_peaks : ndarray of int, shape (N,)
        Number of local maxima of eta.
    peaks : ndarray of float, shape (N, max_peaks)
        Their values, NaN-padded (``peaks_truncated`` marks rows where more maxima existed
        than were kept).
    peak_min, peak_max : ndarray of float, shape (N,)
        Smallest and largest maximum (over all, kept or not) [-].
    lyapunov : ndarray of float, shape (N,)
        Largest Lyapunov exponent [1/tau] (NaN unless ``lyapunov=True``, and always NaN on
        locked-baseline rows, which carry no shadow trajectory).
    blew_up : ndarray of bool, shape (N,); tau_blowup : ndarray of float, shape (N,)
        Blow-up flag and the tau where it happened (NaN if none).
    final_state : ndarray of float, shape (N, 6)
        State at the last step reached.
    locked : ndarray of bool, shape (N,)
        Whether each row is the locked baseline.
    dissipated, fluid_work : ndarray of float, shape (N,)
        Energy dissipated by the absorber's damper, and the work of the fluid force on the
        cylinder, over the permanent regime, by k D^2 (rectangle rule: dt times the sum of
        the samples' powers; docs/model.md §16.4).
    dissipated_share : ndarray of float, shape (N,)
        100 dissipated / fluid_work [%].
    tau : ndarray of float, shape (n_steps + 1,); states : ndarray of float, shape (N, n_steps + 1, 6)
        The grid and the states on it, only with ``record=True`` (else None).
    """

    A: np.ndarray
    E_LO: np.ndarray
    E_NES: np.ndarray
    E: np.ndarray
    nes_share: np.ndarray
    nes_share_max: np.ndarray
    theta_dot_mean: np.ndarray
    theta_dot_std: np.ndarray
    theta_dot_abs_mean: np.ndarray
    theta_dot_abs_max: np.ndarray
    theta_min: np.ndarray
    theta_max: np.ndarray
    revolutions: np.ndarray
    n_peaks: np.ndarray
    peaks: np.ndarray
    peaks_truncated: np.ndarray
    peak_min: np.ndarray
    peak_max: np.ndarray
    lyapunov: np.ndarray
    blew_up: np.ndarray
    tau_blowup: np.ndarray
    final_state: np.ndarray
    locked: np.ndarray
    dissipated: np.ndarray
    fluid_work: np.ndarray
    dissipated_share: np.ndarray
    tau: np.ndarray | None = None
    states: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.A)

    def peaks_of(self, i: int) -> np.ndarray:
        """The kept eta maxima of trajectory i (bifurcation-diagram points)."""
        return self.peaks[i, : min(int(self.n_peaks[i]), self.peaks.shape[1])]

    def take(self, idx) -> "BatchResult":
        """The rows ``idx`` (an index array or slice) as a new result."""
        out = {}
        for name, val in self.__dict__.items():
            if name == "tau" or val is None:
                out[name] = val
            else:
                out[name] = val[idx]
        return BatchResult(**out)


def batch_result(acc: np.ndarray, peaks: np.ndarray, final: np.ndarray, locked: np.ndarray,
                 lyapunov: bool, states: np.ndarray | None = None,
                 dt: float | None = None, row_dt: np.ndarray | None = None) -> BatchResult:
    """The :class:`BatchResult` of N trajectories from their accumulators.

    ``acc``: (N, NACC) rows of the accumulator columns; ``peaks``: (N, max_peaks) the
    kept maxima (NaN-padded); ``final``: (N, 6) the last states; ``locked``: (N,)
    baseline flags; ``lyapunov``: whether LYAP, LYAP_T hold an estimate; ``states``:
    the recorded (N, n_steps + 1, 6) states on the grid of step ``dt`` [tau], if any;
    ``row_dt``: (N,) each row's step [tau], which turns the power sums into energies
    (without it they are NaN).  A row whose TAU_BLOWUP is finite blew up: its metrics are NaN.
    """
    blew = np.isfinite(acc[:, TAU_BLOWUP])
    nan_if = lambda x: np.where(blew, np.nan, x)  # noqa: E731
    nperm = acc[:, N_SAMPLES]
    npk = acc[:, N_PEAKS].astype(np.int64)
    peaks = peaks.copy()
    peaks[blew] = np.nan
    tau = None if states is None else np.arange(states.shape[1]) * dt
    step = np.full(len(acc), np.nan) if row_dt is None else np.asarray(row_dt, dtype=np.float64)
    w_damp, w_fluid = nan_if(acc[:, W_DAMP] * step), nan_if(acc[:, W_FLUID] * step)
    with np.errstate(invalid="ignore", divide="ignore"):
        return BatchResult(
            A=nan_if(np.sqrt(2.0 * acc[:, ETA_M2] / nperm)),
            E_LO=nan_if(acc[:, E_LO] / nperm),
            E_NES=nan_if(acc[:, E_NES] / nperm),
            E=nan_if(acc[:, E_TOT] / nperm),
            nes_share=nan_if(acc[:, SHARE] / nperm),
            nes_share_max=nan_if(acc[:, SHARE_MAX]),
            theta_dot_mean=nan_if(acc[:, TD_MEAN]),
            theta_dot_std=nan_if(np.sqrt(acc[:, TD_M2] / nperm)),
            theta_dot_abs_mean=nan_if(acc[:, TD_ABS] / nperm),
            theta_dot_abs_max=nan_if(acc[:, TD_ABS_MAX]),
            theta_min=nan_if(acc[:, TH_MIN]),
            theta_max=nan_if(acc[:, TH_MAX]),
            revolutions=nan_if((acc[:, TH_END] - acc[:, TH_START]) / (2.0 * np.pi)),
            n_peaks=np.where(blew, 0, npk),
            peaks=peaks,
            peaks_truncated=(npk > peaks.shape[1]) & ~blew,
            peak_min=nan_if(np.where(npk > 0, acc[:, PK_MIN], np.nan)),
            peak_max=nan_if(np.where(npk > 0, acc[:, PK_MAX], np.nan)),
            lyapunov=(np.where(blew | locked, np.nan, acc[:, LYAP] / acc[:, LYAP_T]) if lyapunov
                      else np.full(len(acc), np.nan)),
            blew_up=blew,
            tau_blowup=acc[:, TAU_BLOWUP].copy(),
            final_state=final,
            locked=locked,
            dissipated=w_damp,
            fluid_work=w_fluid,
            dissipated_share=100.0 * w_damp / w_fluid,
            tau=tau,
            states=states,
        )


def concat(results: Sequence[BatchResult]) -> BatchResult:
    """Rows of several results (with the same ``max_peaks``), in order; no states."""
    out = {}
    for name in BatchResult.__dataclass_fields__:
        if name in ("tau", "states"):
            out[name] = None
        else:
            out[name] = np.concatenate([getattr(r, name) for r in results])
    return BatchResult(**out)


__all__ = ["BatchResult", "batch_result", "concat", "coefficients", "model_of", "add_sample",
           "add_power", "is_peak", "add_peak", "init_acc", "LANES", "NCOEF", "NACC"]
