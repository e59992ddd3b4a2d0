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


def test_a_value_from_a_configfile_names_that_file_not_config():
    """``--configfile config/config.yaml ov4.yaml`` (the README's layering): Snakemake merges
    the files into the same record as ``--config``, and the refusal once blamed ``--config``
    and advised the ``--configfile`` the user had used."""
    files = [("config/config.yaml", {"run": {"dt": 0.1}}), ("ov4.yaml", {"run": {"dt": -0.5}}),
             ("ov5.yaml", {"run": {"dtt": 0.05}})]
    merged = {"run": {"dt": -0.5, "dtt": 0.05}}
    text = refusal_text(["run.dt: -0.5 is less than or equal to the minimum of 0",
                         "run: Additional properties are not allowed ('dtt' was unexpected)"], merged,
                        files=files)
    header, dt, dtt = text.split("\n")
    assert header == "invalid config/config.yaml with --configfile ov4.yaml and --configfile ov5.yaml:"
    assert dt.endswith("(this value came from --configfile ov4.yaml)")
    assert dtt.endswith("(this value came from --configfile ov5.yaml)")
    # --config given after the files wins: its value is named as --config's
    text = refusal_text(["run.dt: bad"], {"run": {"dt": "-1"}}, files=files[:2])
    assert "with --config:" in text and "came from --config run=" in text


def test_the_configfile_form_of_a_list_is_typed():
    """``--config 'sweeps={fig07: {values: [0.05]}}'`` reads as ['0.05']; the advised file
    once held the quoted string, which was refused again."""
    text = refusal_text(["sweeps.fig07.values[0]: '0.05' is not of type 'number'"],
                        {"sweeps": {"fig07": {"values": ["0.05"]}}})
    assert "override.yaml holding `{sweeps: {fig07: {values: [0.05]}}}`" in text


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
    (d / "bad.yaml").write_text("{run: {dt: -0.5}}\n")  # a bad value from a file: that file named
    r = smk(d, "-n", "all", "--configfile", str(d / "override.yaml"), str(d / "bad.yaml"), timeout=120)
    text = r.stdout + r.stderr
    assert r.returncode != 0 and "(this value came from --configfile bad.yaml)" in text, text[-1500:]
    assert "came from --config " not in text
