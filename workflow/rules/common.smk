# Shared helpers: the code each rule runs (its inputs, so an edit reruns exactly the
# jobs that run it), the output lists, and the configuration slices each job gets.
import os
import re

from vivnes.pipeline.codeinputs import ImportCache, code_inputs, code_stamp
from vivnes.pipeline.snakemake_internals import shared
from vivnes.pipeline.archive import is_result
from vivnes.pipeline.jobplan import made_for
from vivnes.config.limits import basin_shards, chaotic_cases, map_shards
from vivnes.pipeline.report_order import figure_labels
from vivnes.config.settings import curve_stems as settings_curve_stems
from vivnes.config.settings import curve_value as settings_curve_value
from vivnes.config.settings import (
    lyapunov_settings,
    m_per_s_per_U_r,
    map_names,
    regime_cases,
    swarm_settings,
    variant_configs,
    variant_module,
)

# one cache for the main workflow and its variants (each module runs this file again); and
# each file's imports by content, between runs (the main Snakefile saves it once read)
_CODE = shared(workflow, "vivnes_code_inputs", dict)
_DIGESTS = shared(workflow, "vivnes_code_digests", dict)  # each file's, once per run
CODE_IMPORTS = shared(
    workflow,
    "vivnes_code_imports",
    lambda: ImportCache(os.path.join(".snakemake", "vivnes", "code-imports.json")),
)


def code(script):
    """A rule's code inputs: its script and the import closure of the library modules
    it uses (vivnes.pipeline.codeinputs), computed once when the DAG is built (an edit reruns
    only what runs it); paths relative to the workflow directory, so that a finished
    tree copied elsewhere is up to date.  And a stamp of their contents, rewritten when
    they change (.snakemake/vivnes/code/<script>.sha256, kept with Snakemake's record by
    vivnes.pipeline.record): an edit that keeps the file's old mtime reruns what it touches too."""
    if script not in _CODE:
        base = os.path.dirname(WORKFLOW_DIR)  # the checkout: workflow/ and src/
        path = os.path.join(WORKFLOW_DIR, "scripts", script)
        files = code_inputs(path, os.path.join(base, "src", "vivnes"), base, CODE_IMPORTS)
        files = [os.path.normpath(os.path.join(os.path.relpath(base), f)) for f in files]
        stamp = os.path.join(".snakemake", "vivnes", "code", f"{script}.sha256")
        _CODE[script] = [*files, local(code_stamp(stamp, files, base, _DIGESTS))]
    return _CODE[script]


# in a variant, the main run's compile jobs (their paths kept out of the variant's prefix)
MAIN_COMPILED = {
    k: [] if VARIANT is None else [local(f"results/logs/compile_{k}.done")] for k in ("kernels", "reference")
}
REGIME_CASES = regime_cases(config)
SWEEP_FIGS = list(config["sweeps"])


def curve_stems(fig):
    """The curves of one bifurcation figure (vivnes.config.settings.curve_stems)."""
    return settings_curve_stems(config, fig)


def curve_value(w):
    """The configured value of the curve {w.vary}={w.value} of sweeps.{w.fig} (not the rounded name)."""
    return settings_curve_value(config, w.fig, w.vary, w.value)


def curve_files(fig):
    return expand("results/data/sweeps/{fig}/{curve}.parquet", fig=fig, curve=curve_stems(fig))


def accuracy_files(fig):
    """The accuracy sample of a bifurcation figure: one table for all its curves."""
    return expand("results/data/accuracy/{fig}.parquet", fig=fig)


def alternatives(names):
    """A wildcard constraint matching exactly the configured names."""
    return "|".join(re.escape(str(n)) for n in names)


PSO = config["pso"]
PSO_FLOWS = list(PSO["flows"])
MAPS = config["maps"]
MAP_NAMES = map_names(config)
BASINS = config["basins"]
HYST = config["hysteresis"]
REVIEW = config["review"]
# what the jobs read of `run`: run.dt_override is the config checks' and the claims' alone, so
# that setting it reruns only the claims
RUN = {k: v for k, v in config["run"].items() if k != "dt_override"}
# the layout every figure reads; plot.no_viv_A is the regime maps' alone (an edit reruns those)
PLOT = {k: v for k, v in config["plot"].items() if k != "no_viv_A"}
U_PER_U_R = m_per_s_per_U_r(config["physics"])  # m/s per unit of reduced velocity: f0 D


def declared_outputs():
    """Every file this configuration makes: what `all` and `absorbers` request, and the
    outputs of the rules without wildcards (robustness, ...).  Targets outside it are refused."""
    out = [str(f) for f in rules.all.input]
    out += [str(f) for f in rules.absorbers.input]  # the absorber study's files (not in `all`)
    out += [str(f) for f in rules.cylinders.input]  # the design chart's (not in `all`)
    out += [str(f) for k in DESIGN_CELLS for f in expand(rules.design_cell.output[0], k=k)]
    for r in workflow.rules:
        if not r.has_wildcards():
            out += [str(f) for f in r.output]
    return out


def archive_files():
    """The result files the archive packs: every output of the jobs that make what the
    archive job's inputs name (rules/paper.smk; with paper.robustness every variant's files, as
    `robustness` requests them), upstream included (vivnes.pipeline.jobplan.made_for); nothing
    else under results/ (a curve an older config made, a file saved there by hand)."""
    wanted = [*rules.all.input, *rules.absorbers.input, *ARCHIVE_NEEDS]
    if PAPER["robustness"] and hasattr(rules, "robustness"):
        wanted += rules.robustness.input
    if PAPER_CHART:
        wanted += rules.cylinders.input
    return [f for f in made_for(workflow.rules, wanted) if is_result(f)]


def data_outputs():
    """Every intermediate file `all` needs (Parquet and tables), built from the same
    functions and outputs as the jobs; `all` requests them too, so that a missing one is
    rebuilt (Snakemake does not rebuild a missing input of an up-to-date output)."""
    out = expand(rules.regime_example.output[0], fig=REGIME_CASES)
    out += list(rules.accuracy_regimes.output)
    for fig in [*SWEEP_FIGS, "fig10"]:
        out += curve_files(fig) + accuracy_files(fig)
    out += expand(rules.pso_run.output[0], flow=PSO_FLOWS, criterion=PSO["criteria"])
    out += expand(rules.pso_landscape.output[0], flow=PSO_FLOWS)
    out += list(rules.optimum_timeseries.output)
    for name in MAP_NAMES:
        out += map_chunks(name) + expand(rules.gather_map.output[0], map=name)
    for case in BASINS["cases"]:
        out += basin_chunks(case) + expand(rules.gather_basin.output[0], case=case)
    out += list(rules.hysteresis_curve.output)
    out += list(rules.frequency_curve.output)
    out += list(rules.lyapunov_check.output)
    return out


wildcard_constraints:
    criterion=alternatives(PSO["criteria"]),
    flow=alternatives(PSO_FLOWS),
    map=alternatives(MAP_NAMES),
    case=alternatives(BASINS["cases"]),
    vary=alternatives({sw["vary"] for sw in config["sweeps"].values()}),
    value=alternatives(sorted({c.split("=", 1)[1] for fig in SWEEP_FIGS for c in curve_stems(fig)})),
    curve=alternatives([c for fig in [*SWEEP_FIGS, "fig10"] for c in curve_stems(fig)]),
    k="[0-9]+",


def settings_for(criterion):
    return swarm_settings(PSO, criterion)


def map_spec(name):
    """The map's grid and its fixed design fields (taken from the sweep it is 'like')."""
    m = MAPS[name]
    sw = config["sweeps"][m["like"]]
    return {"vary": sw["vary"], "values": m["values"], "U": m["U"], "fixed": sw["fixed"]}


def map_chunks(name):
    return expand(rules.map_chunk.output[0], map=name, k=range(map_shards(config, name)))


def basin_chunks(case):
    return expand(rules.basin_chunk.output[0], case=case, k=range(basin_shards(config)))


def basin_design(case):
    if case.endswith("_optimum"):
        return {"optimum": case[: -len("_optimum")]}
    c = config["regimes"][case]
    return {"m_r": c["m_r"], "r_r": c["r_r"], "zeta_theta": c["zeta_theta"], "U": c["U"]}


def figures(*stems):
    """Every figure's PDF and PNG."""
    return [f"results/{s}.{ext}" for s in stems for ext in ("pdf", "png")]


def variant_rule(name, rule):
    """The rule ``rule`` of the variant ``name`` (its paths under results/variants/<name>/)."""
    return getattr(rules, f"{variant_module(name)}{rule}")


def runs_named(section):
    """The runs whose study of ``section`` joins the robustness table: main and the variants
    ``<section>.variants`` names (none if it names none)."""
    named = config[section].get("variants", [])
    return ["main", *named] if named else []


def run_rule(run, name):
    """``rules.<name>`` of the run ``run`` (the main workflow's, or the variant's module's)."""
    return getattr(rules, name) if run == "main" else variant_rule(run, name)


def variant_intermediates(name):
    """The intermediates of the variant ``name`` that its claims and optima are built from:
    what its `all` lists as data but the basins, the hysteresis loop, the lock-in
    frequencies and the swarm's check landscapes (no claim reads them) and, unless its
    Lyapunov check samples them, the regime maps (a variant's figures alone do not justify
    their cost)."""
    unread = ["basin_chunk", "gather_basin", "hysteresis_curve", "frequency_curve", "pso_landscape"]
    if not variant_rule(name, "lyapunov_check").input.maps:
        unread += ["map_chunk", "gather_map"]
    skip = [variant_rule(name, r).rule for r in unread]
    return [f for f in variant_rule(name, "all").input.data if not any(r.is_producer(f) for r in skip)]
