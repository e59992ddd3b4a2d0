"""The kernel's Lyapunov exponent against the variational equations, and the window tools.

The chaotic and periodic cases are the Fig 6 and Fig 3 examples of config.yaml
(``regimes.fig06``, ``regimes.fig03``) with the paper's run settings, which are
the :class:`~vivnes.model.params.Parameters` defaults.
"""
import math

import numpy as np
import pandas as pd
import pytest

from vivnes import Parameters
from vivnes.numerics.integrate import simulate
from vivnes.config.settings import lyapunov_windows as windows
from vivnes.numerics.lyapunov import (chaotic_sample, rhs_and_jacobian, tangent_lyapunov,
                             tangent_window_exponents, window_exponents)
from vivnes.analysis.lyapunov_review import chaos_end
from vivnes.model.equations import eom_nes

FIG06 = Parameters(m_r=0.1, r_r=0.1, zeta_theta=0.0, U=1.5)   # chaotic example
FIG03 = Parameters(m_r=0.2, r_r=0.1, zeta_theta=0.2, U=1.40)  # periodic example
THRESHOLD = 0.01  # classifier.lyapunov_min [1/tau]


def f_eom(p, y):
    e, t, q = eom_nes(*y, p.a, p.r_r, p.zeta, p.c_d, p.c_l, p.zeta_theta, p.lam, p.Omega, p.A0)
    return np.array([y[1], e, y[3], t, y[5], q])


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_sympy_jacobian_matches_finite_differences_of_eom_nes(seed):
    rng = np.random.default_rng(seed)
    p = Parameters(m_r=rng.uniform(0.01, 0.5), r_r=rng.uniform(0.05, 0.5),
                   zeta_theta=rng.uniform(0, 0.3), U=rng.uniform(0.8, 2.0))
    for _ in range(10):
        y = rng.normal(size=6) * [0.3, 0.3, 3, 1, 2, 2]
        f, J = rhs_and_jacobian(p, y)
        np.testing.assert_allclose(f, f_eom(p, y), rtol=1e-12, atol=1e-13)
        h = 1e-6
        fd = np.column_stack([(f_eom(p, y + h * e) - f_eom(p, y - h * e)) / (2 * h) for e in np.eye(6)])
        np.testing.assert_allclose(J, fd, rtol=1e-6, atol=1e-7)


@pytest.mark.slow  # sympy's derivation, about a second
def test_the_compiled_jacobian_is_what_sympy_derives_now():
    """vivnes/numerics/jacobian.py is generated from the symbolic Eq. (2)
    (vivnes.numerics.symbolic.equations) and committed, so that no job derives or compiles it
    at run time; an edit of the derivation without regenerating it is refused here."""
    from vivnes.numerics.symbolic import JACOBIAN_FILE, jacobian_source

    assert JACOBIAN_FILE.read_text() == jacobian_source(), "run: python tools/generate_jacobian.py"


@pytest.mark.parametrize("trajectory", ["dop853", "rk4"])
def test_known_exponent_of_the_damped_cylinder(trajectory):
    """Without lift (C_L0 = 0) and wake feedback into q (A0 = 0), started at
    theta = theta' = q = q' = 0, the tangent space (d eta, d eta') is invariant
    and obeys the linear damped oscillator d eta'' + (2 zeta + c_d) d eta' + d eta = 0:
    its exponent is exactly -(2 zeta + c_d) / 2."""
    p = Parameters(m_r=0.1, r_r=0.1, zeta_theta=0.1, U=1.5, C_L0=0.0, A0=0.0, theta0=0.0)
    exact = -(2 * p.zeta + p.c_d) / 2
    lam = tangent_lyapunov(p, (100.0, 400.0), trajectory=trajectory, v0=[1, 0, 0, 0, 0, 0])
    assert exact < -0.005
    assert lam == pytest.approx(exact, rel=0.01)


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_chaotic_fig06_agrees_with_the_kernel():
    """Window tau 1000-2000.  Fig 6's chaos is a transient whose end moves with
    any perturbation (roundoff included), so one DOP853 trajectory may leave it
    inside the window while the kernel's does not: the exponent is compared as a
    statistic, the mean over the starts chaotic in the window, from the paper's
    start and five nearby ones (eta(0) (1 + k 1e-6)).  Along the kernel's own RK4
    trajectory the exact tangent must match its two-trajectory estimate closely."""
    W = (1000.0, 2000.0)
    starts = [FIG06.replace(eta0=FIG06.eta0 * (1 + k * 1e-6)) for k in range(6)]
    kernel = window_exponents(starts, [W])[:, 0]
    own = np.array([tangent_lyapunov(p, W, trajectory="dop853") for p in starts])
    assert kernel[0] > THRESHOLD
    assert (kernel > THRESHOLD).sum() >= 3 and (own > THRESHOLD).sum() >= 3
    mk, md = kernel[kernel > THRESHOLD].mean(), own[own > THRESHOLD].mean()
    assert md == pytest.approx(mk, rel=0.20)
    # same trajectory: only the finite separation (d0 = 1e-8) of the kernel differs
    same = tangent_lyapunov(FIG06, W, trajectory="rk4")
    assert same == pytest.approx(kernel[0], rel=1e-3)


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_compiled_dop853_is_scipys():
    W = [(100.0, 200.0), (200.0, 300.0)]
    np.testing.assert_allclose(tangent_window_exponents(FIG03, W, trajectory="dop853"),
                               tangent_window_exponents(FIG03, W, trajectory="scipy"), rtol=1e-5)


def test_periodic_fig03_is_below_the_chaos_threshold():
    kernel = simulate(FIG03, lyapunov=True).lyapunov[0]
    own = tangent_lyapunov(FIG03, (1000.0, 2000.0))
    same = tangent_lyapunov(FIG03, (1000.0, 2000.0), trajectory="rk4")
    assert max(abs(kernel), abs(own), abs(same)) < THRESHOLD


def test_window_exponents_are_the_single_runs():
    W = [(1000.0, 1500.0), (1500.0, 2000.0)]
    got = window_exponents([FIG06, FIG03], W)
    for i, p in enumerate([FIG06, FIG03]):
        for j, (a, b) in enumerate(W):
            one = simulate(p.replace(tau_permanent=a, tau_end=b), lyapunov=True).lyapunov[0]
            assert got[i, j] == pytest.approx(one, rel=1e-12, abs=1e-15)


def test_tangent_windows_are_consecutive_pieces():
    W = [(1000.0, 1200.0), (1200.0, 1500.0)]
    parts = tangent_window_exponents(FIG03, W, trajectory="rk4")
    whole = tangent_lyapunov(FIG03, (1000.0, 1500.0), trajectory="rk4")
    assert (200 * parts[0] + 300 * parts[1]) / 500 == pytest.approx(whole, rel=1e-9, abs=1e-12)
    with pytest.raises(ValueError, match="consecutive"):
        tangent_window_exponents(FIG03, [(1000.0, 1200.0), (1300.0, 1500.0)])


def test_windows_and_chaos_end():
    W = windows(1000, 5000, 1000)
    assert W == [(1000, 2000), (2000, 3000), (3000, 4000), (4000, 5000)]
    with pytest.raises(ValueError):
        windows(1000, 4500, 1000)
    assert chaos_end(W, [0.2, 0.005, 0.2, 0.001], THRESHOLD) == 4000  # below and staying below
    assert chaos_end(W, [0.2, 0.2, 0.001, 0.0], THRESHOLD) == 3000
    assert math.isnan(chaos_end(W, [0.2, 0.001, 0.0, 0.2], THRESHOLD))  # persists
    assert chaos_end(W, [0.0, 0.0, 0.0, 0.0], THRESHOLD) == 1000


def test_chaotic_sample_is_spread_and_deterministic():
    df = pd.DataFrame({"U": np.arange(10.0), "regime": ["chaotic", "SMR"] * 5})
    s = chaotic_sample({"rr": df, "mr": df.iloc[:3]}, 3)
    assert s["map"].tolist() == ["rr"] * 3 + ["mr"] * 2
    assert s.U.tolist() == [0.0, 4.0, 8.0, 0.0, 2.0]


def test_review_table_and_report_on_short_windows():
    from vivnes.numerics.lyapunov import review_table
    from vivnes.analysis.lyapunov_review import check_verdicts
    from vivnes.present.reports import lyapunov_markdown

    short = dict(tau_permanent=30.0, tau_end=60.0)
    cases = {"fig06": ("chaotic", FIG06.replace(**short)), "fig03": ("periodic", FIG03.replace(**short))}
    sample = {"mr:7": ("chaotic", Parameters(m_r=0.02, r_r=0.05, zeta_theta=0.1, U=1.5, **short))}
    W = windows(30.0, 90.0, 30.0)
    t = review_table(cases, sample, check_window=(30.0, 60.0), windows=W, ensemble=2, check_members=2)
    n = t.groupby("kind").size().to_dict()
    assert n == {"check": 3 + 3 + 2 * 2, "window": 2 * len(W), "ensemble": 2 * len(W)}
    v = check_verdicts(t, THRESHOLD, 0.2).set_index("case")
    assert v.loc["fig06", "starts"] == 3 and math.isnan(v.loc["fig03", "starts"])
    md = lyapunov_markdown(t, THRESHOLD, 0.2)
    assert md.startswith("# The largest Lyapunov exponent") and "fig06:" in md and "Map sample" in md
    for case, r in v.iterrows():  # each method's exponent under its own label
        assert len({r.kernel, r.dop853_tangent, r.rk4_tangent}) == 3
        assert (f"(kernel {r.kernel:.4g}, DOP853 {r.dop853_tangent:.4g}, same-trajectory tangent "
                f"{r.rk4_tangent:.4g})") in md, case


def test_a_case_that_does_not_agree_says_why():
    """The report once said "does NOT agree" beside three equal exponents: the periodic
    example above the threshold.  Each line now gives the rule's reason."""
    from types import SimpleNamespace

    from vivnes.present.reports import _own_reason

    def row(expected, k, own, same, agrees):
        return SimpleNamespace(expected=expected, kernel=k, dop853_tangent=own, rk4_tangent=same,
                               rel_diff_dop853=abs(own - k) / abs(k), agrees=agrees)

    assert _own_reason(row("periodic", 0.011, 0.011, 0.011, False), 0.01, 0.2) == \
        "all three at or above 0.01 in magnitude: not periodic by the exponent"
    assert _own_reason(row("periodic", 0.002, 0.03, 0.001, False), 0.01, 0.2).startswith("DOP853 at or above")
    assert _own_reason(row("periodic", 0.002, 0.003, 0.001, True), 0.01, 0.2) == \
        "all three below 0.01 in magnitude"
    assert _own_reason(row("chaotic", 0.1, 0.005, 0.1, False), 0.01, 0.2) == "DOP853 not above 0.01"
    assert _own_reason(row("chaotic", 0.1, 0.15, 0.1, False), 0.01, 0.2) == \
        "both above 0.01, 50.0 % apart, more than 20 %"
    assert _own_reason(row("chaotic", 0.1, 0.11, 0.1, True), 0.01, 0.2) == "both above 0.01, 10.0 % apart"


def test_the_kernels_exponent_counts_the_permanent_regimes_intervals_as_the_tangent_does():
    """The shadow's renormalisation intervals that count are those inside [tau_permanent,
    tau_end], as the variational equations' window along the same RK4 trajectory: over a short
    window (20 intervals) one interval more or less moves the exponent by percents, the two
    methods agree to about 1e-6."""
    for tau_permanent in (100.0, 95.0):
        p = FIG06.replace(tau_end=120.0, tau_permanent=tau_permanent)
        kernel = simulate(p, lyapunov=True).lyapunov[0]
        assert kernel == pytest.approx(tangent_lyapunov(p, trajectory="rk4"), rel=1e-4)
