"""Compile every model of one integrator (RK4 or DOP853) into the absorber jobs' own numba
cache, emptied first, in this one process (vivnes.kernel_cache says why)."""
import time

from vivnes.kernel_cache import use_cache_dir

use_cache_dir(snakemake.params.cache, empty=True)  # before any kernel module is imported

from vivnes.integrate import set_threads  # noqa: E402
from vivnes.logs import job_logger  # noqa: E402
from vivnes.params import Parameters  # noqa: E402


def main(integrator, log):
    t0 = time.perf_counter()
    p = Parameters(tau_end=2.0, tau_permanent=1.0)
    ps = [p, p.replace(absorber="tmd", f=1.0, zeta_a=0.1), p.replace(absorber="cubic", zeta_a=0.1, kappa=1.0)]
    if integrator == "rk4":
        from vivnes.cases import run_with_baseline

        run_with_baseline(ps, record=True)
        run_with_baseline(ps)
        run_with_baseline(ps, lyapunov=False)
    else:
        from vivnes.dop853 import simulate_dop853

        simulate_dop853(ps)
        simulate_dop853(ps, locked=True)
    log.info("%s kernels of every absorber ready in %.1f s", integrator, time.perf_counter() - t0)


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(snakemake.params.integrator, job_logger(snakemake.log[0]))
