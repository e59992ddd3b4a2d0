"""Figs 2-6: time responses of one regime example."""
import pandas as pd

from vivnes.io import read_metadata
from vivnes.logs import job_logger
from vivnes.plotting import regime_figure, save_pdf

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
src = sm.input[0]
ts = pd.read_parquet(src, columns=["tau", "eta", "theta_dot", "nes_share", "eta_LO"])
pl = sm.params.plot
fig = regime_figure(ts, read_metadata(src), width_in=pl["width_in"], height_in=pl["regime_height_in"],
                    fontsize=pl["fontsize"])
save_pdf(fig, sm.output[0])
log.info("wrote %s", sm.output[0])
