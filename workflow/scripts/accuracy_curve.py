"""Accuracy data: a sample of one curve's points, integrated three ways."""
import pandas as pd

from vivnes import settings
from vivnes.accuracy import compare, sample_indices
from vivnes.integrate import set_threads
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger


def main(path_to_curve, path_to_output, *, physics, run, classifier, accuracy, log):
    curve = pd.read_parquet(path_to_curve)
    rows = curve.iloc[sample_indices(len(curve), accuracy["points_per_curve"])]
    designs = [dict(m_r=r.m_r, r_r=r.r_r, zeta_theta=r.zeta_theta, U=r.U) for r in rows.itertuples()]
    log.info("accuracy of %d points: %s", len(designs), describe(designs=designs, accuracy=accuracy))
    table = compare([settings.parameters(physics, run, **d) for d in designs],
                    lyapunov_min=classifier["lyapunov_min"], **settings.accuracy_options(accuracy),
                    **settings.simulate_options(run))
    table.insert(0, "source", path_to_curve)
    write_parquet(table, path_to_output, metadata={"accuracy": accuracy})
    log.info("%d of %d points depend on the integrator", int(table.integrator_dependent.sum()),
             len(table))


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(snakemake.input.curve, snakemake.output[0], log=job_logger(snakemake.log[0]),
         **snakemake.params)
