"""Compile the RK4 kernels every simulation job uses (after clearing numba's cache, which
does not notice edits of the modules a kernel inlines)."""
import time

from vivnes.cases import run_with_baseline
from vivnes.integrate import clear_kernel_cache, set_threads
from vivnes.logs import job_logger
from vivnes.params import Parameters


def main(clear_cache, log):
    t0 = time.perf_counter()
    if clear_cache:
        log.info("cleared %d cached kernel files", clear_kernel_cache())
    p = Parameters(tau_end=2.0, tau_permanent=1.0)
    run_with_baseline([p], record=True)
    run_with_baseline([p])
    run_with_baseline([p], lyapunov=False)
    log.info("RK4 kernels ready in %.1f s", time.perf_counter() - t0)


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(snakemake.params.clear_cache, job_logger(snakemake.log[0]))
