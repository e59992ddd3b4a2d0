"""Figs 7-8: bifurcation diagrams, one curve per file."""

from vivnes.io import read_parquet
from vivnes.logs import job_logger
from vivnes.plotting import SYMBOLS, configured_bifurcation_figure, save_figure


def main(paths_to_curves, path_to_accuracy, path_to_pdf, path_to_png, *, plot, vary, fixed, log):
    curves = []
    for path in paths_to_curves:
        df = read_parquet(path)
        curves.append((f"{SYMBOLS[vary]} = {df[vary].iloc[0]:g}", df))
    held = ", ".join(f"{SYMBOLS[k]} = {v:g}" for k, v in fixed.items())
    fig = configured_bifurcation_figure(curves, paths_to_curves, read_parquet(path_to_accuracy),
                                        f"bifurcation diagram over {SYMBOLS[vary]} ({held})", plot)
    save_figure(fig, path_to_pdf, path_to_png)
    log.info("wrote %s", path_to_pdf)


if __name__ == "__main__":
    main(snakemake.input.curves, snakemake.input.accuracy[0], snakemake.output.pdf,
         snakemake.output.png, log=job_logger(snakemake.log[0]), **snakemake.params)
