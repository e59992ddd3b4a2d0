"""One continuation sweep of the optimum (nes) or of its locked baseline (lo)."""
import pandas as pd

from vivnes import settings
from vivnes.cases import baseline_key, continuation
from vivnes.integrate import set_threads
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger
from vivnes.optimize import optimum_design


def main(path_to_optima, path_to_output, system, direction, *, physics, run, criterion, zeta_theta,
         U, log):
    p = optimum_design(path_to_optima, criterion, settings.parameters(physics, run), zeta_theta)
    locked = system == "lo"
    if locked:
        p = baseline_key(p)
    log.info("continuation %s %s: %s", system, direction, describe(m_r=p.m_r, r_r=p.r_r, U=U))
    params, res, _ = continuation(p, settings.grid(U), direction, locked=locked,
                                  **settings.simulate_options(run))
    table = pd.DataFrame({"system": system, "direction": direction, "m_r": p.m_r, "r_r": p.r_r,
                          "zeta_theta": p.zeta_theta, "U": [q.U for q in params],
                          "Omega": [q.Omega for q in params], "A": res.A, "blew_up": res.blew_up})
    table["eta_maxima"] = [res.peaks_of(i).tolist() for i in range(len(res))]
    write_parquet(table, path_to_output)
    log.info("%d points, %d blown up", len(table), int(res.blew_up.sum()))


if __name__ == "__main__":
    set_threads(snakemake.threads)
    w = snakemake.wildcards
    main(snakemake.input.optima, snakemake.output[0], w.system, w.direction,
         log=job_logger(snakemake.log[0]), **snakemake.params)
