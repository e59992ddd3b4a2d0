"""Fig 10: bifurcation diagrams of the three band optima against the locked baseline."""
import pandas as pd

from vivnes.logs import job_logger
from vivnes.plotting import bifurcation_figure, save_pdf

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
curves = []
for path in sm.input.curves:
    df = pd.read_parquet(path)
    r = df.iloc[0]
    curves.append((f"{r.criterion}: $m_r$={r.m_r:.3g}, $r_r$={r.r_r:.3g}", df))
pl = sm.params.plot
fig = bifurcation_figure(curves, title=rf"PSO optima (band), $\zeta_\theta$ = {curves[0][1].zeta_theta.iloc[0]:g}",
                         width_in=pl["width_in"], height_in=pl["bifurcation_height_in"],
                         fontsize=pl["fontsize"], marker_size=pl["marker_size"],
                         accuracy=[pd.read_parquet(p) for p in sm.input.accuracy])
save_pdf(fig, sm.output[0])
log.info("wrote %s", sm.output[0])
