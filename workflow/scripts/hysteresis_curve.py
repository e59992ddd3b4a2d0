"""One continuation sweep of the optimum (nes) or of its locked baseline (lo)."""
import pandas as pd

from vivnes import settings
from vivnes.cases import baseline_key, continuation
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger
from vivnes.optimize import optimum_design

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
w = sm.wildcards
p = optimum_design(sm.input.optima, P.criterion, settings.parameters(P.physics, P.run), P.zeta_theta)
locked = w.system == "lo"
if locked:
    p = baseline_key(p)
log.info("continuation %s %s: %s", w.system, w.direction, describe(m_r=p.m_r, r_r=p.r_r, U=P.U))
U = settings.grid(P.U)
params, res, init = continuation(p, U, w.direction, locked=locked, **settings.simulate_options(P.run))
table = pd.DataFrame({"system": w.system, "direction": w.direction, "m_r": p.m_r, "r_r": p.r_r,
                      "zeta_theta": p.zeta_theta, "U": [q.U for q in params],
                      "Omega": [q.Omega for q in params], "A": res.A, "blew_up": res.blew_up})
table["eta_maxima"] = [res.peaks_of(i).tolist() for i in range(len(res))]
write_parquet(table, sm.output[0])
log.info("%d points, %d blown up", len(table), int(res.blew_up.sum()))
