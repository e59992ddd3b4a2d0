"""The accuracy table: Parquet, CSV and Markdown."""
import pandas as pd

from vivnes.io import atomic_path, markdown_table, write_parquet
from vivnes.logs import job_logger

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
table = pd.concat([pd.read_parquet(p) for p in [sm.input.regimes, *sm.input.curves]],
                  ignore_index=True)
write_parquet(table, sm.output.parquet)
with atomic_path(sm.output.csv) as tmp:
    table.to_csv(tmp, index=False, float_format="%.6g")
acc = sm.params.accuracy
cols = ["source", "m_r", "r_r", "zeta_theta", "U", "A_rk4", "A_rk4_fine", "A_dop853", "dA_rk4",
        "dA_rk4_fine", "mean_max_rk4", "mean_max_dop853", "dmax_rk4", "lyapunov", "integrator_dependent"]
text = ["# Integrator accuracy", "",
        f"Each point integrated three ways: RK4 at the run's step, RK4 at dtau = {acc['dt_fine']:g}, and "
        f"DOP853 (rtol {acc['rtol']:g}, atol {acc['atol']:g}).  `dA_*` and `dmax_*` are relative "
        "differences against DOP853 of A and of the mean eta maximum.  `integrator_dependent` is true "
        f"where an amplitude differs by more than {acc['rel_tol']:g} or the Lyapunov exponent is "
        "positive (chaotic): read no precision into those points; the bifurcation figures draw them "
        "hollow.", "",
        f"{int(table.integrator_dependent.sum())} of {len(table)} points depend on the integrator; "
        f"median dA_rk4 over the others: {table.dA_rk4[~table.integrator_dependent].median():.2e}.", "",
        markdown_table(table[cols]), ""]
with atomic_path(sm.output.md) as tmp:
    tmp.write_text("\n".join(text))
log.info("wrote %s", sm.output.md)
