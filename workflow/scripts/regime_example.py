"""Figs 2-6 data: full time series of one regime example, and where its named regime occurs."""
import math

import numpy as np

from vivnes import settings
from vivnes.cases import example, run_with_baseline
from vivnes.integrate import set_threads
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger


def main(path_to_output, fig, *, physics, run, classifier, case, scan_U, log):
    case = dict(case)
    expected = case.pop("regime")
    log.info("regime example %s: %s", fig, describe(case=case, physics=physics, run=run))
    opts = settings.simulate_options(run)
    thr = settings.thresholds(classifier)
    p = settings.parameters(physics, run, **case)
    df, info = example(p, thr, **opts)
    for k in ("A", "A_LO", "S"):  # a blown-up example is data: NaN (which the plot formats), not None
        info[k] = math.nan if info[k] is None else info[k]
    if info["blew_up"]:
        log.warning("blow-up at tau=%s: %s", info["tau_blowup"], describe(case=case))
    U = settings.grid(scan_U)
    scan = run_with_baseline([p.replace(U=float(u)) for u in U], thresholds=thr, **opts)
    found = [float(u) for u, reg in zip(U, scan.regime) if reg == expected]
    names, counts = np.unique(scan.regime, return_counts=True)
    info.update(expected=expected, found_at=found, n_scan=len(U),
                scan_regimes={str(k): int(v) for k, v in zip(names, counts)},
                scan_U=[float(u) for u in U], scan_regime=[str(x) for x in scan.regime],
                scan_A_LO=[float(a) for a in scan.A_LO])
    write_parquet(df, path_to_output, metadata=info)
    log.info("regime %s (paper: %s); found at %d of %d scanned U", info["regime"], expected,
             len(found), len(U))


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(snakemake.output[0], snakemake.wildcards.fig, log=job_logger(snakemake.log[0]),
         **snakemake.params)
