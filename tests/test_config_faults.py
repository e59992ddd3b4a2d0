"""Configurations a careless user writes: refused before any work with one line that names the
key (or built correctly), and in a few seconds whatever the input."""

import pandas as pd
import pytest
import yaml

from vivnes.config.checks import precheck_problems
from wfhelp import copy_workflow, smk, tiny_config

F0D_PER_M = 62.8 / (2 * 3.141592653589793)  # m/s per unit U_r per metre of D (omega0 = 62.8 rad/s)


def refused(d, target="all", timeout=120):
    """A dry run of ``target``: its text; assert it failed, made no results/ and gave no
    traceback.  ``timeout`` only guards against a hang (speed is measured elsewhere)."""
    r = smk(d, "-n", target, timeout=timeout)
    text = r.stdout + r.stderr
    assert r.returncode != 0, text[-2000:]
    assert not (d / "results").exists()
    assert "Traceback" not in text, text[-3000:]
    return text


def with_variants(variants):
    cfg = tiny_config()
    cfg["variants"] = variants
    return cfg


@pytest.mark.parametrize("name", ["main", "evidence", "claim", "where", "changes"])
def test_variant_named_after_a_table_column_is_reserved(name):
    problems = precheck_problems(with_variants({name: {"physics": {"D": 0.05}}}))
    assert len(problems) == 1 and problems[0].startswith(f"variants.{name}:") and "reserved" in problems[0]


@pytest.mark.slow
def test_variant_named_main_is_refused_before_any_job(tmp_path):
    d = copy_workflow(tmp_path, with_variants({"main": {"physics": {"D": 0.05}}}))
    text = refused(d, "robustness")
    assert "variants.main" in text and "reserved" in text, text[-1500:]


@pytest.mark.parametrize("raw_key", ["off", "0.05", "123", "~"])
def test_variant_name_that_is_not_a_string_is_named(raw_key):
    cfg = yaml.safe_load(f"variants:\n  {raw_key}:\n    run: {{dt: 0.05}}\n")
    problems = precheck_problems(cfg)
    assert len(problems) == 1 and problems[0].startswith("variants:") and "quote it" in problems[0], problems


@pytest.mark.slow
def test_variant_name_that_is_not_a_string_is_refused_before_any_job(tmp_path):
    d = copy_workflow(tmp_path)
    text = (d / "config" / "config.yaml").read_text() + "variants:\n  off:\n    run: {dt: 0.05}\n"
    (d / "config" / "config.yaml").write_text(text)
    out = refused(d, "robustness")
    assert "variants" in out and "not a variant name" in out, out[-1500:]


@pytest.mark.slow
def test_two_variant_names_for_one_module_are_refused(tmp_path):
    d = copy_workflow(tmp_path, with_variants({"D_0.05": {"physics": {"D": 0.05}},
                                               "D-0.05": {"physics": {"D": 0.05}}}))
    text = refused(d, "robustness")
    assert "variants.D-0.05" in text and "D_0.05" in text, text[-1500:]


@pytest.mark.slow
def test_nested_variants_are_refused(tmp_path):
    d = copy_workflow(tmp_path, with_variants({"a": {"variants": {"b": {"run": {"dt": 0.05}}}}}))
    text = refused(d, "robustness")
    assert "variants.a.variants" in text, text[-1500:]


@pytest.mark.slow
def test_recursive_alias_is_refused(tmp_path):
    d = copy_workflow(tmp_path)
    text = (d / "config" / "config.yaml").read_text() + "variants:\n  loop: &loop\n    run: *loop\n"
    (d / "config" / "config.yaml").write_text(text)
    out = refused(d)
    assert "recursive" in out and "line" in out, out[-1500:]


@pytest.mark.slow
def test_alias_bomb_is_refused_at_once(tmp_path):
    d = copy_workflow(tmp_path)
    lines = ["lol0: &a0 [" + ", ".join(["1.5"] * 9) + "]"]
    lines += [f"lol{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 8)]
    cfg = d / "config" / "config.yaml"
    cfg.write_text(cfg.read_text() + "\n".join(lines) + "\n")
    out = refused(d, timeout=60)  # it hung for more than 300 s at 1.2 GB
    assert "lol" in out, out[-1500:]


@pytest.mark.slow
def test_duplicate_anchor_names_the_anchor(tmp_path):
    d = copy_workflow(tmp_path)
    (d / "config" / "config.yaml").write_text((d / "config" / "config.yaml").read_text()
                                   + "x1: &dup 1\nx2: &dup 2\n")
    out = refused(d)
    assert "duplicate anchor" in out and "'dup'" in out, out[-1500:]


@pytest.mark.slow
def test_duplicate_key_is_refused_with_its_line(tmp_path):
    d = copy_workflow(tmp_path)
    text = (d / "config" / "config.yaml").read_text()
    n = text.count("\n")
    (d / "config" / "config.yaml").write_text(text + "plot:\n  fontsize: 9\n")
    out = refused(d)
    assert "duplicate key 'plot'" in out and f"line {n + 1}" in out, out[-1500:]


@pytest.mark.slow
def test_schema_error_is_one_line_with_the_dotted_key(tmp_path):
    cfg = tiny_config()
    cfg["classifier"]["lyapunov_min"] = -1.0
    d = copy_workflow(tmp_path, cfg)
    out = refused(d)
    assert "classifier.lyapunov_min" in out and "['classifier']" not in out, out[-1500:]
    assert "properties" not in out  # the schema itself is not printed


@pytest.mark.slow
def test_colliding_values_in_a_variant_name_both_keys_with_the_prefix(tmp_path):
    d = copy_workflow(tmp_path, with_variants({"v": {"sweeps": {"fig07": {"values": [0.1, 0.1000000001]}}}}))
    out = refused(d, "robustness")
    line = next(x for x in out.splitlines() if "sweeps.fig07.values" in x)
    assert line.count("variants.v.sweeps.fig07.values") == 2, line


@pytest.mark.slow
def test_reduced_velocities_are_built_at_each_variants_own_D(tmp_path, tiny_build):
    """A grid in U_r that a D variant inherits, and a regime example given in U_r, run at the
    variant's D (one build for both)."""
    from vivnes.io import read_metadata

    cfg = tiny_config()
    cfg["sweeps"]["fig07"]["U"] = {"start": 4.0, "stop": 5.3, "n": 6, "unit": "U_r"}
    ex = cfg["regimes"]["fig04"]
    ex.pop("U")
    ex["U_r"] = 5.4
    cfg["variants"] = {"Dinh": {"physics": {"D": 0.05}}}
    d = copy_workflow(tmp_path, cfg, kernels=tiny_build)
    curve = "results/variants/Dinh/data/sweeps/fig07/r_r=0.05.parquet"
    main, variant = "results/data/regimes/fig04.parquet", "results/variants/Dinh/data/regimes/fig04.parquet"
    r = smk(d, curve, main, variant)
    assert r.returncode == 0, r.stdout + r.stderr
    U = pd.read_parquet(d / curve).U
    assert U.min() == pytest.approx(4.0 * F0D_PER_M * 0.05)
    assert U.max() == pytest.approx(5.3 * F0D_PER_M * 0.05)
    assert read_metadata(d / main)["U"] == pytest.approx(5.4 * F0D_PER_M * 0.03)
    assert read_metadata(d / variant)["U"] == pytest.approx(5.4 * F0D_PER_M * 0.05)


@pytest.mark.slow
def test_regime_example_with_both_U_and_U_r_is_refused(tmp_path):
    cfg = tiny_config()
    cfg["regimes"]["fig04"]["U_r"] = 5.4
    d = copy_workflow(tmp_path, cfg)
    out = refused(d)
    assert "regimes.fig04" in out and "U_r" in out, out[-1500:]


@pytest.mark.slow
def test_tiny_config_is_still_accepted(tmp_path):
    d = copy_workflow(tmp_path, with_variants({"dt_0.05": {"run": {"dt": 0.05}}}))
    r = smk(d, "-n", "robustness")
    assert r.returncode == 0, r.stdout + r.stderr


def test_a_variant_giving_U_r_replaces_the_inherited_U():
    from vivnes.config.settings import flow_speeds_in_m_per_s, variant_configs

    cfg = tiny_config()
    cfg["variants"] = {"D_0.05": {"physics": {"D": 0.05}, "regimes": {"fig04": {"U_r": 5.4}}}}
    built = flow_speeds_in_m_per_s(variant_configs(cfg)["D_0.05"])
    assert built["regimes"]["fig04"]["U"] == pytest.approx(5.4 * F0D_PER_M * 0.05)
    assert "U_r" not in built["regimes"]["fig04"]
    assert built["regimes"]["fig03"]["U"] == cfg["regimes"]["fig03"]["U"]  # the rest inherited as it is


def test_the_configured_D_variants_put_their_regime_examples_at_the_main_reduced_velocity():
    import yaml

    from wfhelp import REPO
    from vivnes.config.settings import flow_speeds_in_m_per_s, m_per_s_per_U_r, variant_configs

    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    main = flow_speeds_in_m_per_s(cfg)
    for name in ("D_0.02", "D_0.05"):
        v = flow_speeds_in_m_per_s(variant_configs(cfg)[name])
        for fig in ("fig02", "fig03", "fig04", "fig05", "fig06"):
            U_r_main = main["regimes"][fig]["U"] / m_per_s_per_U_r(main["physics"])
            U_r_variant = v["regimes"][fig]["U"] / m_per_s_per_U_r(v["physics"])
            assert U_r_variant == pytest.approx(U_r_main, rel=2e-4), (name, fig)
