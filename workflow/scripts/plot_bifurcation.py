"""Figs 7-8: bifurcation diagrams, one curve per file."""
import pandas as pd

from vivnes.logs import job_logger
from vivnes.plotting import bifurcation_figure, save_pdf

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
names = {"r_r": "$r_r$", "m_r": "$m_r$", "zeta_theta": r"$\zeta_\theta$"}
curves = []
for path in sm.input.curves:
    df = pd.read_parquet(path)
    curves.append((f"{names[P.vary]} = {df[P.vary].iloc[0]:g}", df))
fixed = ", ".join(f"{names[k]} = {v:g}" for k, v in P.fixed.items())
accuracy = [pd.read_parquet(p) for p in sm.input.accuracy]
fig = bifurcation_figure(curves, title=f"bifurcation diagram over {names[P.vary]} ({fixed})",
                         width_in=P.plot["width_in"], height_in=P.plot["bifurcation_height_in"],
                         fontsize=P.plot["fontsize"], marker_size=P.plot["marker_size"],
                         accuracy=accuracy)
save_pdf(fig, sm.output[0])
log.info("wrote %s", sm.output[0])
