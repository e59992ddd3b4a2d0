"""Compile (or load from numba's cache) the integrator's kernels."""
import time

from vivnes.cases import run_with_baseline
from vivnes.logs import job_logger
from vivnes.params import Parameters


def main(log):
    t0 = time.perf_counter()
    run_with_baseline([Parameters(tau_end=2.0, tau_permanent=1.0)], record=True)
    run_with_baseline([Parameters(tau_end=2.0, tau_permanent=1.0)])
    log.info("kernels ready in %.1f s", time.perf_counter() - t0)


if __name__ == "__main__":
    main(job_logger(snakemake.log[0]))
