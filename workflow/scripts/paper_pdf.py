"""results/paper/article.pdf: the article, by latexmk in a temporary directory."""
import tempfile

from vivnes.article import build_pdf
from vivnes.logs import job_logger


def main(main_tex, pdf, latex_log, *, search, log):
    with tempfile.TemporaryDirectory(prefix="vivnes-paper-") as work:
        build_pdf(main_tex, pdf, latex_log, search, work)
    log.info("built %s (LaTeX log %s)", pdf, latex_log)


if __name__ == "__main__":
    main(snakemake.params.main, snakemake.output.pdf, snakemake.output.log, search=snakemake.params.search,
         log=job_logger(snakemake.log[0]))
