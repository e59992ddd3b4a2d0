# vivnes: rebuild the figures and tables of the rotational-NES VIV paper.
#   snakemake -j2 all            everything
#   snakemake results/fig07.pdf  one figure
import copy
import os
import sys

# this checkout's library, here and in every job, whatever else is installed (an editable
# install of another clone): the code inputs of the rules are its files (common.smk)
_LIBRARY = os.path.join(workflow.basedir, "src")
sys.path[:] = [_LIBRARY, *(p for p in sys.path if p != _LIBRARY)]
from vivnes.logs import library_problem, pin_library

_problem = library_problem(os.path.join(_LIBRARY, "vivnes"))  # imported before this file ran
if _problem:
    raise ValueError(_problem)
pin_library()  # the jobs' PYTHONPATH, and the library each job checks it runs

from snakemake.utils import min_version
from vivnes import checks
from vivnes.canonical import canonical
from vivnes.io import corrupt_parquet_files, remove_stale_temps
from vivnes.rawconfig import raw_configs_problems
from vivnes.checkmemo import remembered_config_problems
from vivnes.cmdline import asks_only_for, command_line_targets
from vivnes.checks import load_schema
from vivnes.settings import flow_speeds_in_m_per_s

min_version("9.0")
SCHEMA = os.path.join(workflow.basedir, "workflow", "schemas", "config.schema.yaml")

# the raw files first: binary, YAML syntax (with its line), YTE templating (code); before
# `configfile:`, which would run a YTE template (--configfile ones are read before this file)
_problems = raw_configs_problems(["config.yaml", *workflow.config_settings.configfiles])
if _problems:
    raise ValueError("\n".join(_problems))


configfile: "config.yaml"


report: "workflow/report/workflow.rst"


VARIANT = workflow.modifier.namespace  # None in the main workflow; a variant's module name
if VARIANT is None:  # a variant's config was checked here already, with its whole key path
    # NaN (JSON Schema lets it through) and unsafe names, the schema (one line per key, not
    # the schema), then the rest, main and variants; not again for the last config that passed
    _problems = remembered_config_problems(
        config, SCHEMA, os.path.join(".snakemake", "vivnes", "passed-config.sha256")
    )
    if _problems:
        raise ValueError("invalid config.yaml:\n  " + "\n  ".join(_problems))
    # as written (flow speeds in their own units): each variant converts its own, at its own D
    CONFIG_AS_WRITTEN = copy.deepcopy(config)
# grids in reduced velocity become m/s; then one canonical form (floats as floats, keys in the
# schema's order, no per-criterion setting equal to the common one): equal values rerun nothing
config.update(canonical(flow_speeds_in_m_per_s(config), load_schema(SCHEMA)))


include: "workflow/rules/common.smk"
include: "workflow/rules/compile.smk"
include: "workflow/rules/regimes.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/optimisation.smk"
include: "workflow/rules/beyond.smk"
include: "workflow/rules/lyapunov.smk"
include: "workflow/rules/review.smk"
include: "workflow/rules/absorbers.smk"


if VARIANT is None:  # the article and the results archive: the main workflow's only

    include: "workflow/rules/paper.smk"


rule all:
    default_target: True
    input:
        figures(*REGIME_CASES, *SWEEP_FIGS, "fig09", "fig10"),
        figures("fig_phase"),
        figures("fig_pso_landscape", "fig_pso_convergence"),
        rules.pso_optima.output,
        rules.pso_optima_md.output,
        rules.claims.output,
        rules.accuracy_table.output,
        rules.lyapunov_md.output,
        figures(*(f"fig_regime_map_{m}" for m in MAP_NAMES), "fig_hysteresis", "fig_basins"),
        figures("fig_frequency"),
        data=data_outputs(),  # every intermediate too: a missing one is rebuilt
    localrule: True


# the variants' modules (config variants:), unless the command can need none of them: only
# targets (and rules or files named by -R, -U, -P, --omit-from) of the main workflow, no
# option that reads every rule, no profile but profiles/default (vivnes.cmdline)
if VARIANT is None:
    _MAIN_TARGETS = {r.name for r in workflow.rules} | set(map(os.path.normpath, declared_outputs()))
    _MAIN_TARGETS -= PAPER_VARIANT_TARGETS  # paper.robustness: the article needs the variants
    if not asks_only_for(lambda t: os.path.normpath(t) in _MAIN_TARGETS):

        include: "workflow/rules/variants.smk"


if VARIANT is None:
    CODE_IMPORTS.save()  # every rule's code inputs are known (common.smk)
    # targets this configuration does not make, named by their config key, before any job
    _problems = checks.target_problems(command_line_targets(), declared_outputs(), config)
    if _problems:
        raise ValueError("\n".join(_problems))
    # a Parquet file that fails its digest, before any job (a job's outputs are deleted
    # when it starts): Snakemake would take it as up to date and its consumers read it.
    # Once per run: not again in each job of a cluster run (each job checks what it reads)
    # (a file of an older vivnes, with no digest, passes: its writer has changed, so it is rewritten)
    _problems = corrupt_parquet_files("results", undigested_ok=True) if workflow.is_main_process else []
    _rebuild = "delete it, and `snakemake all` (a variant's: `robustness`) rebuilds it"
    if _problems:
        raise ValueError("\n".join(f"{p}; {_rebuild}" for p in _problems))

    include: "workflow/rules/scheduler.smk"

    onstart:
        remove_stale_temps("results")  # temporary files of killed writers (never outputs)
        without_rate_limiter()  # scheduler.smk
