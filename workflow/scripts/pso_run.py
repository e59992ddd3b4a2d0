"""One PSO run: every particle of every iteration, and the optimum in the metadata."""
import time

from vivnes import settings
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger
from vivnes.optimize import Objective, run_pso

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
crit = sm.wildcards.criterion
log.info("PSO %s / %s: %s", sm.wildcards.flow, crit, describe(swarm=P.swarm, flow=P.flow,
                                                              zeta_theta=P.zeta_theta))
flow = settings.flow(P.flow)
obj = Objective(settings.parameters(P.physics, P.run), P.zeta_theta, flow,
                settings.simulate_options(P.run))
n_iter = P.swarm["iterations"]
t0 = time.perf_counter()
res = run_pso(obj, crit, **P.swarm,
              progress=lambda i, best: log.info("iteration %d/%d: best cost %.6g", i, n_iter, best))
wall = time.perf_counter() - t0
meta = {"criterion": crit, "flow": sm.wildcards.flow, **flow.describe(), "best_m_r": res.best_m_r,
        "best_r_r": res.best_r_r, "best_cost": res.best_cost, "swarm": P.swarm,
        "zeta_theta": P.zeta_theta}
write_parquet(res.history, sm.output[0], metadata=meta)
log.info("optimum m_r=%.5g r_r=%.5g cost=%.6g; %d trajectories in %.1f s", res.best_m_r,
         res.best_r_r, res.best_cost, obj.n_integrated, wall)
