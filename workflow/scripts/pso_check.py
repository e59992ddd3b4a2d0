"""The swarm-versus-grid check (CSV): one row per criterion and flow."""

from vivnes.analysis.swarm_check import swarm_check
from vivnes.io import read_metadata, read_parquet, write_csv
from vivnes.pipeline.jobrecord import job_logger


def main(paths_to_runs, paths_to_landscapes, path_to_csv, *, log):
    runs = [read_metadata(p) for p in paths_to_runs]
    landscapes = {read_metadata(p)["flow"]: read_parquet(p) for p in paths_to_landscapes}
    check = swarm_check(runs, landscapes)
    write_csv(check, path_to_csv, float_format=None)
    log.info("\n%s", check.to_string())


if __name__ == "__main__":
    main(snakemake.input.runs, snakemake.input.landscapes, snakemake.output[0],
         log=job_logger(snakemake.log[0], snakemake.params))
