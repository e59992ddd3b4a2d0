"""Fig 10: bifurcation diagrams of the three band optima against the locked baseline."""

from vivnes.io import read_parquet
from vivnes.logs import job_logger
from vivnes.plotting import configured_bifurcation_figure, save_figure


def main(paths_to_curves, path_to_accuracy, path_to_pdf, path_to_png, *, plot, pso, log):
    curves = []
    for path in paths_to_curves:
        df = read_parquet(path)
        r = df.iloc[0]
        curves.append((f"{r.criterion}: $m_r$={r.m_r:.3g}, $r_r$={r.r_r:.3g}", df))
    fig = configured_bifurcation_figure(curves, paths_to_curves, read_parquet(path_to_accuracy),
                                        rf"PSO optima (band), $\zeta_\theta$ = {pso['zeta_theta']:g}", plot)
    save_figure(fig, path_to_pdf, path_to_png)
    log.info("wrote %s", path_to_pdf)


if __name__ == "__main__":
    main(snakemake.input.curves, snakemake.input.accuracy[0], snakemake.output.pdf,
         snakemake.output.png, log=job_logger(snakemake.log[0]), **snakemake.params)
