"""vivnes.config.checks and vivnes.config.limits on plain configs, and
vivnes.pipeline.refused_targets on stand-ins of the rules (no Snakemake run): targets, grids,
job counts.  tests/test_hostile.py refuses the same targets through the real rules."""
from types import SimpleNamespace

import pytest

from vivnes.config.checks import config_problems
from vivnes.config.limits import (
    basin_shards,
    grid_jobs,
    grid_sizes,
    job_integrations,
    limits,
    map_shards,
    runtime_estimate,
    runtime_note,
)
from vivnes.pipeline.refused_targets import EXPLAIN, target_problems

from wfhelp import tiny_config


def stand_in(name, *outputs):
    """A rule as vivnes.pipeline.refused_targets reads one: its name, output patterns, wildcards."""
    return SimpleNamespace(name=name, output=list(outputs), has_wildcards=lambda: "{" in outputs[0])


#: the rules' output patterns (workflow/rules/*.smk), under a module's prefix as in
#: `use rule * from vivnes as vivnes_*`, and a variant's copy that must not be taken
RULES = [
    stand_in("vivnes_variant_x_map_chunk", "results/variants/x/data/maps/{map}/chunk{k}.parquet"),
    stand_in("vivnes_accuracy_sample", "results/data/accuracy/{fig}.parquet"),
    stand_in("vivnes_sweep_curve", "results/data/sweeps/{fig}/{vary}={value}.parquet"),
    stand_in("vivnes_optimum_curve", "results/data/sweeps/fig10/S.parquet",
             "results/data/sweeps/fig10/E.parquet"),
    stand_in("vivnes_map_chunk", "results/data/maps/{map}/chunk{k}.parquet"),
    stand_in("vivnes_basin_chunk", "results/data/basins/{case}/chunk{k}.parquet"),
    stand_in("vivnes_gather_map", "results/data/maps/{map}.parquet"),
    stand_in("vivnes_gather_basin", "results/data/basins/{case}.parquet"),
    stand_in("vivnes_regime_example", "results/data/regimes/{fig}.parquet"),
    stand_in("vivnes_pso_landscape", "results/data/pso/{flow}/landscape.parquet"),
    stand_in("vivnes_pso_run", "results/data/pso/{flow}/{criterion}.parquet"),
    stand_in("vivnes_plot_regime", "results/{fig}.pdf", "results/{fig}.png"),
]


def test_every_explained_rule_has_a_stand_in():
    assert {r.name.removeprefix("vivnes_") for r in RULES} >= set(EXPLAIN)


@pytest.mark.parametrize("target, words", [
    ("results/data/maps/rr/chunk7.parquet", ["no such shard chunk7 of maps.rr", "make 3 shards",
                                             "chunk0 .. chunk2"]),
    ("results/data/maps/xx/chunk0.parquet", ["no such map xx in maps (configured: rr, mr)"]),
    ("results/data/basins/fig04/chunk9.parquet", ["no such shard chunk9 of basins (fig04)"]),
    ("results/data/basins/fig99.parquet", ["no such basin fig99 in basins.cases"]),
    ("results/data/regimes/fig99.parquet", ["no such regime example fig99", "fig02, fig03"]),
    ("results/data/pso/xx/S.parquet", ["no such flow xx in pso.flows (configured: band, omega1)"]),
    ("results/data/pso/band/XX.parquet", ["no such PSO output XX of flow band"]),
    ("results/data/sweeps/fig10/XX.parquet", ["no such curve XX of fig10 in pso.criteria"]),
    ("results/data/sweeps/fig07/r_r=-1.parquet", ["no such curve r_r=-1 in sweeps.fig07.values"]),
    ("results/data/sweeps/fig99/r_r=1.parquet", ["no such figure fig99 in sweeps"]),
    ("results/data/accuracy/fig99.parquet", ["no such accuracy table fig99"]),
    ("results/fig99.png", ["no such figure fig99 (configured: fig07"]),
    ("results/somewhere.txt", ["no such output results/somewhere.txt"]),
])
def test_an_undeclared_target_names_what_is_configured(target, words):
    [msg] = target_problems([target], ["results/fig07.pdf"], tiny_config(), RULES)
    for w in words:
        assert w in msg


def test_declared_targets_logs_and_variants_are_accepted():
    declared = ["results/fig07.pdf", "results/./data/maps/rr/chunk0.parquet"]
    targets = ["results/fig07.pdf", "results/data/maps/rr/chunk0.parquet", "results/logs/anything.log",
               "results/variants/x/fig99.pdf", "Snakefile"]
    assert target_problems(targets, declared, tiny_config(), RULES) == []


def test_shard_counts_follow_the_points_per_job():
    cfg = tiny_config()  # 3 x 4 map points in shards of 5, 4 x 3 basin points in shards of 4
    assert (map_shards(cfg, "rr"), basin_shards(cfg)) == (3, 3)
    cfg["maps"]["points_per_job"] = 12
    cfg["basins"]["points_per_job"] = 1
    assert (map_shards(cfg, "rr"), basin_shards(cfg)) == (1, 12)
    assert [g[2] for g in grid_sizes(cfg)] == [1, 1, 12, 12]
    assert grid_jobs(cfg) == 26


def test_more_shard_jobs_than_the_limit_is_refused_before_the_rules():
    cfg = tiny_config()  # the exact count, from the rules: tests/test_jobplan.py
    cfg["limits"] = {"jobs": grid_jobs(cfg) - 1}
    assert any(f"would run at least {grid_jobs(cfg)} jobs" in m for m in config_problems(cfg))
    cfg["limits"] = {"jobs": grid_jobs(cfg)}
    assert config_problems(cfg) == []


def test_every_grid_problem_is_reported_in_order():
    cfg = tiny_config()
    for g in (cfg["regimes"]["scan_U"], cfg["pso"]["fig10_U"], cfg["hysteresis"]["U"]):
        g["start"], g["stop"] = g["stop"], g["start"]
    cfg["run"]["tau_permanent"] = cfg["run"]["tau_end"]
    msgs = config_problems(cfg)
    keys = [m.split(":")[0].split(" ")[0] for m in msgs]
    assert keys == ["regimes.scan_U", "pso.fig10_U", "hysteresis.U", "run.tau_end", "run.dt"]


def test_a_grid_of_one_value_twice_and_an_r_r_sweep_through_zero_are_refused():
    cfg = tiny_config()
    cfg["regimes"]["scan_U"]["stop"] = cfg["regimes"]["scan_U"]["start"]  # n points all at one U
    cfg["sweeps"]["fig07"]["values"] = [0.0, 0.1]  # r_r = 0: no pendulum arm
    msgs = config_problems(cfg)
    assert any(m.startswith("regimes.scan_U: stop (1.2) must be greater than start (1.2)")
               for m in msgs), msgs
    assert "sweeps.fig07.values: r_r must be > 0" in msgs, msgs


def test_the_shared_schema_is_parsed_once_and_left_as_it_was(tmp_path):
    """load_schema gives every caller of one schema text the same object (parsed once, as
    the workflow checks the main config and each variant): the checks and the canonical
    form, run as the Snakefile runs them, leave it as it was; a new text is parsed anew."""
    import copy
    import shutil
    from pathlib import Path

    import yaml

    from vivnes.config.canonical import canonical
    from vivnes.config.checks import load_schema, schema_problems, variant_problems
    from vivnes.config.settings import flow_speeds_in_m_per_s
    from wfhelp import REPO

    path = str(REPO / "workflow" / "schemas" / "config.schema.yaml")
    schema = load_schema(path)
    before = copy.deepcopy(schema)
    cfg = tiny_config()
    cfg["variants"] = {"D_0.05": {"physics": {"D": 0.05}}, "dt": {"run": {"dt": 0.05}}}
    canonical(flow_speeds_in_m_per_s(cfg), load_schema(path))
    assert schema_problems(cfg, path) == [] and variant_problems(cfg, path) == []
    assert load_schema(path) is schema and schema == before
    assert before == yaml.safe_load(Path(path).read_text())
    edited = tmp_path / "schema.yaml"
    shutil.copy(path, edited)
    assert load_schema(str(edited)) is schema  # the same text
    edited.write_text(edited.read_text().replace("minimum: 2}", "minimum: 3}", 1))
    assert load_schema(str(edited)) != schema


def test_the_tiny_config_has_every_key_of_the_main_one():
    """.test/config/config.yaml is the main config cut down: a key added to one is added to
    the other (variants aside: the tests add their own)."""
    import yaml

    from wfhelp import REPO

    def keys(d, prefix=""):
        out = set()
        for k, v in d.items():
            out.add(prefix + str(k))
            if isinstance(v, dict) and k not in ("variants", "regimes", "sweeps", "maps"):
                out |= keys(v, f"{prefix}{k}.")
        return out

    main = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    main.pop("variants", None)
    assert keys(main) == keys(tiny_config())


def test_the_runtime_estimate_counts_the_planned_steps():
    cfg = tiny_config()
    base, parts = runtime_estimate(cfg)
    assert base * 3600 * limits(cfg)["step_rate"] == pytest.approx(
        sum(n for _, n, _ in job_integrations(cfg)) * (cfg["run"]["tau_end"] / cfg["run"]["dt"] + 1))
    cfg["pso"]["iterations"] *= 10  # the swarm's share grows tenfold, the rest stays
    swarm = dict((job, h) for job, h, _ in parts)["pso_run"]
    assert runtime_estimate(cfg)[0] == pytest.approx(base + 9 * swarm)
    cfg["limits"] = {"step_rate": limits(cfg)["step_rate"] / 2}
    assert runtime_estimate(cfg)[0] == pytest.approx(2 * (base + 9 * swarm))
    assert runtime_note(tiny_config()) is None


def test_a_build_past_max_hours_is_refused_naming_its_keys():
    cfg = tiny_config()  # the case: a million iterations of 5000 particles
    cfg["pso"].update(iterations=1_000_000, n_particles=5000)
    cfg["pso"].pop("per_criterion", None)
    [msg] = config_problems(cfg)
    assert "(limits.max_hours)" in msg and "at most 48 h" in msg
    assert "pso_run" in msg and "pso.n_particles x pso.iterations" in msg
    hours = runtime_estimate(cfg)[0]
    cfg["limits"] = {"max_hours": hours * 1.01}
    assert config_problems(cfg) == []
    assert runtime_note(cfg).startswith(f"vivnes: about {hours:.3g} h of CPU")


def _main_config():
    import yaml

    from wfhelp import REPO
    return yaml.safe_load((REPO / "config" / "config.yaml").read_text())


def _set(cfg, path, value):
    *keys, last = path.split(".")
    for k in keys:
        cfg = cfg[k]
    if value is None and last in cfg:
        del cfg[last]
    else:
        cfg[last] = value


@pytest.mark.parametrize("path, value, words", [
    # a curve that leaves a design field out would take the library's default (0.05), not the paper's
    ("sweeps.fig07.fixed.zeta_theta", None, ["sweeps.fig07.fixed: zeta_theta missing", "m_r, zeta_theta",
                                              "all but the varied r_r"]),
    ("sweeps.fig08.fixed", {}, ["sweeps.fig08.fixed: r_r, zeta_theta missing"]),
    # the accuracy check's finer step must be finer than the run's
    ("review.accuracy.dt_fine", 0.1, ["review.accuracy.dt_fine (0.1) must be below run.dt (0.1)",
                                      "run.dt / 4 = 0.025"]),
    ("review.lyapunov.check_window", [2000.0, 1000.0], ["review.lyapunov.check_window = [2000.0, 1000.0]",
                                                        "the end must be above the start"]),
    ("review.lyapunov.windows", {"start": 1000.0, "stop": 5500.0, "width": 1000.0},
     ["review.lyapunov.windows: stop - start (5500.0 - 1000.0) must be a positive whole multiple of width"]),
    ("review.lyapunov.windows", {"start": 5000.0, "stop": 1000.0, "width": 1000.0},
     ["review.lyapunov.windows: stop - start"]),
    # the claim "the chaos persists" needs a chaotic case (a bare StopIteration once)
    ("review.lyapunov.cases", ["fig03"], ["review.lyapunov.cases = [fig03] holds no regime example",
                                          "at least one"]),
    ("regimes.fig06.regime", "periodic", ["review.lyapunov.cases = [fig06, fig03] holds no regime"]),
    # criteria the swarm does not run
    ("pso.criteria", ["total_energy", "nes_share"],
     ["frequency.baseline_of: S is not one of pso.criteria",
      "hysteresis.criterion: S is not one of pso.criteria",
      "basins.cases[0]: S_optimum: the optimum of S is not one"]),
    ("run.dt", 1500.0, ["run.dt (1500.0) must not exceed run.tau_end - run.tau_permanent (1000)"]),
])
def test_a_setting_that_would_silently_change_a_result_is_refused_naming_its_key(path, value, words):
    cfg = _main_config()
    assert config_problems(cfg) == []
    _set(cfg, path, value)
    text = "\n".join(config_problems(cfg))
    for w in words:
        assert w in text, text


def test_the_runtime_estimate_follows_the_lyapunov_windows():
    """The Lyapunov check was counted as a run of run.tau_end per case and start, whatever its
    windows: a check window a thousand times the run left the estimate as it was."""
    from vivnes.config.limits import LYAPUNOV_COST, lyapunov_integrations

    cfg = _main_config()
    L = cfg["review"]["lyapunov"]
    L.update(check_members=0, ensemble=0, map_sample=0, dop853_windows=False, check_window=None, windows=None)
    three = sum(LYAPUNOV_COST.values())
    # fig06 and fig03 by the three methods over [tau_permanent, tau_end]; fig06 by the kernel
    # to the windows' stop, tau_permanent + 9 (tau_end - tau_permanent) = 5 tau_end
    assert lyapunov_integrations(cfg) == pytest.approx(2 * three + 5)
    L["check_window"] = [1000.0, 2e6]
    assert lyapunov_integrations(cfg) == pytest.approx(2 * three * 1000 + 5)
    L.update(check_members=10, map_sample=3)  # fig06's starts by the kernel and DOP853; 3 per map
    extra = 10 * (LYAPUNOV_COST["kernel"] + LYAPUNOV_COST["dop853_tangent"]) * 1000 + 3 * 2 * 5
    assert lyapunov_integrations(cfg) == pytest.approx(2 * three * 1000 + 5 + extra)
