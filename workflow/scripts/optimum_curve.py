"""Fig 10 data: one band optimum over the U grid, with its locked baseline."""
from vivnes import settings
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger
from vivnes.optimize import optimum_design

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
crit = sm.wildcards.criterion
opt = optimum_design(sm.input.optima, crit, settings.parameters(P.physics, P.run), P.zeta_theta)
design = {"m_r": opt.m_r, "r_r": opt.r_r, "zeta_theta": P.zeta_theta}
log.info("optimum curve %s: %s", crit, describe(design=design, U=P.U))
table = settings.sweep(P.physics, P.run, P.classifier, design, P.U, log=log, start=P.start)
table.insert(0, "criterion", crit)
write_parquet(table, sm.output[0], metadata={"criterion": crit, "design": design, "U": P.U})
log.info("%d points, %d blown up", len(table), int(table.blew_up.sum()))
