"""The lock-in frequency figure: f/f_n of eta and q against U_r, baseline and band optima."""
from vivnes.frequency_figure import frequency_figure
from vivnes.io import read_parquet
from vivnes.logs import job_logger
from vivnes.figstyle import save_figure


def main(paths_to_curves, path_to_pdf, path_to_png, *, plot, U_per_U_r, baseline_of, log):
    curves = []
    for path in paths_to_curves:
        d = read_parquet(path)
        curves.append((d.system.iloc[0], d))
    fig = frequency_figure(curves, baseline_of, U_per_U_r, width_in=plot["width_in"],
                           fontsize=plot["fontsize"])
    save_figure(fig, path_to_pdf, path_to_png)
    log.info("wrote %s", path_to_pdf)


if __name__ == "__main__":
    main(snakemake.input.curves, snakemake.output.pdf, snakemake.output.png,
         log=job_logger(snakemake.log[0]), **snakemake.params)
