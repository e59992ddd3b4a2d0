"""The optima table (CSV): one row per criterion and flow."""

from vivnes.config import settings
from vivnes.numerics.integrate import set_threads
from vivnes.io import read_metadata, write_csv
from vivnes.pipeline.jobrecord import job_logger
from vivnes.study.objective import Flow
from vivnes.study.swarm import optima_table


def main(paths_to_runs, path_to_csv, *, physics, run, classifier, zeta_theta, flows, log):
    runs = [read_metadata(p) for p in paths_to_runs]
    table = optima_table(runs, settings.parameters(physics, run), zeta_theta,
                         {name: Flow(**spec) for name, spec in flows.items()},
                         settings.thresholds(classifier), settings.simulate_options(run))
    # full precision: Figs 9-10, the hysteresis, basins and accuracy jobs read the optimum back
    # from this table, and a 6-digit m_r moves a chaotic band's S by ~0.01
    write_csv(table, path_to_csv, float_format=None)
    log.info("\n%s", table.to_string())


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(snakemake.input.runs, snakemake.output.csv, log=job_logger(snakemake.log[0], snakemake.params),
         **snakemake.params)
