"""Figs 7-8 data: one bifurcation curve (every U of the grid) with its locked baseline."""
import sys

from vivnes import settings
from vivnes.cases import run_with_baseline
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
design = {**P.fixed, **P.design}
log.info("sweep curve %s: %s", sm.output[0], describe(design=design, U=P.U, physics=P.physics, run=P.run))
U = settings.grid(P.U)
base = settings.parameters(P.physics, P.run, **design, U=float(U[0]))
cr = run_with_baseline([base.replace(U=float(u)) for u in U], thresholds=settings.thresholds(P.classifier),
                       **settings.simulate_options(P.run))
table = cr.table()
bad = table[table.blew_up]
for _, row in bad.iterrows():
    log.warning("blow-up at tau=%g: %s", row.tau_blowup,
                describe(m_r=row.m_r, r_r=row.r_r, zeta_theta=row.zeta_theta, U=row.U))
if len(bad) == len(table):
    log.error("every point of the curve blew up: %s", describe(design=design))
    sys.exit(1)
write_parquet(table, sm.output[0], metadata={"design": design, "U": P.U})
log.info("%d points, %d blown up", len(table), len(bad))
