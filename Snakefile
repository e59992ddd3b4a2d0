# vivnes: rebuild the figures and tables of the rotational-NES VIV paper.
#   snakemake -j2 all            everything
#   snakemake results/fig07.pdf  one figure
from snakemake.utils import min_version, validate
from vivnes.settings import (
    config_problems,
    flow_grids_in_m_per_s,
    variant_problems,
    yaml_problem,
)

min_version("9.0")

_yaml_error = yaml_problem("config.yaml")  # Snakemake's own message would not say where
if _yaml_error:
    raise ValueError(_yaml_error)


configfile: "config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")

VARIANT = workflow.modifier.namespace  # None in the main workflow; a variant's module name
_problems = config_problems(config)
if VARIANT is None:
    _problems += variant_problems(config, "workflow/schemas/config.schema.yaml")
if _problems:
    raise ValueError("invalid config.yaml:\n  " + "\n  ".join(_problems))
config.update(flow_grids_in_m_per_s(config))  # grids in reduced velocity become m/s


include: "workflow/rules/common.smk"
include: "workflow/rules/compile.smk"
include: "workflow/rules/regimes.smk"
include: "workflow/rules/sweeps.smk"
include: "workflow/rules/optimisation.smk"
include: "workflow/rules/beyond.smk"
include: "workflow/rules/lyapunov.smk"
include: "workflow/rules/review.smk"


if VARIANT is None:

    include: "workflow/rules/variants.smk"


rule all:
    default_target: True
    input:
        figures(*REGIME_CASES, *SWEEP_FIGS, "fig09", "fig10"),
        figures("fig_pso_landscape", "fig_pso_convergence"),
        rules.pso_optima.output,
        rules.pso_optima_md.output,
        rules.claims.output,
        rules.accuracy_table.output,
        rules.lyapunov_check.output,
        figures(*(f"fig_regime_map_{m}" for m in MAP_NAMES), "fig_hysteresis", "fig_basins"),
    localrule: True
