"""results/claims.md: the paper's claims, the evidence from our runs, the verdicts."""
import pandas as pd

from vivnes.claims import claims_table
from vivnes.io import read_metadata, write_csv, write_text
from vivnes.logs import job_logger
from vivnes.reports import claims_markdown


def main(paths_to_regimes, paths_to_fig07, paths_to_fig08, path_to_optima, path_to_md,
         path_to_csv, *, lockin_A_LO_min, bounds, log):
    table = claims_table([read_metadata(p) for p in paths_to_regimes],
                         [pd.read_parquet(p) for p in paths_to_fig07],
                         [pd.read_parquet(p) for p in paths_to_fig08],
                         pd.read_csv(path_to_optima), bounds, lockin_A_LO_min)
    write_csv(table, path_to_csv, float_format=None)
    write_text(claims_markdown(table, lockin_A_LO_min), path_to_md)
    log.info("\n%s", table[["claim", "verdict"]].to_string())


if __name__ == "__main__":
    i = snakemake.input
    main(i.regimes, i.fig07, i.fig08, i.optima, snakemake.output.md, snakemake.output.csv,
         log=job_logger(snakemake.log[0]), **snakemake.params)
