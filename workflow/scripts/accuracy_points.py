"""Accuracy data: sampled sweep points (or the regime examples) three ways."""
import pandas as pd

from vivnes import settings
from vivnes.accuracy import compare, sample_indices
from vivnes.io import write_parquet
from vivnes.logs import describe, job_logger

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
acc = P.accuracy
if "curve" in sm.input.keys():
    curve = pd.read_parquet(sm.input.curve)
    rows = curve.iloc[sample_indices(len(curve), acc["points_per_curve"])]
    designs = [dict(m_r=r.m_r, r_r=r.r_r, zeta_theta=r.zeta_theta, U=r.U) for r in rows.itertuples()]
    labels = [sm.input.curve] * len(designs)
else:
    cases = {k: {f: v for f, v in c.items() if f != "regime"} for k, c in P.cases.items()}
    designs, labels = list(cases.values()), list(cases)
log.info("accuracy of %d points: %s", len(designs), describe(designs=designs, accuracy=acc))
params = [settings.parameters(P.physics, P.run, **d) for d in designs]
table = compare(params, dt_fine=acc["dt_fine"], rtol=acc["rtol"], atol=acc["atol"],
                rel_tol=acc["rel_tol"], lyapunov_min=P.classifier["lyapunov_min"],
                **settings.simulate_options(P.run))
table.insert(0, "source", labels)
write_parquet(table, sm.output[0], metadata={"accuracy": acc})
log.info("%d of %d points depend on the integrator", int(table.integrator_dependent.sum()), len(table))
