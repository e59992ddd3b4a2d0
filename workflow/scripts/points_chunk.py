"""One shard of a regime map or of a basin grid."""
from vivnes import settings
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger
from vivnes.maps import basin_shard, evaluate, map_shard
from vivnes.optimize import optimum_design

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
spec = P.points
base = settings.parameters(P.physics, P.run)
k = int(sm.wildcards.k)
if spec["kind"] == "map":  # only this shard's points are built (a map may hold millions)
    part = map_shard(spec["U"], spec["vary"], spec["values"], spec["fixed"], P.size, k)
    n_total = spec["U"]["n"] * spec["values"]["n"]
else:
    design = dict(spec["design"])
    if "optimum" in design:
        p = optimum_design(sm.input.optima, design["optimum"], base, spec["zeta_theta"])
        design = {"m_r": p.m_r, "r_r": p.r_r, "zeta_theta": p.zeta_theta, "U": p.U}
    part = basin_shard(spec["theta0_n"], spec["theta_dot0"], design, P.size, k)
    n_total = spec["theta0_n"] * spec["theta_dot0"]["n"]
log.info("shard %d: %d of %d points: %s", k, len(part), n_total, describe(points=spec, size=P.size))
table = evaluate(part, base, settings.thresholds(P.classifier), **settings.simulate_options(P.run))
for row in table[table.blew_up].itertuples():
    log.warning("blow-up: %s", describe(**{c: getattr(row, c) for c in part.columns}))
write_parquet(table, sm.output[0])
log.info("done: %d blown up", int(table.blew_up.sum()))
