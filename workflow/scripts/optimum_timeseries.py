"""Fig 9 data: one band optimum at Omega = 1, full time series with its baseline."""
from vivnes import settings
from vivnes.cases import example
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger
from vivnes.optimize import optimum_design

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
crit = sm.wildcards.criterion
p = optimum_design(sm.input.optima, crit, settings.parameters(P.physics, P.run), P.zeta_theta)
log.info("optimum %s: %s", crit, describe(m_r=p.m_r, r_r=p.r_r, zeta_theta=p.zeta_theta, U=p.U))
df, info = example(p, settings.thresholds(P.classifier), **settings.simulate_options(P.run))
info.update(criterion=crit, expected="SMR")
write_parquet(df, sm.output[0], metadata=info)
log.info("regime %s, A=%s, S=%s", info["regime"], info["A"], info["S"])
