# vivnes: rebuild the figures and tables of the rotational-NES VIV paper.
#   snakemake -j2 all            everything
#   snakemake results/fig07.pdf  one figure
from snakemake.utils import validate

configfile: "config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/compile.smk"
include: "workflow/rules/regimes.smk"
include: "workflow/rules/sweeps.smk"


rule all:
    input:
        REGIME_FIGS,
        SWEEP_FIGS,
