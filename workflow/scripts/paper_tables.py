"""The article's tables as LaTeX, generated from their CSV files: the claims, the absorber
study's verdicts, and the robustness table (or a sentence saying it was not built)."""
import pandas as pd

from vivnes.present.article import claims_tex, robustness_tex, verdicts_tex
from vivnes.io import write_text
from vivnes.io.logs import job_logger

CLAIMS = ("The original's claims, judged from this run (generated from "
          r"\texttt{results/tables/claims.csv}; \texttt{snakemake results/claims.md}).")
ABSORBERS = ("The absorber study's verdicts (generated from "
             r"\texttt{results/tables/absorbers\_verdicts.csv}; \texttt{snakemake -j2 absorbers}).")
ROBUSTNESS = ("The claims' verdicts under each variant of the assumptions (generated from "
              r"\texttt{results/tables/robustness.csv}; \texttt{snakemake -j2 robustness}).")
NO_ROBUSTNESS = (r"The robustness table is not part of this build (\texttt{paper.robustness: false}); "
                 r"with \texttt{paper.robustness: true} the article includes it, after "
                 r"\texttt{snakemake -j2 robustness} has run the variants.")


def main(inputs, output, log):
    if "claims" in inputs.keys():
        write_text(claims_tex(pd.read_csv(inputs.claims), CLAIMS), output.claims)
    if "absorber_verdicts" in inputs.keys():
        write_text(verdicts_tex(pd.read_csv(inputs.absorber_verdicts), ABSORBERS, "tab:absorbers"),
                   output.absorbers)
    if "robustness" in output.keys():
        text = (robustness_tex(pd.read_csv(inputs.robustness[0]), ROBUSTNESS)
                if getattr(inputs, "robustness", None) else NO_ROBUSTNESS + "\n")
        write_text(text, output.robustness)
    log.info("wrote %s", ", ".join(output))


if __name__ == "__main__":
    main(snakemake.input, snakemake.output, job_logger(snakemake.log[0]))
