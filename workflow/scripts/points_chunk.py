"""One shard of a regime map or of a basin grid."""
import numpy as np

from vivnes import settings
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger
from vivnes.maps import basin_points, evaluate, map_points, shard
from vivnes.optimize import optimum_design

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
spec = P.points
base = settings.parameters(P.physics, P.run)
if spec["kind"] == "map":
    points = map_points(settings.grid(spec["U"]), spec["vary"], settings.grid(spec["values"]), spec["fixed"])
else:
    design = dict(spec["design"])
    if "optimum" in design:
        p = optimum_design(sm.input.optima, design["optimum"], base, spec["zeta_theta"])
        design = {"m_r": p.m_r, "r_r": p.r_r, "zeta_theta": p.zeta_theta, "U": p.U}
    theta0 = np.arange(spec["theta0_n"]) * (2 * np.pi / spec["theta0_n"])
    points = basin_points(theta0, settings.grid(spec["theta_dot0"]), design)
k = int(sm.wildcards.k)
part = shard(points, P.size, k)
log.info("shard %d: %d of %d points: %s", k, len(part), len(points), describe(points=spec, size=P.size))
table = evaluate(part, base, settings.thresholds(P.classifier), **settings.simulate_options(P.run))
for row in table[table.blew_up].itertuples():
    log.warning("blow-up: %s", describe(**{c: getattr(row, c) for c in points.columns}))
write_parquet(table, sm.output[0])
log.info("done: %d blown up", int(table.blew_up.sum()))
