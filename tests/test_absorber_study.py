"""The absorber comparison (docs/model.md §17): the mistuning scalings against sympy, Den
Hartog's tuning, the generalised objective and swarm, the Lyapunov refusal, the verdict
rules, the config checks, and the study end to end on the tiny config."""
import math

import numpy as np
import pandas as pd
import pytest
import sympy as sp
import yaml

from vivnes import Parameters
from vivnes.analysis.absorber_verdicts import mechanism, mechanisms, verdicts, winners
from vivnes.analysis.absorber_verdicts import study_table
from vivnes.model.absorbers import DESIGN_FIELDS, MISTUNING, ROWS, den_hartog, mistuned
from vivnes.study.absorbers import at_bound, evaluate, evaluation_cases, nominal_design, objective
from vivnes.config.checks import absorber_problems, config_problems, schema_problems, variant_problems
from vivnes.numerics.integrate import simulate
from vivnes.io import read_metadata
from vivnes.numerics.lyapunov import tangent_lyapunov
from vivnes.present.mdhtml import markdown_html
from vivnes.model.equations import translational_coefficients
from vivnes.study.objective import Flow, Objective, landscape
from vivnes.present.reports import absorbers_markdown
from vivnes.study.swarm import run_pso
from wfhelp import REPO, copy_workflow, planned, smk, tiny_config

SHORT = Parameters(tau_end=60.0, tau_permanent=30.0)
FLOW = Flow("band", 0.9, 1.2, 3)
SCHEMA = str(REPO / "workflow" / "schemas" / "config.schema.yaml")


# ---- mistuning: how each dimensionless group scales, from its definition -------------------

w, d = sp.symbols("omega d", positive=True)
m_a, k_a, c_a, k_3, D, c_th, m_n, r_0 = sp.symbols("m_a k_a c_a k_3 D c_theta m_n r_0", positive=True)
#: docs/model.md §3.1 and §16.2: each group as a function of the structure's omega
GROUPS = {
    "rotational": {"r_r": lambda om: r_0 / D, "zeta_theta": lambda om: c_th / (2 * m_n * r_0 ** 2 * om)},
    "tmd": {"f": lambda om: sp.sqrt(k_a / m_a) / om,
            "zeta_a": lambda om: c_a / (2 * m_a * sp.sqrt(k_a / m_a))},
    "cubic": {"kappa": lambda om: k_3 * D ** 2 / (m_a * om ** 2), "zeta_a": lambda om: c_a / (2 * m_a * om)},
}


@pytest.mark.parametrize("absorber", list(GROUPS))
def test_each_group_scales_as_the_mistuning_table_says(absorber):
    for name, group in GROUPS[absorber].items():
        ratio = sp.simplify(group(w * (1 + d)) / group(w))
        assert sp.simplify(ratio - (1 + d) ** MISTUNING[absorber][name]) == 0, (absorber, name, ratio)


@pytest.mark.parametrize("absorber", ["tmd", "cubic"])
def test_mistuned_groups_give_the_true_structures_absorber_force(absorber):
    # F2 = -(V_a'(D xi) + c_a D omega xi') / (m_a omega^2 D) on the true structure, omega (1 + d)
    xi, xid = sp.symbols("xi xi_d")
    om = w * (1 + d)
    spring = k_a * D * xi if absorber == "tmd" else k_3 * (D * xi) ** 3
    F2_true = -(spring + c_a * D * om * xid) / (m_a * om ** 2 * D)
    vals = {w: 40.0, d: -0.2, m_a: 0.004, k_a: 6.0, c_a: 0.02, k_3: 3e4, D: 0.03, xi: 0.3, xid: -0.7}
    nominal = {n: float(g(w).subs(vals)) for n, g in GROUPS[absorber].items()}
    got = mistuned(nominal, absorber, vals[d])
    d_a, k_1, k3 = translational_coefficients(absorber, got.get("f", 0.0), got["zeta_a"],
                                              got.get("kappa", 0.0))
    F2_model = -d_a * vals[xid] - k_1 * vals[xi] - k3 * vals[xi] ** 3
    assert F2_model == pytest.approx(float(F2_true.subs(vals)), rel=1e-12)


def test_mistuned_keeps_the_nominal_design_at_zero_and_refuses_a_negative_frequency():
    design = {"f": 0.91, "zeta_a": 0.13}
    assert mistuned(design, "tmd", 0.0) == design
    assert mistuned(design, "tmd", 0.25) == pytest.approx({"f": 0.91 / 1.25, "zeta_a": 0.13})
    with pytest.raises(ValueError, match="detune"):
        mistuned(design, "tmd", -1.0)


# ---- Den Hartog ------------------------------------------------------------------------------

@pytest.mark.parametrize("m_r", [0.02, 0.1, 0.3])
def test_den_hartog_is_the_classical_tuning_in_this_models_omega(m_r):
    mu, w_p = sp.symbols("mu omega_p", positive=True)
    f = (w_p / (1 + mu)) / (w_p / sp.sqrt(1 + mu))  # omega_a / omega, omega = omega_p / sqrt(1 + mu)
    got = den_hartog(m_r)
    assert got["f"] == pytest.approx(float(f.subs(mu, m_r)), rel=1e-14)
    assert got["f"] == pytest.approx(1 / math.sqrt(1 + m_r), rel=1e-14)
    assert got["zeta_a"] == pytest.approx(math.sqrt(3 * m_r / (8 * (1 + m_r) ** 3)), rel=1e-14)
    assert nominal_design("tmd_den_hartog", m_r, 0.1) == got


# ---- the objective over any named fields, and the swarm ------------------------------------

def test_objective_over_tmd_fields_is_the_direct_integration():
    obj = objective("tmd", 0.1, SHORT, FLOW, 0.1)
    ev = obj.evaluate(0.95, 0.1).iloc[0]
    U = FLOW.speeds(SHORT, 0.1)
    des = simulate([SHORT.replace(absorber="tmd", m_r=0.1, f=0.95, zeta_a=0.1, U=u) for u in U])
    lo = simulate([SHORT.replace(m_r=0.1, U=u) for u in U], locked=True)
    assert ev.A == np.mean(des.A) and ev.A_LO == np.mean(lo.A)
    assert ev.S == pytest.approx(1 - np.mean(des.A) / np.mean(lo.A), rel=1e-14)
    assert 0.2 < ev.S < 1  # a tuned TMD suppresses


def test_a_log10_field_is_searched_in_log10_and_one_free_field_works():
    cubic = objective("cubic_nes", 0.1, SHORT, FLOW, 0.1)
    a = cubic.evaluate(2.0, 0.1).iloc[0]
    b = Objective(SHORT, 0.1, FLOW, names=("kappa", "zeta_a"), fixed={"absorber": "cubic", "m_r": 0.1})
    assert a.S == b.evaluate(100.0, 0.1).iloc[0].S
    paper = objective("rotational_nes_paper", 0.1, SHORT, FLOW, 0.1)
    grid = landscape(paper, np.array([0.05, 0.3]))
    two = Objective(SHORT, 0.1, FLOW).evaluate([0.1, 0.1], [0.05, 0.3])
    assert grid.S.tolist() == two.S.tolist()  # zeta_theta held at the Objective's
    res = run_pso(paper, "S", n_particles=3, iterations=2, c1=0.5, c2=0.3, w=0.9, seed=1,
                  bounds={"r_r": (0.05, 0.5)})
    assert set(res.best) == {"r_r"} and 0.05 <= res.best["r_r"] <= 0.5
    with pytest.raises(ValueError, match="free fields"):
        run_pso(paper, "S", n_particles=3, iterations=2, c1=0.5, c2=0.3, w=0.9, seed=1,
                bounds={"m_r": (0.01, 0.3), "r_r": (0.05, 0.5)})
    with pytest.raises(ValueError, match="both free and fixed"):
        Objective(SHORT, 0.1, FLOW, names=("m_r", "r_r"), fixed={"m_r": 0.1})


def test_evaluation_repeats_the_optimisers_S_and_scales_the_mistuned_design():
    opt = [{"row": r, "m_r": 0.1, "best": {n: 0.3 if n != "f" else 0.95 for n in ROWS[r].free},
            "S": 0.5, "optimum_from": "swarm", "bounds": {n: [0.05, 0.5] for n in ROWS[r].free}}
           for r in ROWS if ROWS[r].free]
    cases = evaluation_cases(opt, [0.1], [-0.1], 0.1)
    assert set(cases.optimum_from) == {"swarm", "den_hartog"}
    assert len(cases) == len(ROWS) * 2 and list(cases.absorber.unique()) == list(ROWS)
    tmd = cases[cases.absorber == "tmd"].set_index("detune")
    assert tmd.loc[-0.1, "f"] == pytest.approx(0.95 / 0.9) and tmd.loc[-0.1, "zeta_a"] == 0.3
    assert np.isnan(tmd.loc[0.0, "kappa"]) and np.isnan(tmd.loc[0.0, "r_r"])
    ev = evaluate(cases, SHORT, FLOW, Flow("band", 0.6, 1.6, 4))
    for r in ("rotational_nes", "tmd", "cubic_nes"):
        fields = opt[[o["row"] for o in opt].index(r)]["best"]
        S_opt = objective(r, 0.1, SHORT, FLOW, 0.1).evaluate_points(np.array([list(fields.values())])).S[0]
        assert ev[(ev.absorber == r) & (ev.detune == 0.0)].S.iloc[0] == S_opt
    assert set(ev.regime) <= {"locked", "periodic", "SMR", "rotation", "chaotic", "diverged"}
    assert ((ev.dissipated_share >= 0) & (ev.dissipated_share <= 100)).all()


# ---- Lyapunov: the variational equations are the rotational NES's only ---------------------

def test_tangent_lyapunov_refuses_a_translational_absorber():
    with pytest.raises(ValueError, match="absorber = 'tmd'"):
        tangent_lyapunov(SHORT.replace(absorber="tmd", f=1.0, zeta_a=0.1))


# ---- the verdict rules on a made-up table -----------------------------------------------------

def _table(residuals, detunes=(0.0,), S_wide=None):
    rows = []
    for (row, m), res in residuals.items():
        for dd in detunes:
            S = 1 - res * (1 + abs(dd))
            rows.append({"absorber": row, "m_r": m, "detune": dd, "S": S, "S_dop853": S,
                         "S_wide": S if S_wide is None else S_wide.get(row, S), "dissipated_share": 50.0,
                         "regime": "periodic", "peak_share": 10.0, "wide_holds_lockin": True,
                         **{f: np.nan for f in DESIGN_FIELDS}, "A": res, "A_LO": 1.0, "blew_up": False,
                         "at_bound": "f = 1.5 (upper)" if (row, m) == ("tmd", 0.2) else "",
                         "optimum_from": "rotational_nes_paper" if (row, m) == ("rotational_nes", 0.2)
                         else "swarm"})
    return study_table(pd.DataFrame(rows).drop(columns=["S_dop853"]),
                       pd.DataFrame(rows)[["absorber", "m_r", "detune", "S_dop853"]], 0.02)


def test_winners_and_verdicts_follow_their_rules():
    res = {(r, m): v for m in (0.1, 0.2)
           for r, v in zip(ROWS, (0.5, 0.6, 0.3 if m == 0.1 else 0.7, 0.4, 0.9))}
    t = _table(res, detunes=(0.0, 0.1), S_wide={"tmd": 0.01})
    w = winners(t)
    nominal = w[w.detune == 0.0].set_index("m_r")
    assert nominal.loc[0.1, "winner"] == "tmd" and nominal.loc[0.2, "winner"] == "tmd_den_hartog"
    assert nominal.loc[0.1, "ratio"] == pytest.approx(0.4 / 0.3)
    v = verdicts(t, 0.02).set_index("claim").verdict
    assert v["the rotational NES suppresses more than a TMD of equal mass (band S)"] == "partly"
    assert v["the rotational NES suppresses more than a cubic NES of equal mass (band S)"] == "holds"
    claim = ("the swarm of rotational_nes finds at least the optimum of rotational_nes_paper, a design "
             "inside its bounds (band S)")
    assert v[claim] == "partly"  # missed at m_r 0.2
    assert v["tmd's suppression comes from dissipation, not from moving the lock-in"] == "does not hold"
    assert v["every optimum's band S holds under a converged integrator (DOP853)"] == "holds"
    assert v["no optimum sits on a bound of its search (the bounds are wide enough)"] == "partly"
    study = {"band": {"Omega_lo": 0.85, "Omega_hi": 1.3, "n": 10}, "zeta_theta": 0.1,
             "wide": {"Omega_lo": 0.5, "Omega_hi": 2.0, "n": 31}, "bounds": {"tmd": {"f": [0.5, 1.5]}},
             "figure_m_r": 0.1, "wide_fraction": 0.5}
    md = absorbers_markdown(t, verdicts(t, 0.02), w, mechanisms(t), 0.02, study)
    assert "at m_r = 0.1, **tmd** (residual 0.3)" in md and "## Verdicts" in md


def test_a_better_nested_optimum_inside_the_bounds_is_the_rows():
    opt = [{"row": r, "m_r": 0.1, "best": {n: 0.2 for n in ROWS[r].free}, "S": 0.5, "optimum_from": "swarm",
            "bounds": {n: [0.05, 0.5] for n in ROWS[r].free}, "at_bound": ""} for r in ROWS if ROWS[r].free]
    paper = next(o for o in opt if o["row"] == "rotational_nes_paper")
    paper.update(S=0.6, best={"r_r": 0.05})
    c = evaluation_cases(opt, [0.1], [], 0.1).set_index("absorber")
    assert c.loc["rotational_nes", "optimum_from"] == "rotational_nes_paper"
    assert (c.loc["rotational_nes", "r_r"], c.loc["rotational_nes", "zeta_theta"]) == (0.05, 0.1)
    assert c.loc["rotational_nes", "at_bound"] == "r_r = 0.05 (lower)"
    next(o for o in opt if o["row"] == "rotational_nes")["bounds"]["zeta_theta"] = [0.2, 0.5]
    c = evaluation_cases(opt, [0.1], [], 0.1).set_index("absorber")  # 0.1 outside: not its design
    assert c.loc["rotational_nes", "optimum_from"] == "swarm" and c.loc["rotational_nes", "r_r"] == 0.2


def test_at_bound_names_the_field_and_the_side():
    b = {"f": (0.5, 1.5), "zeta_a": (0.0, 0.5)}
    assert at_bound({"f": 1.5, "zeta_a": 0.2}, b) == "f = 1.5 (upper)"
    assert at_bound({"f": 0.9, "zeta_a": 0.0}, b) == "zeta_a = 0 (lower)"
    assert at_bound({"f": 0.9, "zeta_a": 0.2}, b) == ""


def test_mechanism_rule():
    assert mechanism(0.4, 0.3, True) == "dissipation"
    assert mechanism(0.4, 0.1, True) == "moving the lock-in"
    assert mechanism(0.4, 0.3, False) == "undetermined"
    assert mechanism(-0.1, 0.3, True) == "no suppression"


# ---- the config: a wrong absorbers value is refused, naming the key ----------------------------

@pytest.mark.parametrize("edit, key", [
    (lambda a: a["bounds"]["tmd"].update(f=[1.5, 0.5]), "absorbers.bounds.tmd.f"),
    (lambda a: a.update(figure_m_r=0.15), "absorbers.figure_m_r"),
    (lambda a: a.update(m_r=[0.2, 0.2000000001]), "absorbers.m_r[1]"),
    (lambda a: a["wide"].update(Omega_lo=0.9), "absorbers.wide"),
])
def test_absorber_checks_name_the_key(edit, key):
    cfg = tiny_config()
    assert absorber_problems(cfg) == []
    edit(cfg["absorbers"])
    problems = config_problems(cfg)
    assert problems and all(key in p for p in problems), problems


def test_absorbers_variants_must_name_configured_variants():
    cfg = tiny_config()
    cfg["variants"] = {"D_0.05": {"physics": {"D": 0.05}}}
    cfg["absorbers"]["variants"] = ["D_0.05"]
    assert variant_problems(cfg, SCHEMA) == []
    cfg["absorbers"]["variants"] = ["D_0.05", "D_0.5"]
    problems = variant_problems(cfg, SCHEMA)
    assert len(problems) == 1 and problems[0].startswith("absorbers.variants[1] = 'D_0.5'"), problems
    assert "D_0.05" in problems[0]  # the allowed names
    cfg["absorbers"]["variants"] = [1]
    assert schema_problems(cfg, SCHEMA)[0].startswith("absorbers.variants[0]")


@pytest.mark.parametrize("edit, key", [
    (lambda a: a.update(landscape_n=1), "absorbers.landscape_n"),
    (lambda a: a["bounds"]["tmd"].update(kappa=[1, 2]), "absorbers.bounds.tmd"),
    (lambda a: a.update(detune=[-1.0]), "absorbers.detune[0]"),
    (lambda a: a.pop("wide"), "absorbers"),
])
def test_the_schema_refuses_a_wrong_absorbers_value_naming_the_key(edit, key):
    cfg = tiny_config()
    assert schema_problems(cfg, SCHEMA) == []
    edit(cfg["absorbers"])
    problems = schema_problems(cfg, SCHEMA)
    assert problems and all(p.startswith(key) for p in problems), problems


@pytest.mark.slow
def test_the_workflow_refuses_a_wrong_absorbers_value_before_any_job(tmp_path):
    cfg = tiny_config()
    cfg["absorbers"]["bounds"]["cubic_nes"]["zeta_a"] = [0.3, 0.1]
    d = copy_workflow(tmp_path, cfg)
    r = smk(d, "-n", "absorbers")
    assert r.returncode != 0 and "absorbers.bounds.cubic_nes.zeta_a" in r.stdout + r.stderr
    assert not (d / "results").exists()


# ---- end to end on the tiny config -------------------------------------------------------------

@pytest.fixture(scope="module")
def study(tiny_absorbers):
    """``snakemake absorbers`` after ``all`` on the tiny config (the session's build)."""
    return tiny_absorbers


@pytest.mark.slow
def test_the_absorbers_target_alone_builds_the_study_and_none_of_the_paper(tmp_path):
    # from a clean copy: everything the study needs, its compile jobs included, and nothing else
    jobs = planned(copy_workflow(tmp_path), target="absorbers")
    assert {"compile_kernels", "compile_absorber_kernels", "absorbers_optimise", "absorbers_table",
            "absorbers_figure"} <= set(jobs)
    assert not {"claims", "plot_fig10", "sweep_curve", "pso_run", "map_chunk"} & set(jobs)


@pytest.mark.slow
def test_the_study_end_to_end(study):
    cfg = yaml.safe_load((study / "config" / "config.yaml").read_text())["absorbers"]
    t = pd.read_csv(study / "results" / "tables" / "absorbers.csv")
    want = {(r, float(m), float(dd)) for r in ROWS for m in cfg["m_r"] for dd in [0.0, *cfg["detune"]]}
    assert set(zip(t.absorber, t.m_r, t.detune)) == want and len(t) == len(want)
    dh = t[(t.absorber == "tmd_den_hartog")]
    for r in dh.itertuples():
        nominal = den_hartog(r.m_r)
        assert r.f == pytest.approx(nominal["f"] / (1 + r.detune), rel=1e-5)
        assert r.zeta_a == pytest.approx(nominal["zeta_a"], rel=1e-5)
    for r in t[t.detune == 0.0].itertuples():  # the table repeats each optimiser's S
        if ROWS[r.absorber].free:
            meta = read_metadata(study / "results" / "data" / "absorbers" / r.absorber
                                 / f"m_r_{r.m_r:g}.parquet")
            assert r.S == pytest.approx(meta["S"], rel=1e-5, abs=1e-9)
    assert t.S_dop853.notna().all() and t.regime.notna().all()
    md = (study / "results" / "absorbers.md").read_text()
    assert "## Verdicts" in md and "## The winner on a mistuned structure" in md
    assert (study / "results" / "fig_absorbers.pdf").stat().st_size > 0
    # its HTML page, as the other reviews have (the report's Reviews category)
    assert (study / "results" / "report" / "absorbers.html").read_text() == markdown_html(md)


def test_den_hartog_tunings_sit_inside_the_configured_tmd_bounds():
    # the optimised TMD could always have found Den Hartog's design
    b = yaml.safe_load((REPO / "config" / "config.yaml").read_text())["absorbers"]["bounds"]["tmd"]
    for m in yaml.safe_load((REPO / "config" / "config.yaml").read_text())["absorbers"]["m_r"]:
        dh = den_hartog(m)
        assert b["f"][0] <= dh["f"] <= b["f"][1] and b["zeta_a"][0] <= dh["zeta_a"] <= b["zeta_a"][1]


def test_the_figure_says_when_a_row_took_another_rows_optimum():
    from vivnes.present.absorber_figure import absorbers_figure
    from vivnes.present.figstyle import plt
    res = {(r, m): v for m in (0.1, 0.2) for r, v in zip(ROWS, (0.5, 0.6, 0.3, 0.4, 0.9))}
    fig = absorbers_figure(_table(res), 0.1, {"fontsize": 7.0, "width_in": 3.5})
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    took = [t for t in labels if "optimum_from" in t]
    assert len(took) == 1 and "the optimum of" in took[0] and "$m_r$ = 0.2" in took[0]
    plt.close(fig)
