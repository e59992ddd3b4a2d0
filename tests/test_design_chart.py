"""The design chart (issue 35, item 2; docs/model.md §20.7): the winner and the stated rules, the
config's refusals, and the chart end to end on the tiny config."""
import math

import numpy as np
import pandas as pd
import pytest

from vivnes.analysis.design_chart import (ABSENT, BETTER, OTHER_S, SAME, WITHIN_SPREAD, WORSE, chart_winners,
                                          claims_like, limited, nearest_cell, paper_cell_index, pareto_front,
                                          reproduction, reproduction_verdict, seed_spread, stroke_over_D,
                                          verdicts, winners)
from vivnes.config.checks import griffin_problems, schema_problems

from wfhelp import REPO, copy_run, smk, tiny_config


def _rows(scores, detuned=None, strokes=None, spreads=None):
    """A chart table of one cell and budget: {absorber: S_lockin} nominal, and at detune 0.1;
    {absorber: stroke_over_D} (default 0.1) and {absorber: S_seed_spread} (default 0)."""
    out = []
    for d, sc in ((0.0, scores), (0.1, detuned or scores)):
        for a, s in sc.items():
            out.append({"cell": "c", "m_star": 5.0, "zeta": 0.02, "alpha": 0.12, "m_r": 0.05, "detune": d,
                        "absorber": a, "S_lockin": s, "blew_up": False,
                        "stroke_over_D": (strokes or {}).get(a, 0.1),
                        "S_seed_spread": (spreads or {}).get(a, 0.0)})
    return pd.DataFrame(out)


def test_the_winner_has_the_largest_score_and_the_margin_is_a_residual_ratio():
    w = winners(_rows({"tmd": 0.8, "cubic_nes": 0.6, "rotational_nes": 0.5}))
    r = w.iloc[0]
    assert (r.winner, r.runner_up) == ("tmd", "cubic_nes")
    assert r.residual == pytest.approx(0.2) and r.margin == pytest.approx(0.4 / 0.2)
    assert r.robust_to_mistuning


def test_the_rules_read_the_winners():
    tmd = verdicts(winners(_rows({"tmd": 0.8, "cubic_nes": 0.6})))
    assert list(tmd.verdict) == ["holds", "does not hold", "does not hold", "holds", "holds"]
    nes = verdicts(winners(_rows({"tmd": 0.5, "rotational_nes": 0.7}, {"tmd": 0.6, "rotational_nes": 0.4})))
    assert list(nes.verdict) == ["does not hold", "holds", "holds", "does not hold", "does not hold"]
    both = verdicts(winners(_rows({"tmd": 0.8, "tmd_den_hartog": 0.7}, {"tmd": 0.6, "tmd_den_hartog": 0.7})))
    assert list(both.verdict[3:]) == ["does not hold", "holds"]  # the other TMD row wins when mistuned
    assert "c m_r 0.05: rotational_nes" in nes.evidence.iloc[1]


def test_with_no_mistuned_row_the_mistuning_rules_are_undetermined_not_failed():
    nominal = _rows({"tmd": 0.8, "cubic_nes": 0.6})
    none = verdicts(winners(nominal[nominal.detune == 0.0]))  # cylinders.detune: []
    assert list(none.verdict) == ["holds", "does not hold", "does not hold", "undetermined", "undetermined"]
    assert "1 without a mistuned row to judge (cylinders.detune)" in none.evidence.iloc[3]
    # one cell judged and robust, one without a mistuned row: a rule on every cell is undetermined ...
    other = _rows({"tmd": 0.7, "cubic_nes": 0.6}).assign(cell="d")
    two = pd.concat([_rows({"tmd": 0.8, "cubic_nes": 0.6}), other[other.detune == 0.0]])
    assert list(verdicts(winners(two)).verdict[3:]) == ["undetermined", "undetermined"]
    # ... and fails where the judged cell's winner changes under mistuning
    flips = _rows({"tmd": 0.8, "cubic_nes": 0.6}, {"tmd": 0.5, "cubic_nes": 0.6})
    assert list(verdicts(winners(pd.concat([flips, other[other.detune == 0.0]]))).verdict[3:]) == [
        "does not hold", "does not hold"]


def test_the_verdicts_in_the_claims_form_keep_their_words():
    rows = verdicts(winners(_rows({"tmd": 0.5, "rotational_nes": 0.7}, {"tmd": 0.6, "rotational_nes": 0.4})))
    c = claims_like(rows)
    assert list(c.columns) == ["claim", "where", "evidence", "rule", "verdict"]
    assert set(c["where"]) == {"design chart"}
    assert list(c.claim) == list(rows.claim) and list(c.evidence) == list(rows.evidence)
    assert list(c.verdict) == ["does not hold", "holds", "holds", "does not hold", "does not hold"]


def test_with_no_cell_every_claim_in_the_claims_form_is_undetermined():
    t = _rows({"tmd": 0.5, "cubic_nes": 0.9})
    t["blew_up"] = True  # no row of any cell has evidence: no winner anywhere
    w = winners(t)
    assert w.empty and "winner" in w.columns
    c = claims_like(verdicts(w))
    assert len(c) == 5 and set(c.verdict) == {"undetermined"} and set(c["where"]) == {"design chart"}


def test_a_blown_up_row_never_wins():
    t = _rows({"tmd": 0.5, "cubic_nes": 0.9})
    t.loc[t.absorber == "cubic_nes", "blew_up"] = True
    assert winners(t).winner.iloc[0] == "tmd"


def test_the_stroke_is_the_largest_excursion_from_the_centre_of_the_swing():
    # translational: max |xi| (xi = (y_a - y)/D, the spring's rest at 0)
    st = stroke_over_D(["tmd", "cubic"], [math.nan] * 2, [-0.3, -0.1], [0.2, 0.4])
    assert st == pytest.approx([0.3, 0.4])
    # the pendulum: the chord from the arc's middle to its end; r_r x amplitude when small; 2 r_r past a turn
    st = stroke_over_D(["rotational"] * 3, [0.1] * 3, [-0.01, -0.2, 0.0], [0.01, 0.2, 7.0])
    assert st == pytest.approx([0.1 * 0.01, 2 * 0.1 * math.sin(0.1), 0.2], rel=1e-4)
    assert np.isnan(stroke_over_D(["tmd"], [math.nan], [math.nan], [math.nan])).all()


def test_the_stroke_of_a_tmd_run_is_its_recorded_largest_relative_displacement():
    from vivnes.model.params import Parameters
    from vivnes.numerics.integrate import simulate
    from vivnes.study.design import band_strokes
    from vivnes.study.objective import Flow

    base = Parameters(tau_end=120.0, tau_permanent=60.0)
    case = pd.DataFrame([{"kind": "tmd", "m_r": 0.05, "r_r": math.nan, "zeta_theta": math.nan, "f": 0.95,
                          "zeta_a": 0.05, "kappa": math.nan}])
    flow = Flow(mode="fixed_U", U=(base.U,))
    stroke, rate = band_strokes(case, base, flow)
    rec = simulate(base.replace(absorber="tmd", m_r=0.05, f=0.95, zeta_a=0.05), record=True)
    xi = rec.states[0, rec.tau >= base.tau_permanent, 2]
    assert stroke[0] == pytest.approx(np.abs(xi).max(), rel=1e-3) and stroke[0] > 0.01
    assert np.isnan(rate[0])  # no rotation rate for a translational absorber


def test_the_cases_strokes_read_from_the_band_runs_of_evaluate_are_the_strokes_run_again():
    """The chart takes each evaluated case's stroke and rotation rate from the band runs that
    :func:`evaluate_runs` made, instead of integrating those runs again: bit for bit the same."""
    from vivnes.model.params import Parameters
    from vivnes.study.absorbers import evaluate, evaluate_runs
    from vivnes.study.design import band_strokes, runs_strokes
    from vivnes.study.objective import Flow

    base = Parameters(tau_end=120.0, tau_permanent=60.0)
    nan = math.nan
    cases = pd.DataFrame([
        {"absorber": "rotational", "kind": "rotational", "m_r": 0.05, "r_r": 0.4, "zeta_theta": 0.2, "f": nan,
         "zeta_a": nan, "kappa": nan},
        {"absorber": "tmd", "kind": "tmd", "m_r": 0.05, "r_r": nan, "zeta_theta": nan, "f": 0.95,
         "zeta_a": 0.05, "kappa": nan},
    ])
    band, wide = Flow(Omega_lo=0.9, Omega_hi=1.1, n=2), Flow(Omega_lo=0.5, Omega_hi=1.5, n=2)
    table, res = evaluate_runs(cases, base, band, wide)
    pd.testing.assert_frame_equal(table, evaluate(cases, base, band, wide))
    assert len(res.A) == 2 * 2 + 2  # the designs' runs, then the two distinct locked baselines
    read, again = runs_strokes(cases, res, band.n_flow), band_strokes(cases, base, band)
    for a, b in zip(read, again):
        np.testing.assert_array_equal(a, b)
    assert read[0][0] > 0 and read[0][1] > 0 and np.isnan(read[1][1])  # a TMD has no rotation rate


def test_the_seed_spread_is_max_minus_min_of_the_seeds_best():
    assert seed_spread([0.61, 0.7, 0.65]) == pytest.approx(0.09)
    assert seed_spread([0.5]) == 0.0


def test_the_stroke_limit_winner_excludes_a_row_over_the_limit():
    t = _rows({"tmd": 0.8, "cubic_nes": 0.6, "rotational_nes": 0.5},
              strokes={"tmd": 2.0, "cubic_nes": 0.5, "rotational_nes": 0.9})
    w = chart_winners(t, 1.0).iloc[0]
    assert (w.winner, w.winner_stroke_over_D) == ("tmd", 2.0)
    assert (w.winner_stroke_limited, w.runner_up_stroke_limited) == ("cubic_nes", "rotational_nes")
    assert w.winner_stroke_over_D_stroke_limited == 0.5 and w.stroke_limit_D == 1.0
    v = verdicts(limited(chart_winners(t, 1.0)), 1.0)
    assert v.claim.iloc[0] == "the TMD wins at every cylinder (stroke <= 1 D)"
    assert v.verdict.iloc[0] == "does not hold"
    assert list(chart_winners(t, 0.1).winner_stroke_limited.isna()) == [True]  # no row within 0.1 D


def test_a_lead_smaller_than_the_seeds_spread_is_said_to_be_within_it():
    close = winners(_rows({"tmd": 0.8, "cubic_nes": 0.78}, spreads={"tmd": 0.05, "cubic_nes": 0.01}))
    assert close.S_margin.iloc[0] == pytest.approx(0.02) and close.S_seed_spread.iloc[0] == 0.05
    assert close.within_seed_spread.iloc[0]
    assert "within the swarm's spread at 1 (c m_r 0.05)" in verdicts(close).evidence.iloc[0]
    far = winners(_rows({"tmd": 0.8, "cubic_nes": 0.6}, spreads={"tmd": 0.05}))
    assert not far.within_seed_spread.iloc[0] and WITHIN_SPREAD not in " ".join(verdicts(far).evidence)


def test_the_pareto_front_keeps_the_undominated_points_and_the_paper_cell_is_found():
    stroke = [0.1, 0.2, 0.3, 0.25, math.nan]
    residual = [0.5, 0.3, 0.1, 0.35, 0.0]
    assert list(pareto_front(stroke, residual)) == [True, True, True, False, False]
    cells = pd.DataFrame({"cell": ["a", "b"], "m_star": [51.0, 200.0], "zeta": [0.0013, 0.02]})
    assert nearest_cell(cells, 50.8, 0.0013) == ("a", True)
    assert nearest_cell(cells.iloc[1:], 50.8, 0.0013) == ("b", False)


@pytest.mark.parametrize("edit, words", [
    (lambda c: c.update(zeta=[0.02, 0.0200000001]), "cylinders.zeta[0] and cylinders.zeta[1] are one value"),
    (lambda c: c["U_r"].update(start=9.0, stop=3.0), "cylinders.U_r: stop (3.0) must be greater than start"),
    (lambda c: c.update(detune=[0.0]), "cylinders.detune[0] = 0.0 is the nominal structure"),
    (lambda c: c.update(detune=[0.1, 0.1000000001]), "cylinders.detune[0] and cylinders.detune[1] are one "
                                                      "mistuning"),
    (lambda c: c.update(pareto_m_r=0.07), "cylinders.pareto_m_r (0.07) is not one of cylinders.m_r"),
])
def test_wrong_grid_values_are_refused_naming_the_key(edit, words):
    cfg = tiny_config()
    edit(cfg["cylinders"])
    assert any(words in p for p in griffin_problems(cfg)), griffin_problems(cfg)


@pytest.mark.parametrize("edit, words", [
    # a reduced velocity of 500: the wake past one RK4 step per shedding period
    (lambda c: c.update(U_r={"start": 0.01, "stop": 500.0, "n": 7}), "cylinders.U_r.stop = "),
    (lambda c: c.update(landscape_n=1000), "design_cell (landscape): would need about"),
])
def test_the_charts_cylinders_and_grids_are_checked_as_the_other_studies(edit, words):
    from vivnes.config.checks import config_problems

    cfg = tiny_config()
    assert config_problems(cfg) == []
    edit(cfg["cylinders"])
    assert any(p.startswith(words) for p in config_problems(cfg)), config_problems(cfg)


def test_a_mass_ratio_below_the_critical_mass_is_refused_naming_what_is_allowed():
    cfg = tiny_config()
    cfg["cylinders"]["m_star"] = [0.5]
    schema = str(REPO / "workflow" / "schemas" / "config.schema.yaml")
    assert schema_problems(cfg, schema) == ["cylinders.m_star[0]: 0.5 is not valid under any of the given "
                                            "schemas; allowed: a number above 0.54 or paper"]


@pytest.mark.parametrize("key, value", [("zeta", [0.0, 0.02]), ("m_r", [0.05, 1.5])])
def test_a_zero_damping_or_a_budget_past_1_is_refused_by_the_schema(key, value):
    cfg = tiny_config()
    cfg["cylinders"][key] = value
    schema = str(REPO / "workflow" / "schemas" / "config.schema.yaml")
    problems = schema_problems(cfg, schema)
    assert any(p.startswith(f"cylinders.{key}[") for p in problems), problems


def test_a_griffin_wake_named_as_another_wakes_curves_is_refused():
    cfg = tiny_config()
    cfg["griffin"]["wakes"]["paper_curves"] = {"lam": 0.3, "A0": 11.0}
    (msg,) = [p for p in griffin_problems(cfg) if "_curves" in p]
    assert msg.startswith("griffin.wakes.paper_curves: a name ending in _curves is the file of wake paper's")


def test_the_paper_entry_is_the_physics_cylinder_exactly_and_its_cell_is_found():
    from vivnes.config.settings import parameters
    from vivnes.study.design import band_seeds, chart_cells, cell_base

    cfg = tiny_config()
    base = parameters(cfg["physics"], cfg["run"])
    g = cfg["griffin"]
    cells = chart_cells(base, [5.0, "paper"], [0.02, 0.0013], g["C_A"], g["fluids"], g["water_below_m_star"])
    paper = cells[cells.paper]
    assert len(paper) == 1 and paper.index[0] == paper_cell_index([5.0, "paper"], [0.02, 0.0013], 0.0013) == 3
    c = paper.iloc[0]
    assert (c.m, c.rho, c.zeta, c.fluid) == (base.m, base.rho, base.zeta, "air")
    assert c.m_star == pytest.approx(0.044 / (1.225 * math.pi * 0.03**2 / 4))
    assert c.cell == "m*=50.8 zeta=0.0013"
    assert cell_base(base, next(cells[cells.paper].itertuples())) == base  # no field of the paper's moved
    assert not cells.paper[cells.m_star == c.m_star].iloc[0]  # the paper's mass at another damping
    assert paper_cell_index([5.0, 51.0], [0.0013], 0.0013) is None
    assert paper_cell_index([5.0, "paper"], [0.02], 0.0013) is None
    assert band_seeds(1, [1, 2, 3]) == [1, 2, 3] and band_seeds(4, [1, 2]) == [4, 1, 2]


def _band(absorber, detune, f, S):
    return {"absorber": absorber, "m_r": 0.05, "detune": detune, "f": f, "zeta_a": 0.1, "S_band": S, "S": S}


def test_the_band_rows_are_held_to_the_study_same_better_worse_or_absent():
    fields = ("f", "zeta_a")
    study = pd.DataFrame([_band("tmd", 0.0, 1.0, 0.5), _band("tmd", 0.1, 1.0, 0.4),
                          _band("cubic", 0.0, 2.0, 0.3), _band("rot", 0.0, 3.0, 0.2)])
    ours = pd.DataFrame([_band("tmd", 0.0, 1.0, 0.5), _band("tmd", 0.1, 1.0, 0.4),  # the same
                         _band("cubic", 0.0, 2.5, 0.35), _band("rot", 0.0, 3.5, 0.1),  # better, worse
                         _band("tmd", -0.2, 1.0, 0.45)])  # a detune the study does not run
    rep = reproduction(ours, study, fields)
    assert list(rep.reproduces) == [SAME, SAME, BETTER, WORSE, ABSENT]
    assert list(rep.S_absorber_study[:4]) == [0.5, 0.4, 0.3, 0.2] and math.isnan(rep.S_absorber_study[4])
    v = reproduction_verdict(rep).iloc[0]
    assert v.verdict == "does not hold" and "2 of 4 rows the same, 1 better" in v.evidence
    assert "rot m_r 0.05 detune 0: worse" in v.evidence
    v = reproduction_verdict(rep[rep.reproduces != WORSE]).iloc[0]
    assert v.verdict == "holds" and "cubic m_r 0.05 detune 0: better" in v.evidence
    other = ours.iloc[:1].assign(S_band=0.49)  # the same design judged to another S: not the study
    assert reproduction(other, study, fields).reproduces.tolist() == [OTHER_S]
    assert reproduction_verdict(reproduction(other, study, fields)).verdict.iloc[0] == "does not hold"
    assert reproduction_verdict(rep.iloc[4:]).verdict.iloc[0] == "undetermined"


def test_the_band_rows_never_win_a_cell():
    rows = _rows({"tmd": 0.5, "cubic_nes": 0.4}).assign(objective="lockin")
    band = _rows({"tmd": 0.1, "cubic_nes": 0.9}).assign(objective="band")
    w = chart_winners(pd.concat([rows, band], ignore_index=True), 1.0)
    assert w.winner.tolist() == ["tmd"] and len(w) == 1


def test_cylinders_variants_must_name_configured_variants():
    from vivnes.config.checks import variant_problems

    cfg = tiny_config()
    schema = REPO / "workflow" / "schemas" / "config.schema.yaml"
    cfg["variants"] = {"D_0.05": {"physics": {"D": 0.05}}}
    cfg["cylinders"]["variants"] = ["D_0.05"]
    assert variant_problems(cfg, schema) == []
    cfg["cylinders"]["variants"] = ["D_0.5"]
    problems = variant_problems(cfg, schema)
    assert len(problems) == 1 and problems[0].startswith("cylinders.variants[0] = 'D_0.5'"), problems
    cfg["cylinders"]["variants"] = [1]
    assert schema_problems(cfg, schema)[0].startswith("cylinders.variants[0]")


@pytest.mark.slow
def test_the_robustness_table_waits_for_the_charts_of_cylinders_variants(tmp_path):
    from wfhelp import copy_workflow, planned

    cfg = tiny_config()
    cfg["variants"] = {"D_0.05": {"physics": {"D": 0.05}}}
    d = copy_workflow(tmp_path / "w", cfg)
    assert "design_table" not in planned(d, target="robustness")  # by default no chart joins it
    cfg["cylinders"]["variants"] = ["D_0.05"]
    d = copy_workflow(tmp_path / "v", cfg)
    jobs = planned(d, target="robustness")
    assert jobs["design_table"] == 1 and jobs["variant_D_0_05_design_table"] == 1, jobs


@pytest.fixture(scope="module")
def chart_run(tiny_absorbers, tmp_path_factory):
    """The tiny config's ``snakemake cylinders`` in a copy of the session's build with its absorber
    study (which the paper's cell is held to): built once for this module's end-to-end tests."""
    d = copy_run(tiny_absorbers, tmp_path_factory.mktemp("chart") / "work")
    r = smk(d, "cylinders")
    assert r.returncode == 0, r.stdout + r.stderr
    return d


@pytest.mark.parametrize("entry", ["papr", 0.5, None])
def test_a_mass_ratio_that_is_neither_a_number_above_0_54_nor_paper_is_refused_naming_it(entry):
    cfg = tiny_config()
    schema = REPO / "workflow" / "schemas" / "config.schema.yaml"
    assert schema_problems(cfg, schema) == []
    cfg["cylinders"]["m_star"][1] = entry
    problems = schema_problems(cfg, schema)
    assert any(p.startswith("cylinders.m_star[1]") for p in problems), problems


def test_the_paper_entry_counts_as_its_mass_ratio_among_the_others():
    cfg = tiny_config()
    cfg["cylinders"]["m_star"] = ["paper", 50.8141]  # the paper's 50.81409..., to 6 figures
    assert any("cylinders.m_star[0] and cylinders.m_star[1] are one value (50.8141)" in p
               for p in griffin_problems(cfg)), griffin_problems(cfg)


@pytest.mark.parametrize("m", [0.0004, 0.0])  # m* = 0.46 and 0: below the critical mass
def test_a_paper_entry_whose_cylinder_is_below_the_critical_mass_is_refused_naming_it(m):
    cfg = tiny_config()
    cfg["cylinders"]["m_star"] = [5.0, "paper"]
    assert griffin_problems(cfg) == []
    cfg["physics"]["m"] = m
    problems = griffin_problems(cfg)
    assert len(problems) == 1 and problems[0].startswith("cylinders.m_star[1] = paper"), problems
    assert f"physics.m = {m}" in problems[0] and "above 0.54" in problems[0], problems


@pytest.mark.slow
def test_the_chart_end_to_end_on_the_tiny_config(chart_run):
    d = chart_run
    from vivnes.io import read_csv

    t = read_csv(d / "results" / "tables" / "design_chart.csv")
    need = {"m_star", "zeta", "alpha", "rho", "m_r", "absorber", "objective", "S_lockin", "S_band", "S_wide",
            "dissipated_share", "regime", "r_r", "zeta_theta", "f", "zeta_a", "kappa", "stroke_over_D",
            "S_seed_spread", "max_theta_rate"}
    assert need <= set(t.columns)
    ok = t[~t.blew_up.astype(bool)]
    assert (ok.stroke_over_D > 0).all()
    rot = ok.kind == "rotational"
    assert (ok.max_theta_rate[rot] > 0).all() and ok.max_theta_rate[~rot].isna().all()
    assert (ok.stroke_over_D[rot] <= 2 * ok.r_r[rot] + 1e-12).all()
    # the spread is max - min of the seeds' best S (the CSV: 6 digits), the kept optimum the best of them
    des = read_csv(d / "results" / "tables" / "design_chart_designs.csv")
    seeds = des[des.source == "seed"]
    assert sorted(set(seeds.seed)) == sorted(tiny_config()["cylinders"]["seeds"])
    for (cell, a, m), g in seeds.groupby(["cell", "absorber", "m_r"]):
        row = t[(t.cell == cell) & (t.absorber == a) & (t.m_r == m) & (t.detune == 0.0)].iloc[0]
        assert row.S_seed_spread == pytest.approx(g.S_lockin.max() - g.S_lockin.min(), abs=1e-5)
        assert g.S_lockin[g.kept.astype(bool)].iloc[0] == g.S_lockin.max()
    assert t.S_seed_spread[t.absorber == "tmd_den_hartog"].isna().all()
    w = read_csv(d / "results" / "tables" / "design_chart_winners.csv")
    need = {"winner_stroke_limited", "S_seed_spread", "within_seed_spread", "stroke_limit_D"}
    assert need <= set(w.columns)
    md = (d / "results" / "design_chart.md").read_text()
    assert "the TMD wins at every cylinder (stroke <= 1 D)" in md
    c = tiny_config()["cylinders"]
    per_cell = len(c["m_r"]) * 5 * (1 + len(c["detune"]))
    lockin, band = t[t.objective == "lockin"], t[t.objective == "band"]
    assert len(lockin) == len(c["m_star"]) * len(c["zeta"]) * per_cell
    # the paper's cell (tiny: m* paper at physics.zeta) also optimised for the paper's band, once
    assert len(band) == per_cell and set(band.cell) == {"m*=50.8 zeta=0.0013"}
    # each cell's own band (tau_end 60 has no lock-in to compare: test_griffin's band test does that)
    assert (t.Omega_hi > t.Omega_lo).all() and set(t.objective) == {"lockin", "band"}
    # every design again by the DOP853 reference over its objective's band: the linear TMD's band S
    # agrees with RK4's
    S_tol = tiny_config()["review"]["accuracy"]["S_tol"]
    assert {"S_dop853", "integrator_dependent"} <= set(t.columns)
    t["S"] = np.where(t.objective == "band", t.S_band, t.S_lockin)
    tmd = t[(t.absorber == "tmd") & ~t.blew_up.astype(bool)]
    assert len(tmd) and ((tmd.S_dop853 - tmd.S).abs() <= S_tol).all()
    assert (t.integrator_dependent.astype(bool) == ~((t.S_dop853 - t.S).abs() <= S_tol)).all()
    assert "## Verdicts" in (d / "results" / "design_chart.md").read_text()
    claims = read_csv(d / "results" / "tables" / "design_chart_claims.csv")
    assert list(claims.columns) == ["claim", "where", "evidence", "rule", "verdict"]
    # the five rules, without and with the stroke limit, and the paper's cell against the absorber study
    assert set(claims["where"]) == {"design chart"} and len(claims) == 11
    assert claims.claim.str.endswith("(stroke <= 1 D)").sum() == 5
    assert claims.verdict[claims.claim.str.startswith("the chart reproduces")].tolist() == ["holds"]
    assert (d / "results" / "fig_design_chart.png").stat().st_size > 1000
    assert (d / "results" / "fig_design_pareto.png").stat().st_size > 1000
    assert (d / "results" / "fig_design_pareto.pdf").stat().st_size > 1000


@pytest.mark.slow
def test_the_paper_cell_is_the_absorber_study_at_the_same_settings(chart_run):
    """The paper's cell's rows optimised for the paper's band, at the absorber study's seed, are the
    study's optima bit for bit; another seed's better optimum is flagged, never a worse one."""
    from vivnes.io import read_csv, read_metadata, read_parquet
    from vivnes.study.absorbers import nominal_design

    d, cfg = chart_run, tiny_config()
    cyl = cfg["cylinders"]
    k = cyl["m_star"].index("paper") * len(cyl["zeta"]) + cyl["zeta"].index(cfg["physics"]["zeta"])
    cell = read_parquet(d / "results" / "data" / "design" / f"cell{k}.parquet")
    designs = read_parquet(d / "results" / "data" / "design" / f"cell{k}_designs.parquet")
    study = read_parquet(d / "results" / "data" / "absorbers" / "evaluation.parquet")
    seed = cfg["pso"]["seed"]
    for row in ("rotational_nes", "rotational_nes_paper", "tmd", "cubic_nes"):
        for m_r in cyl["m_r"]:
            meta = read_metadata(d / "results" / "data" / "absorbers" / row / f"m_r_{m_r:g}.parquet")
            ours = designs[(designs.objective == "band") & (designs.absorber == row) & (designs.m_r == m_r)
                           & (designs.source == "seed") & (designs.seed == seed)]
            assert len(ours) == 1 and ours.S_band.iloc[0] == meta["S"], (row, m_r)
            design = nominal_design(row, m_r, cfg["pso"]["zeta_theta"], meta["best"])
            assert {f: ours[f].iloc[0] for f in design} == design, (row, m_r)
    keys = ["absorber", "m_r", "detune"]
    band = cell[cell.objective == "band"].merge(study, on=keys, suffixes=("", "_study"))
    assert len(band) == len(cyl["m_r"]) * 5 * (1 + len(cyl["detune"]))
    t = read_csv(d / "results" / "tables" / "design_chart.csv")
    flags = t[t.objective == "band"].set_index(keys).reproduces
    assert (flags == "same").any()
    for b in band.itertuples():
        same = all(getattr(b, f) == getattr(b, f + "_study")
                   or (math.isnan(getattr(b, f)) and math.isnan(getattr(b, f + "_study")))
                   for f in ("r_r", "zeta_theta", "f", "zeta_a", "kappa"))
        flag = flags.loc[(b.absorber, b.m_r, b.detune)]
        ok = (b.S_band == b.S and flag == "same") if same else flag == "better"
        assert ok, (b.absorber, b.detune, flag)


@pytest.mark.slow
def test_a_deleted_cell_or_study_intermediate_is_rebuilt_by_its_target_and_edits_rerun_only_what_they_touch(
        chart_run, tmp_path):
    from wfhelp import planned, planned_after

    d = copy_run(chart_run, tmp_path / "work")
    assert planned(d, target="cylinders") == {} and planned(d, target="absorbers") == {}

    def after(edit):
        return planned_after(d, lambda cfg: edit(cfg["cylinders"]), target="cylinders")

    # the table's keys and a cylinder added at the end rerun no other cell
    assert "design_cell" not in after(lambda c: c.update(stroke_limit_D=0.5))
    assert after(lambda c: c["m_star"].append(10.0))["design_cell"] == len(tiny_config()["cylinders"]["zeta"])
    (d / "results" / "data" / "design" / "cell0.parquet").unlink()
    (d / "results" / "data" / "absorbers" / "dop853.parquet").unlink()
    assert planned(d, target="cylinders").get("design_cell") == 1
    assert planned(d, target="absorbers").get("absorbers_dop853") == 1
