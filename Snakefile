# vivnes: rebuild the figures and tables of the rotational-NES VIV paper.
#   snakemake -j2 all            everything
#   snakemake results/fig07.pdf  one figure
from snakemake.utils import validate
from vivnes import settings
from vivnes.io import remove_stale_temps

# the raw files first: binary, YAML syntax (with its line), YTE templating (code); before
# `configfile:`, which would run a YTE template (--configfile ones are read before this file)
_problems = settings.raw_configs_problems(["config.yaml", *workflow.config_settings.configfiles])
if _problems:
    raise ValueError("\n".join(_problems))


configfile: "config.yaml"


_problems = settings.precheck_problems(config)  # NaN (JSON Schema lets it through), unsafe names
if not _problems:
    validate(config, "workflow/schemas/config.schema.yaml")
    _problems = settings.config_problems(config)
if _problems:
    raise ValueError("invalid config.yaml:\n  " + "\n  ".join(_problems))


include: "workflow/rules/common.smk"
include: "workflow/rules/compile.smk"
include: "workflow/rules/regimes.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/optimisation.smk"
include: "workflow/rules/review.smk"
include: "workflow/rules/beyond.smk"


_problems = settings.target_problems(settings.command_line_targets(), final_outputs() + data_outputs(), config)
if _problems:
    raise ValueError("\n".join(_problems))


onstart:
    remove_stale_temps("results")  # temporary files of killed writers (never outputs)


# light rules run where Snakemake runs, never on a cluster node
localrules:
    all,
    compile_kernels,
    plot_regime,
    plot_bifurcation,
    plot_fig09,
    plot_fig10,
    plot_pso_diagnostics,
    plot_regime_map,
    plot_hysteresis,
    plot_basins,
    gather_map,
    gather_basin,
    accuracy_table,
    claims,


rule all:
    input:
        REGIME_FIGS,
        SWEEP_FIGS,
        PSO_OUTPUTS,
        "results/claims.md",
        "results/accuracy.md",
        BEYOND_OUTPUTS,
        data_outputs(),  # every intermediate too: a missing one is rebuilt
