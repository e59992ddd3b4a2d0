"""Issue 38, item 12: mistunings that are one are refused like the mass ratios; a
dissipated share over 100 % (a window too short to be permanent) is flagged."""
import time

import pandas as pd
import pytest

from vivnes.config.checks import config_problems
from vivnes.analysis.claims import claims_table, share_text
from vivnes.present.reports import optima_markdown
from wfhelp import tiny_config


@pytest.mark.parametrize("detune, words", [
    ([-0.1, 0.2, 0.2 + 1e-10], "absorbers.detune[1] and absorbers.detune[2] are one mistuning"),
    ([1e-10, 0.2], "absorbers.detune[0] = 1e-10 is the nominal structure"),
])
def test_mistunings_that_are_one_are_refused_naming_the_keys(detune, words):
    cfg = tiny_config()
    cfg["absorbers"]["detune"] = detune
    t = time.perf_counter()
    problems = config_problems(cfg)
    assert time.perf_counter() - t < 5
    assert len(problems) == 1 and words in problems[0] and "allowed:" in problems[0], problems


def test_distinct_mistunings_pass():
    cfg = tiny_config()
    cfg["absorbers"]["detune"] = [-0.2, 0.0, 1e-6, 0.2]
    assert config_problems(cfg) == []


def _optima(share):
    return pd.DataFrame({"criterion": ["total_energy", "S"], "flow": "band", "Omega_lo": 0.85,
                         "Omega_hi": 1.3, "n_flow": 3, "m_r": [0.29, 0.19], "r_r": [0.05, 0.05],
                         "cost": [1.0, 0.1],
                         "A": 0.1, "A_LO": 0.4, "S": [0.7, 0.75], "nes_share": 50.0,
                         "dissipated_share": share, "regime": "SMR", "U": 1.3})


def test_a_share_over_100_percent_is_flagged_in_the_optima_table():
    """The tiny build's pso_optima.csv had a dissipated_share of 122 %, unremarked."""
    md = optima_markdown(_optima([122.0, 40.0]), pd.DataFrame({"criterion": ["S"]}))
    assert "**dissipated_share over 100 %** (total_energy (band): 122.0 %)" in md
    assert "122.0 % (over 100 %: the window is not a permanent regime)" in md
    assert "40.0 % (over" not in md
    assert "over 100 %" not in optima_markdown(_optima([90.0, 40.0]), pd.DataFrame({"criterion": ["S"]}))
    assert share_text(99.9) == "99.9 %"


def test_the_claims_evidence_flags_it_too():
    fig09 = {c: pd.DataFrame({"tau": [0.0, 2000.0], "nes_share": [10.0, 95.0]})
             for c in ("total_energy", "S")}
    regimes = [dict(expected="SMR", m_r=0.1, r_r=0.05, zeta_theta=0.05, scan_U=[1.0], scan_regime=["SMR"],
                    scan_A_LO=[0.3])]
    t = claims_table(regimes, [], [], _optima([122.0, 40.0]), {"m_r": [0.01, 0.3], "r_r": [0.05, 0.5]},
                     fig09=fig09)
    ev = t.set_index("claim").loc["the NES energy share comes close to 100 % (band optima)", "evidence"]
    assert "total_energy: 122.0 % (over 100 %: the window is not a permanent regime)" in ev
