"""Named variants of the configuration: built side by side, never touching the main results."""
import pandas as pd
import pytest

from wfhelp import (copy_run, copy_workflow, early, early_result, outputs, planned, smk, smk_cmd,
                    tiny_config, write_config)

pytestmark = pytest.mark.slow  # runs Snakemake (README, "Conventions and CI")

VARIANTS = {
    "D_0.05": {"physics": {"D": 0.05},
               "regimes": {"scan_U": {"start": 4.0, "stop": 5.3, "n": 4, "unit": "U_r"}},
               "sweeps": {"fig07": {"U": {"start": 4.0, "stop": 5.3, "n": 6, "unit": "U_r"}},
                          "fig08": {"U": {"start": 4.0, "stop": 5.3, "n": 6, "unit": "U_r"}}}},
    "dt_0.05": {"run": {"dt": 0.05}},
}


def variant_config(variants=VARIANTS, absorber_variants=("D_0.05",)):
    cfg = tiny_config()
    cfg["variants"] = variants
    cfg["absorbers"]["variants"] = [v for v in absorber_variants if v in variants]
    return cfg


@early("tiny_absorbers")
def _variants_build(run, tiny_absorbers, tmp):
    """The main results built first (a copy of the session's build with the main absorber
    study, which the robustness table reads), then two variants configured and the
    robustness table built: in the background, as soon as the session's build is."""
    d = copy_run(tiny_absorbers, tmp / "work")
    write_config(d, variant_config())
    before = outputs(d)
    return d, before, run(smk_cmd(d, "robustness"))


@pytest.fixture(scope="module")
def work(tmp_path_factory, tiny_absorbers):
    d, before, r = early_result(_variants_build, tmp_path_factory)
    assert r.returncode == 0, r.stdout + r.stderr
    return d, before


def test_variants_build_into_their_own_folders_and_main_results_are_untouched(work):
    d, before = work
    after = outputs(d)
    assert {k: after[k] for k in before} == before
    for name in VARIANTS:
        claims = pd.read_csv(d / "results" / "variants" / name / "tables" / "claims.csv")
        assert len(claims) >= 17
    # new in the main folder: the robustness table only (the main absorber study its absorber
    # rows need was built before, and is untouched)
    assert not [k for k in after if k not in before and not k.startswith("variants/")
                and k not in ("robustness.md", "tables/robustness.csv")]


def test_robustness_table_has_one_verdict_column_per_variant(work):
    d, _ = work
    t = pd.read_csv(d / "results" / "tables" / "robustness.csv")
    assert list(t.columns) == ["claim", "where", "main", *VARIANTS, "changes", "evidence"]
    paper = t[~t["where"].str.startswith("absorber study")]
    assert set(paper[["main", *VARIANTS]].to_numpy().ravel()) <= {"reproduced", "partly", "not reproduced",
                                                                "undetermined"}
    # the absorber study's verdicts, for main and the variant of absorbers.variants only
    absorbers = t[t["where"].str.startswith("absorber study")]
    assert "the rotational NES suppresses more than a TMD of equal mass (band S)" in set(absorbers.claim)
    assert set(absorbers[["main", "D_0.05"]].to_numpy().ravel()) <= {"holds", "partly", "does not hold",
                                                                 "undetermined"}
    assert absorbers["dt_0.05"].isna().all()  # "n/a" in the file, which pandas reads as NaN
    assert "| the rotational NES suppresses more than a TMD of equal mass (band S) |" in (
        d / "results" / "robustness.md").read_text()
    assert (d / "results" / "robustness.md").read_text().startswith("# Robustness")


def test_a_grid_in_reduced_velocity_scales_with_D(work):
    d, _ = work
    curve = pd.read_parquet(d / "results/variants/D_0.05/data/sweeps/fig07/r_r=0.05.parquet")
    f0D = 62.8 * 0.05 / (2 * 3.141592653589793)  # m/s per unit U_r at D = 0.05 m
    assert curve.U.min() == pytest.approx(4.0 * f0D) and curve.U.max() == pytest.approx(5.3 * f0D)


def test_editing_one_variant_reruns_only_that_variant(work):
    d, _ = work
    cfg = variant_config({**VARIANTS, "dt_0.05": {"run": {"dt": 0.04}}})
    write_config(d, cfg)
    try:
        jobs = planned(d, target="robustness")
    finally:
        write_config(d, variant_config())
    assert jobs and all(k.startswith("variant_dt_0_05_") or k in ("robustness_table", "robustness")
                        for k in jobs), jobs


@pytest.mark.parametrize("override, words", [
    ({"physics": {"D": -0.02}}, ["variants.bad.physics.D", "minimum"]),
    ({"physics": {"Dee": 0.02}}, ["variants.bad", "Dee"]),
    ({"run": {"tau_end": 20.0}}, ["variants.bad.run.tau_end"]),
])
def test_a_broken_variant_is_refused_before_any_job(tmp_path, override, words):
    d = copy_workflow(tmp_path, variant_config({"bad": override}))
    r = smk(d, "-n", "all")
    text = r.stdout + r.stderr
    assert r.returncode != 0
    for w in words:
        assert w in text, (w, text[-1500:])
    assert not (d / "results").exists()


@pytest.mark.parametrize("map_sample", [10, 0])
def test_robustness_requests_the_intermediates_of_a_variants_claims(tmp_path, map_sample):
    """What a variant's `all` builds but figures and Markdown, robustness builds too, but for the data
    no claim reads: basins, hysteresis, the lock-in frequencies, the swarm's check against its
    landscapes, and the regime maps unless the Lyapunov check samples them (the configured
    variants' map_sample: 0)."""
    variant = {**VARIANTS["D_0.05"], "review": {"lyapunov": {"map_sample": map_sample}}}
    d = copy_workflow(tmp_path, variant_config({"D_0.05": variant}))
    prefix = "variant_D_0_05_"
    everything = planned(d, target=f"{prefix}all")
    robustness = planned(d, target="robustness")
    unread = {"basin_chunk", "gather_basin", "hysteresis_curve", "frequency_curve", "pso_landscape",
              "pso_check"} | (
        set() if map_sample else {"map_chunk", "gather_map"})
    data = {k: n for k, n in everything.items() if k.startswith(prefix)
            and not k[len(prefix):].startswith(("plot_", "pso_optima_md", "lyapunov_md", "all"))
            and k[len(prefix):] not in unread}
    assert {k: robustness.get(k) for k in data} == data
    assert not {f"{prefix}{r}" for r in unread} & set(robustness), robustness
    assert (f"{prefix}map_chunk" in data) == bool(map_sample)
    # the main run's absorber study too (absorbers.variants' verdicts are beside it), and the
    # variant's own: the robustness table reads both
    assert {"absorbers_optimise", "absorbers_table", f"{prefix}absorbers_table"} <= set(robustness)


def test_robustness_rebuilds_a_deleted_variant(work, tmp_path):
    d, _ = work
    variant = d / "results" / "variants" / "D_0.05"
    aside = tmp_path / "D_0.05"
    assert planned(d, target="robustness") == {}  # built: nothing to be done
    variant.rename(aside)
    try:
        jobs = planned(d, target="robustness")
    finally:
        aside.rename(variant)
    assert jobs.get("variant_D_0_05_sweep_curve") == 4 and jobs.get("variant_D_0_05_claims") == 1, jobs
    assert not [k for k in jobs if k.startswith("variant_dt_0_05_")], jobs
