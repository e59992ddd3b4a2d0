"""The design chart's table (CSV), its designs and winners (without and with the stroke limit),
its verdicts in the claims' form (CSV) and the verdict page (Markdown, HTML)."""

import pandas as pd

from vivnes.analysis.design_chart import (
    chart_winners,
    claims_like,
    limited,
    reproduction_verdict,
    verdicts,
    with_reproduction,
)
from vivnes.io import read_parquet, write_csv
from vivnes.model.absorbers import DESIGN_FIELDS
from vivnes.pipeline.jobrecord import job_logger
from vivnes.present.design_chart import chart_table, design_chart_markdown
from vivnes.present.mdhtml import write_markdown


def main(
    paths_to_cells,
    paths_to_designs,
    path_to_study,
    path_to_csv,
    path_to_winners,
    path_to_designs,
    path_to_claims,
    path_to_md,
    path_to_html,
    *,
    settings,
    log,
):
    table = chart_table([read_parquet(p) for p in paths_to_cells])
    # the paper's cell's rows optimised for the paper's band, against the absorber study's rows
    study = read_parquet(path_to_study) if path_to_study else None
    table, rep = with_reproduction(table, study, DESIGN_FIELDS)
    write_csv(table, path_to_csv)
    designs = chart_table([read_parquet(p) for p in paths_to_designs])
    write_csv(designs, path_to_designs)
    limit = settings["stroke_limit_D"]
    w = chart_winners(table, limit)
    write_csv(w, path_to_winners)
    rows = pd.concat(
        [verdicts(w), verdicts(limited(w), limit), reproduction_verdict(rep)], ignore_index=True
    )
    write_csv(claims_like(rows), path_to_claims)
    write_markdown(design_chart_markdown(table, w, rows, settings), path_to_md, path_to_html)
    log.info(
        "wrote %s (%d rows), %s (%d designs), %s and %s",
        path_to_csv,
        len(table),
        path_to_designs,
        len(designs),
        path_to_claims,
        path_to_md,
    )


if __name__ == "__main__":
    main(
        snakemake.input.cells,
        snakemake.input.designs,
        snakemake.input.study or None,  # none without a paper's cell
        snakemake.output.csv,
        snakemake.output.winners,
        snakemake.output.designs,
        snakemake.output.claims,
        snakemake.output.md,
        snakemake.output.html,
        log=job_logger(snakemake.log[0], snakemake.params),
        **snakemake.params,
    )
