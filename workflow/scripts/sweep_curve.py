"""Figs 7-8 data: one bifurcation curve (every U of the grid) with its locked baseline."""
from vivnes import settings
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
design = {**P.fixed, **P.design}
log.info("sweep curve %s: %s", sm.output[0], describe(design=design, U=P.U, physics=P.physics, run=P.run))
table = settings.sweep(P.physics, P.run, P.classifier, design, P.U, log=log, start=P.start)
write_parquet(table, sm.output[0], metadata={"design": design, "U": P.U})
log.info("%d points, %d blown up", len(table), int(table.blew_up.sum()))
