"""Compile the RK4 kernels every simulation job uses (numba's cache refreshed first)."""
import time

from vivnes.integrate import set_threads
from vivnes.kernels import compile_rk4, refresh_cache
from vivnes.logs import job_logger


def main(clear_cache, log):
    t0 = time.perf_counter()
    if clear_cache:
        log.info("cache refreshed: %d stale kernel files removed", refresh_cache())
    compile_rk4()
    log.info("RK4 kernels ready in %.1f s", time.perf_counter() - t0)


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(snakemake.params.clear_cache, job_logger(snakemake.log[0]))
