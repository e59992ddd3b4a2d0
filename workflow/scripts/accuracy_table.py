"""The accuracy table: Parquet, CSV and Markdown."""
import pandas as pd

from vivnes.io import write_csv, write_parquet, write_text
from vivnes.logs import job_logger
from vivnes.reports import accuracy_markdown


def main(paths_to_tables, path_to_parquet, path_to_csv, path_to_md, *, accuracy, log):
    table = pd.concat([pd.read_parquet(p) for p in paths_to_tables], ignore_index=True)
    write_parquet(table, path_to_parquet)
    write_csv(table, path_to_csv)
    write_text(accuracy_markdown(table, accuracy), path_to_md)
    log.info("wrote %s", path_to_md)


if __name__ == "__main__":
    main([snakemake.input.regimes, *snakemake.input.curves], snakemake.output.parquet,
         snakemake.output.csv, snakemake.output.md, log=job_logger(snakemake.log[0]),
         **snakemake.params)
