"""Regime map over (U, r_r) or (U, m_r)."""
import pandas as pd

from vivnes.logs import job_logger
from vivnes.plotting import regime_map_figure, save_pdf

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
fig = regime_map_figure(pd.read_parquet(sm.input.data), P.spec["vary"], P.spec["fixed"],
                        P.lockin_A_LO_min, width_in=P.plot["width_in"],
                        height_in=P.plot["bifurcation_height_in"], fontsize=P.plot["fontsize"])
save_pdf(fig, sm.output[0])
log.info("wrote %s", sm.output[0])
