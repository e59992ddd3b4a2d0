"""Figs 2-6 data: full time series of one regime example, and where its named regime occurs."""
import math

import numpy as np

from vivnes import settings
from vivnes.cases import example, run_with_baseline
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
case = dict(P.case)
expected = case.pop("regime")
log.info("regime example %s: %s", sm.wildcards.fig, describe(case=case, physics=P.physics, run=P.run))
opts = settings.simulate_options(P.run)
thr = settings.thresholds(P.classifier)
p = settings.parameters(P.physics, P.run, **case)
df, info = example(p, thr, **opts)
for k in ("A", "A_LO", "S"):  # a blown-up example is data: NaN (which the plot formats), not None
    info[k] = math.nan if info[k] is None else info[k]
if info["blew_up"]:
    log.warning("blow-up at tau=%s: %s", info["tau_blowup"], describe(case=case))
scan_U = settings.grid(P.scan_U)
scan = run_with_baseline([p.replace(U=float(u)) for u in scan_U], thresholds=thr, **opts)
found = [float(u) for u, reg in zip(scan_U, scan.regime) if reg == expected]
names, counts = np.unique(scan.regime, return_counts=True)
info.update(expected=expected, found_at=found, n_scan=len(scan_U),
            scan_regimes={str(k): int(v) for k, v in zip(names, counts)},
            scan_U=[float(u) for u in scan_U], scan_regime=[str(x) for x in scan.regime],
            scan_A_LO=[float(a) for a in scan.A_LO])
write_parquet(df, sm.output[0], metadata=info)
log.info("regime %s (paper: %s); found at %d of %d scanned U", info["regime"], expected,
         len(found), len(scan_U))
