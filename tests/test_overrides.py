"""A value set by ``--config`` is refused as such, with the ``--configfile`` form that
works (issue 38, item 11): Snakemake reads ``--config 'physics={m: 0.05}'`` as the string
'0.05', and the refusal blamed config.yaml."""

import pytest

from vivnes.config.overrides import flat_keys, refusal_text
from wfhelp import copy_workflow, smk


def test_a_problem_at_a_key_set_by_config_names_config_and_the_configfile_form():
    text = refusal_text(["physics.m: '0.05' is not of type 'number'", "pso.bounds.m_r: not ordered"],
                        {"physics": {"m": "0.05"}})
    header, first, second = text.split("\n")
    assert header == "invalid config/config.yaml with --config:"
    assert "(this value came from --config physics=..., which Snakemake reads as '0.05'" in first
    assert "override.yaml holding `{physics: {m: 0.05}}`, and pass --configfile override.yaml" in first
    assert second == "  pso.bounds.m_r: not ordered"  # not set by --config: as before


def test_without_config_the_refusal_is_as_before():
    assert refusal_text(["physics.m: bad"], None) == "invalid config/config.yaml:\n  physics.m: bad"
    expected = "invalid config/config.yaml:\n  physics.m: bad"
    assert refusal_text(["physics.m: bad"], {"pso": {"seed": 3}}) == expected
    assert flat_keys({"a": {"b": 1, "c": {"d": 2}}, "e": 3}) == {"a.b": 1, "a.c.d": 2, "e": 3}


@pytest.mark.slow
def test_the_workflow_names_config_and_the_configfile_form_works(tmp_path):
    d = copy_workflow(tmp_path)
    r = smk(d, "-n", "all", "--config", "physics={m: 0.05}", timeout=120)
    text = r.stdout + r.stderr
    assert r.returncode != 0 and "invalid config/config.yaml with --config:" in text, text[-1500:]
    assert "physics.m: '0.05' is not of type 'number' (this value came from --config" in text
    (d / "override.yaml").write_text("{physics: {m: 0.05}}\n")
    r = smk(d, "-n", "all", "--configfile", str(d / "override.yaml"), timeout=120)
    assert r.returncode == 0, (r.stdout + r.stderr)[-1500:]
