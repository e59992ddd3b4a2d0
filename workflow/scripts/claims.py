"""results/claims.md: the paper's claims, the evidence from our runs, the verdicts."""
from vivnes.analysis.claims import claims_table
from vivnes.io import read_csv, read_metadata, read_parquet, write_csv
from vivnes.pipeline.jobrecord import job_logger
from vivnes.present.mdhtml import write_markdown
from vivnes.present.reports import claims_markdown
from vivnes.model.stepbound import override_note


def main(inputs, path_to_md, path_to_html, path_to_csv, *, lockin_A_LO_min, bounds, criteria, tau_permanent,
         chaos_from, lyapunov_min, share_level, chaos_case, dt, dt_override, dt_fine, log):
    table = claims_table([read_metadata(p) for p in inputs.regimes],
                         [read_parquet(p) for p in inputs.fig07],
                         [read_parquet(p) for p in inputs.fig08],
                         read_csv(inputs.optima), bounds, lockin_A_LO_min,
                         fig09={c: read_parquet(f, columns=["tau", "nes_share"])
                                for c, f in zip(criteria, inputs.fig09)},
                         tau_permanent=tau_permanent, share_level=share_level,
                         lyapunov=read_parquet(inputs.lyapunov), lyapunov_min=lyapunov_min,
                         chaos_case=chaos_case, chaos_from=chaos_from,
                         accuracy_optima=read_csv(inputs.accuracy_optima), dt_fine=dt_fine)
    write_csv(table, path_to_csv, float_format=None)
    note = override_note({"dt": dt, "dt_override": dt_override})
    write_markdown(claims_markdown(table, lockin_A_LO_min, note), path_to_md, path_to_html)
    log.info("\n%s", table[["claim", "verdict"]].to_string())


if __name__ == "__main__":
    main(snakemake.input, snakemake.output.md, snakemake.output.html, snakemake.output.csv,
         log=job_logger(snakemake.log[0], snakemake.params), **snakemake.params)
