"""The optima table (CSV and Markdown): one row per criterion and flow reading."""
import pandas as pd

from vivnes import settings
from vivnes.io import atomic_path, markdown_table, read_metadata
from vivnes.logs import job_logger
from vivnes.optimize import optima_table

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
base = settings.parameters(P.physics, P.run)
flows = {name: settings.flow(spec) for name, spec in P.flows.items()}
runs = [read_metadata(path) for path in sm.input.runs]
landscapes = {read_metadata(path)["flow"]: pd.read_parquet(path) for path in sm.input.landscapes}
table, check = optima_table(runs, landscapes, base, P.zeta_theta, flows,
                            settings.thresholds(P.classifier), settings.simulate_options(P.run))
with atomic_path(sm.output.csv) as tmp:
    table.to_csv(tmp, index=False, float_format="%.6g")
md = ["# PSO optima", "", "One row per criterion and flow reading; `A`, `A_LO`, `S`, `nes_share` "
      "are band means for `band` (a fresh evaluation of the optimum), `regime` and `U` at Omega = 1.",
      "", markdown_table(table), "",
      "## Did the swarm find the optimum?", "",
      "PSO's best cost beside the best cost on the dense grid (same cost function); "
      "`dm_r`, `dr_r` are the grid spacings.", "", markdown_table(check), ""]
with atomic_path(sm.output.md) as tmp:
    tmp.write_text("\n".join(md))
log.info("\n%s", table.to_string())
log.info("\n%s", check.to_string())
