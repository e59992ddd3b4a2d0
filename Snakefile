# vivnes: rebuild the figures and tables of the rotational-NES VIV paper.
#   snakemake -j2 all            everything
#   snakemake results/fig07.pdf  one figure
from snakemake.utils import validate
from vivnes.settings import config_problems, yaml_problem

_yaml_error = yaml_problem("config.yaml")  # Snakemake's own message would not say where
if _yaml_error:
    raise ValueError(_yaml_error)


configfile: "config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")

_problems = config_problems(config)
if _problems:
    raise ValueError("invalid config.yaml:\n  " + "\n  ".join(_problems))


include: "workflow/rules/common.smk"
include: "workflow/rules/compile.smk"
include: "workflow/rules/regimes.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/optimisation.smk"
include: "workflow/rules/review.smk"
include: "workflow/rules/beyond.smk"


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
