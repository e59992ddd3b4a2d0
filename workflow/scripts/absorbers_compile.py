"""Compile the translational absorbers' kernels (RK4 or DOP853) the absorber jobs use.

The paper's compile jobs ran first (and refreshed the cache); these kernels are entry points
of their own (docs/model.md §17.5), so the paper's runs never pay for them."""
import time

from vivnes.integrate import set_threads
from vivnes.kernels import compile_healing
from vivnes.logs import job_logger
from vivnes.params import Parameters


def main(integrator, log):
    t0 = time.perf_counter()
    ps = [Parameters(tau_end=2.0, tau_permanent=1.0, absorber="tmd", f=1.0, zeta_a=0.1),
          Parameters(tau_end=2.0, tau_permanent=1.0, absorber="cubic", zeta_a=0.1, kappa=1.0)]
    if integrator == "rk4":
        from vivnes.cases import run_with_baseline

        def compile_all():
            run_with_baseline(ps)
            run_with_baseline(ps, lyapunov=False)
    else:
        from vivnes.dop853 import simulate_dop853

        def compile_all():
            simulate_dop853(ps)

    compile_healing(compile_all, log)
    log.info("translational %s kernels ready in %.1f s", integrator, time.perf_counter() - t0)


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(snakemake.params.integrator, job_logger(snakemake.log[0]))
