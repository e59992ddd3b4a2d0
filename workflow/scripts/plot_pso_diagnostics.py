"""The PSO landscape check and the convergence plot."""
import pandas as pd

from vivnes.io import read_metadata
from vivnes.logs import job_logger
from vivnes.plotting import convergence_figure, landscape_figure, save_pdf

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
pl = sm.params.plot
lands = {read_metadata(p)["flow"]: pd.read_parquet(p) for p in sm.input.landscapes}
runs, panels = [], []
for path in sm.input.runs:
    meta = read_metadata(path)
    hist = pd.read_parquet(path)
    runs.append({"criterion": meta["criterion"], "flow": meta["flow"], "history": hist})
    g = lands[meta["flow"]]
    path_best = hist.groupby("iteration")[["best_m_r", "best_r_r"]].first()
    panels.append({"flow": meta["flow"], "criterion": meta["criterion"],
                   "grid": g.assign(cost=g[f"cost_{meta['criterion']}"])[["m_r", "r_r", "cost"]],
                   "path": path_best, "pso": (meta["best_m_r"], meta["best_r_r"])})
save_pdf(landscape_figure(panels, width_in=2 * pl["width_in"], fontsize=pl["fontsize"]),
         sm.output.landscape)
save_pdf(convergence_figure(runs, width_in=2 * pl["width_in"], fontsize=pl["fontsize"]),
         sm.output.convergence)
log.info("wrote %s and %s", sm.output.landscape, sm.output.convergence)
