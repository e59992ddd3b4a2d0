"""The robustness table: claims of several variants side by side."""
import pandas as pd

from vivnes.present.reports import robustness_markdown, robustness_summary
from vivnes.analysis.robustness import flat_overrides, optima_by_variant, robustness_table


def claims(verdicts, evidence=None):
    names = ["regime A exists", "trend B", "optimum C"]
    evidence = evidence or ["e1", "e2", "e3"]
    return pd.DataFrame({"claim": names, "where": ["Sec. 1", "Sec. 2", "Sec. 3"], "evidence": evidence,
                         "rule": "r", "verdict": verdicts})


def test_one_verdict_column_per_variant_main_first_and_changes_named():
    t = robustness_table({"main": claims(["reproduced", "partly", "reproduced"]),
                          "D_0.05": claims(["reproduced", "not reproduced", "reproduced"],
                                           ["e1", "e2 other", "e3"]),
                          "long": claims(["partly", "partly", "reproduced"])})
    assert list(t.columns) == ["claim", "where", "main", "D_0.05", "long", "changes", "evidence"]
    assert t.changes.tolist() == ["long", "D_0.05", ""]
    assert t.evidence[1] == "main: e2 | D_0.05: e2 other"  # only the evidence that differs
    assert t.evidence[0] == "main: e1"


def test_a_claim_missing_in_a_variant_is_marked_not_dropped_and_not_counted_as_a_change():
    short = claims(["reproduced", "not reproduced", "reproduced"]).iloc[:2]
    t = robustness_table({"main": claims(["reproduced", "partly", "reproduced"]), "v": short})
    assert t.loc[2, "v"] == "n/a" and t.loc[2, "changes"] == ""
    assert t.loc[1, "changes"] == "v"  # a verdict evaluated in both and different: a change
    text = robustness_summary(t, {"v": {"run": {"dt": 0.025}}})
    assert ("1 of the 2 verdicts evaluated in both change (1 claims are not evaluated in both, "
            "marked n/a or undetermined)") in text
    assert "2 of 3 claims have the same verdict in every variant that evaluates them" in text


def test_a_claim_only_a_variant_evaluates_is_no_change_either():
    short = claims(["reproduced", "partly", "reproduced"]).iloc[:2]
    t = robustness_table({"main": short, "v": claims(["reproduced", "partly", "partly"])})
    assert t.loc[2, "main"] == "n/a" and t.loc[2, "v"] == "partly" and t.loc[2, "changes"] == ""


def test_summary_names_the_override_and_the_flipped_claims():
    t = robustness_table({"main": claims(["reproduced", "partly", "reproduced"]),
                          "D_0.05": claims(["reproduced", "not reproduced", "reproduced"]),
                          "dt": claims(["reproduced", "partly", "reproduced"])})
    text = robustness_summary(t, {"D_0.05": {"physics": {"D": 0.05}}, "dt": {"run": {"dt": 0.025}}})
    assert "`D_0.05` (physics.D=0.05) 1 of the 3 verdicts evaluated in both change:" in text
    assert '"trend B": partly -> not reproduced' in text
    assert "`dt` (run.dt=0.025) every verdict evaluated in both is the same as in `main`." in text
    assert "2 of 3 claims have the same verdict in every variant that evaluates them" in text


def test_optima_per_variant_and_markdown():
    opt = pd.DataFrame({"criterion": ["S", "S"], "flow": ["band", "omega1"], "m_r": [0.2, 0.3],
                        "r_r": [0.05, 0.5], "S": [0.9, 0.97], "regime": ["SMR", "locked"]})
    o = optima_by_variant({"main": opt, "v": opt.assign(m_r=[0.1, 0.3])})
    assert o.variant.tolist() == ["main", "v"] and o.m_r.tolist() == [0.2, 0.1]
    t = robustness_table({"main": claims(["reproduced"] * 3), "v": claims(["reproduced"] * 3)})
    md = robustness_markdown(t, o, {"v": {"physics": {"D": 0.02}}})
    assert md.startswith("# Robustness") and "| claim | main | v |" in md


def test_flat_overrides():
    assert flat_overrides({"run": {"tau_end": 1e4, "tau_permanent": 9e3}, "physics": {"D": 0.02}}) == [
        "run.tau_end=10000.0", "run.tau_permanent=9000.0", "physics.D=0.02"]


def test_the_script_joins_the_absorber_studys_and_the_design_charts_verdicts_of_their_runs(tmp_path):
    """workflow/scripts/robustness.py: each run's claims, then its absorber study's and its design
    chart's verdicts (absorbers.variants, cylinders.variants); a run without them shows n/a."""
    import logging
    import runpy

    from vivnes.io import read_csv, write_csv
    from wfhelp import REPO

    main = runpy.run_path(str(REPO / "workflow" / "scripts" / "robustness.py"), run_name="x")["main"]
    optima = pd.DataFrame({"flow": ["band"], "criterion": ["S"], "m_r": [0.1], "r_r": [0.05], "S": [0.5],
                           "regime": ["locked"]})
    chart = pd.DataFrame({"claim": ["the TMD wins at every cylinder"], "where": ["design chart"],
                          "evidence": ["e"], "rule": ["r"], "verdict": ["holds"]})
    paths = {}
    for name, t in {"c_main": claims(["reproduced"] * 3), "c_v": claims(["reproduced"] * 3), "o": optima,
                    "chart_main": chart, "chart_v": chart.assign(verdict="does not hold")}.items():
        paths[name] = tmp_path / f"{name}.csv"
        write_csv(t, paths[name])
    out = {k: tmp_path / f"robustness.{k}" for k in ("md", "html", "csv")}
    run = {"names": ["main", "v"], "absorber_runs": [], "overrides": {"v": {"physics": {"D": 0.05}}},
           "log": logging.getLogger("test")}
    both = [paths["c_main"], paths["c_v"]], [paths["o"], paths["o"]], []
    main(*both, [paths["chart_main"], paths["chart_v"]], out["md"], out["html"], out["csv"],
         design_runs=["main", "v"], **run)
    t = read_csv(out["csv"])
    row = t[t.claim == "the TMD wins at every cylinder"].iloc[0]
    assert (row["where"], row["main"], row["v"]) == ("design chart", "holds", "does not hold")
    assert row["changes"] == "v"
    main(*both, [paths["chart_main"]], out["md"], out["html"], out["csv"], design_runs=["main"], **run)
    line = [x for x in out["csv"].read_text().splitlines() if x.startswith("the TMD wins at every cylinder")]
    assert line and line[0].startswith("the TMD wins at every cylinder,design chart,holds,n/a,"), line
