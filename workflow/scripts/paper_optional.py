"""The article's optional parts as LaTeX, each generated from its CSV when its ``paper.*`` key
is true, else a sentence saying it was not built and how to build it: the robustness table
(``paper.robustness``, results/tables/robustness.csv) and the design chart
(``paper.design_chart``, results/tables/design_chart_claims.csv and its figure)."""
from vivnes.io import read_csv, write_text
from vivnes.pipeline.jobrecord import job_logger
from vivnes.present.article import design_chart_tex, robustness_tex

ROBUSTNESS = ("The claims' verdicts under each variant of the assumptions (generated from "
              r"\texttt{results/tables/robustness.csv}; \texttt{snakemake -j2 robustness}).")
NO_ROBUSTNESS = (r"The robustness table is not part of this build (\texttt{paper.robustness: false}); "
                 r"with \texttt{paper.robustness: true}, \texttt{snakemake -j2 paper} runs the variants "
                 r"(as \texttt{snakemake -j2 robustness}) and the article includes it.")
NO_DESIGN_CHART = (r"The design chart is not part of this build (\texttt{paper.design\_chart: false}); "
                   r"with \texttt{paper.design\_chart: true}, \texttt{snakemake -j2 paper} builds it (as "
                   r"\texttt{snakemake -j2 cylinders}) and the article includes its figure and verdicts.")

#: part (the ``paper.*`` key, the rule's input, output and param) -> (its LaTeX from its CSV,
#: the sentence when it is not built)
PARTS = {
    "robustness": (lambda t: robustness_tex(t, ROBUSTNESS), NO_ROBUSTNESS),
    "design_chart": (design_chart_tex, NO_DESIGN_CHART),
}


def main(inputs, output, log, **built):
    for part, on in built.items():
        tex, absent = PARTS[part]
        write_text(tex(read_csv(inputs[part][0])) if on else absent + "\n", output[part])
        log.info("wrote %s", output[part])


if __name__ == "__main__":
    log = job_logger(snakemake.log[0], snakemake.params)
    main(snakemake.input, snakemake.output, log, **snakemake.params)
