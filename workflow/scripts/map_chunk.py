"""One shard of a regime map."""
from vivnes import settings
from vivnes.integrate import set_threads
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger
from vivnes.maps import evaluate_shard, map_points


def main(path_to_output, k, *, physics, run, classifier, spec, size, log):
    points = map_points(settings.grid(spec["U"]), spec["vary"], settings.grid(spec["values"]),
                        spec["fixed"])
    log.info("map shard %d: %s", k, describe(spec=spec, size=size))
    table = evaluate_shard(points, size, k, settings.parameters(physics, run), log=log,
                           thresholds=settings.thresholds(classifier),
                           **settings.simulate_options(run))
    write_parquet(table, path_to_output)


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(snakemake.output[0], int(snakemake.wildcards.k), log=job_logger(snakemake.log[0]),
         **snakemake.params)
