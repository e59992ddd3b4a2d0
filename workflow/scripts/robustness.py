"""results/robustness.md: the claims' verdicts per variant of the configuration."""
import pandas as pd

from vivnes.io import read_csv, write_csv
from vivnes.pipeline.jobrecord import job_logger
from vivnes.present.mdhtml import write_markdown
from vivnes.present.reports import robustness_markdown
from vivnes.analysis.robustness import optima_by_variant, robustness_table


def main(paths_to_claims, paths_to_optima, paths_to_absorbers, paths_to_design, path_to_md, path_to_html,
         path_to_csv, *, names, absorber_runs, design_runs, overrides, log):
    claims = {n: read_csv(p) for n, p in zip(names, paths_to_claims)}
    # the absorber study's and the design chart's verdicts, as claims
    for n, p in [*zip(absorber_runs, paths_to_absorbers), *zip(design_runs, paths_to_design)]:
        claims[n] = pd.concat([claims[n], read_csv(p)], ignore_index=True)
    table = robustness_table(claims)
    optima = optima_by_variant({n: read_csv(p) for n, p in zip(names, paths_to_optima)})
    write_csv(table, path_to_csv, float_format=None)
    write_markdown(robustness_markdown(table, optima, overrides), path_to_md, path_to_html)
    log.info("\n%s", table[["claim", *names]].to_string())


if __name__ == "__main__":
    main(snakemake.input.claims, snakemake.input.optima, snakemake.input.absorbers, snakemake.input.design,
         snakemake.output.md, snakemake.output.html, snakemake.output.csv,
         log=job_logger(snakemake.log[0], snakemake.params), **snakemake.params)
