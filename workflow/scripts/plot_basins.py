"""Basins of attraction over (theta(0), theta'(0))."""
import pandas as pd

from vivnes.logs import job_logger
from vivnes.plotting import basins_figure, save_pdf

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
basins = [(case, pd.read_parquet(path)) for case, path in zip(P.basins["cases"], sm.input.basins)]
fig = basins_figure(basins, width_in=2 * P.plot["width_in"], fontsize=P.plot["fontsize"])
save_pdf(fig, sm.output[0])
log.info("wrote %s", sm.output[0])
