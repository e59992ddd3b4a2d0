"""vivnes.config.checks and vivnes.config.limits on plain configs (no Snakemake): targets, grids,
job counts."""
import pytest

from vivnes.config.checks import config_problems, target_problems
from vivnes.config.limits import basin_shards, grid_sizes, map_shards, n_jobs, planned_jobs

from wfhelp import tiny_config


@pytest.mark.parametrize("target, words", [
    ("results/data/maps/rr/chunk7.parquet", ["no such shard chunk7 of maps.rr", "make 3 shards",
                                             "chunk0 .. chunk2"]),
    ("results/data/maps/xx/chunk0.parquet", ["no such map xx in maps (configured: rr, mr)"]),
    ("results/data/basins/fig04/chunk9.parquet", ["no such shard chunk9 of basins (fig04)"]),
    ("results/data/basins/fig99.parquet", ["no such basin fig99 in basins.cases"]),
    ("results/data/regimes/fig99.parquet", ["no such regime example fig99", "fig02, fig03"]),
    ("results/data/pso/xx/S.parquet", ["no such flow xx in pso.flows (configured: band, omega1)"]),
    ("results/data/pso/band/XX.parquet", ["no such PSO output XX of flow band"]),
    ("results/somewhere.txt", ["no such output results/somewhere.txt"]),
])
def test_an_undeclared_target_names_what_is_configured(target, words):
    [msg] = target_problems([target], [], tiny_config())
    for w in words:
        assert w in msg


def test_declared_targets_logs_and_variants_are_accepted():
    declared = ["results/fig07.pdf", "results/./data/maps/rr/chunk0.parquet"]
    targets = ["results/fig07.pdf", "results/data/maps/rr/chunk0.parquet", "results/logs/anything.log",
               "results/variants/x/fig99.pdf", "Snakefile"]
    assert target_problems(targets, declared, tiny_config()) == []


def test_shard_counts_follow_the_points_per_job():
    cfg = tiny_config()  # 3 x 4 map points in shards of 5, 4 x 3 basin points in shards of 4
    assert (map_shards(cfg, "rr"), basin_shards(cfg)) == (3, 3)
    cfg["maps"]["points_per_job"] = 12
    cfg["basins"]["points_per_job"] = 1
    assert (map_shards(cfg, "rr"), basin_shards(cfg)) == (1, 12)
    assert [g[2] for g in grid_sizes(cfg)] == [1, 1, 12, 12]
    jobs = planned_jobs(cfg)
    assert (jobs["map_chunk"], jobs["basin_chunk"]) == (2, 24)
    assert n_jobs(cfg) == n_jobs(tiny_config()) - (6 - 2) + (24 - 6)  # two maps, two basin cases


def test_the_job_count_grows_with_the_configured_names():
    cfg = tiny_config()
    cfg["sweeps"]["fig07"]["values"].append(0.4)
    cfg["pso"]["flows"]["slow"] = {"mode": "fixed_U", "U": [1.3]}
    jobs = planned_jobs(cfg)
    base = planned_jobs(tiny_config())
    assert jobs["sweep_curve"] == base["sweep_curve"] + 1
    assert jobs["pso_run"] == base["pso_run"] + len(cfg["pso"]["criteria"])
    assert jobs["pso_landscape"] == base["pso_landscape"] + 1


def test_too_many_jobs_is_refused_with_the_count():
    cfg = tiny_config()
    cfg["limits"] = {"jobs": n_jobs(cfg) - 1}
    assert any(f"would run {n_jobs(cfg)} jobs" in m for m in config_problems(cfg))
    cfg["limits"] = {"jobs": n_jobs(cfg)}
    assert config_problems(cfg) == []


def test_every_grid_problem_is_reported_in_order():
    cfg = tiny_config()
    for g in (cfg["regimes"]["scan_U"], cfg["pso"]["fig10_U"], cfg["hysteresis"]["U"]):
        g["start"], g["stop"] = g["stop"], g["start"]
    cfg["run"]["tau_permanent"] = cfg["run"]["tau_end"]
    msgs = config_problems(cfg)
    keys = [m.split(":")[0].split(" ")[0] for m in msgs]
    assert keys == ["regimes.scan_U", "pso.fig10_U", "hysteresis.U", "run.tau_end", "run.dt"]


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
