"""One cylinder of the design chart: its lock-in band, every absorber row optimised over it at
every m_r, and every design evaluated (nominal and mistuned)."""

import time

from vivnes.config import settings
from vivnes.io import write_parquet
from vivnes.pipeline.jobrecord import job_logger
from vivnes.numerics.integrate import set_threads
from vivnes.study.design import chart_cells, design_cell
from vivnes.study.objective import Flow


def main(
    path_to_output,
    path_to_designs,
    *,
    physics,
    run,
    classifier,
    griffin,
    cylinders,
    m_star,
    zeta,
    zeta_theta,
    band,
    wide,
    swarm,
    bounds,
    lockin_A_LO_min,
    U_per_U_r,
    reference,
    paper_study,
    log,
):
    base = settings.parameters(physics, run)
    g = griffin
    cells = chart_cells(base, [m_star], [zeta], g["C_A"], g["fluids"], g["water_below_m_star"])
    cell = next(cells.itertuples(index=False))
    log.info(
        "design chart cell %s: m = %g kg/m, rho = %g kg/m^3 (%s)", cell.cell, cell.m, cell.rho, cell.fluid
    )
    t0 = time.perf_counter()
    table, designs, meta = design_cell(
        cell,
        base,
        settings.grid(cylinders["U_r"]),
        U_per_U_r,
        griffin["lockin_fraction"],
        cylinders["band_n"],
        cylinders["m_r"],
        cylinders["detune"],
        zeta_theta,
        {**swarm, **cylinders["swarm"]},
        bounds,
        cylinders["landscape_n"],
        Flow(**band),
        Flow(**wide),
        settings.thresholds(classifier),
        lockin_A_LO_min,
        settings.simulate_options(run),
        log=log,
        seeds=cylinders["seeds"],
        reference=reference,
        paper_study=paper_study,
    )
    write_parquet(table, path_to_output, metadata=meta)
    write_parquet(designs, path_to_designs, metadata=meta)
    log.info(
        "lock-in band U_r %.3g-%.3g (Omega %.3g-%.3g); %d rows, %d designs in %.1f s",
        meta["lockin_lo_U_r"],
        meta["lockin_hi_U_r"],
        meta["Omega_lo"],
        meta["Omega_hi"],
        len(table),
        len(designs),
        time.perf_counter() - t0,
    )


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(
        snakemake.output.table,
        snakemake.output.designs,
        log=job_logger(snakemake.log[0], snakemake.params),
        **snakemake.params,
    )
