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
