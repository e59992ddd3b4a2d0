"""Hysteresis: up and down continuation sweeps of the baseline and of the optimum."""
import pandas as pd

from vivnes.logs import job_logger
from vivnes.plotting import hysteresis_figure, save_pdf

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
curves = {}
for path in sm.input.curves:
    d = pd.read_parquet(path)
    curves[(d.system.iloc[0], d.direction.iloc[0])] = d
fig = hysteresis_figure(curves, P.hysteresis["band_tol"], width_in=P.plot["width_in"],
                        fontsize=P.plot["fontsize"])
save_pdf(fig, sm.output[0])
log.info("wrote %s", sm.output[0])
