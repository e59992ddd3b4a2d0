"""Compile (or load from numba's cache) every compiled kernel the simulation jobs use."""
import time

from vivnes.cases import run_with_baseline
from vivnes.dop853 import simulate_dop853
from vivnes.integrate import set_threads
from vivnes.logs import job_logger
from vivnes.lyapunov import tangent_lyapunov
from vivnes.params import Parameters


def main(log):
    t0 = time.perf_counter()
    p = Parameters(tau_end=2.0, tau_permanent=1.0)
    run_with_baseline([p], record=True)
    run_with_baseline([p])
    run_with_baseline([p], lyapunov=False)
    simulate_dop853(p)
    tangent_lyapunov(p)
    tangent_lyapunov(p, trajectory="rk4")
    log.info("kernels ready in %.1f s", time.perf_counter() - t0)


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(job_logger(snakemake.log[0]))
