"""Every criterion's cost on a dense (m_r, r_r) grid."""
import time

import numpy as np

from vivnes import settings
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger
from vivnes.optimize import Objective, landscape

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
log.info("landscape %s: %s", sm.wildcards.flow, describe(grid=P.landscape, bounds=P.bounds, flow=P.flow))
flow = settings.flow(P.flow)
obj = Objective(settings.parameters(P.physics, P.run), P.zeta_theta, flow,
                settings.simulate_options(P.run))
m_r = np.linspace(*P.bounds["m_r"], P.landscape["n_m_r"])
r_r = np.linspace(*P.bounds["r_r"], P.landscape["n_r_r"])
t0 = time.perf_counter()
table = landscape(obj, m_r, r_r)
wall = time.perf_counter() - t0
write_parquet(table, sm.output[0], metadata={"flow": sm.wildcards.flow, **flow.describe(),
                                             "grid": P.landscape, "bounds": P.bounds})
log.info("%d designs, %d trajectories in %.1f s", len(table), obj.n_integrated, wall)
