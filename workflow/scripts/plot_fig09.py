"""Fig 9: time responses of the three band optima at Omega = 1."""
import pandas as pd

from vivnes.io import read_metadata
from vivnes.logs import job_logger
from vivnes.plotting import optima_figure, save_pdf

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
series = []
for path in sm.input.series:
    info = read_metadata(path)
    ts = pd.read_parquet(path, columns=["tau", "eta", "theta_dot", "nes_share", "eta_LO"])
    series.append((f"optimum of {info['criterion']} (band)", ts, info))
pl = sm.params.plot
fig = optima_figure(series, width_in=2 * pl["width_in"], height_in=pl["regime_height_in"],
                    fontsize=pl["fontsize"])
save_pdf(fig, sm.output[0])
log.info("wrote %s", sm.output[0])
