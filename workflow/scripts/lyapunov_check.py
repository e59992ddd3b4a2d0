"""The Lyapunov review's numbers: the kernel's exponent against the tangent-linear
estimate, finite-time exponents by window, and nearby starts of the chaotic example
(results/lyapunov.md is written from them by lyapunov_md.py)."""

from vivnes.config import settings
from vivnes.numerics.integrate import set_threads
from vivnes.io import read_parquet, write_parquet
from vivnes.io.logs import describe
from vivnes.pipeline.jobrecord import job_logger
from vivnes.numerics.lyapunov import chaotic_sample, review_table


def main(paths_to_maps, path_to_table, *, physics, run, cases, lyapunov, map_names, log):
    L = lyapunov
    log.info("settings %s", describe(**L))

    def design(row):
        return settings.parameters(physics, run, m_r=float(row["m_r"]), r_r=float(row["r_r"]),
                                   zeta_theta=float(row["zeta_theta"]), U=float(row["U"]))

    checked = {name: (c["regime"], design(c)) for name, c in cases.items()}
    maps = {name: read_parquet(path) for name, path in zip(map_names, paths_to_maps)}
    picked = chaotic_sample(maps, int(L["map_sample"]))
    sample = {f"{r['map']}:{r['row']}": (r["regime"], design(r)) for _, r in picked.iterrows()}
    log.info("%d chaotic map points sampled", len(sample))
    table = review_table(checked, sample, check_window=L["check_window"],
                         windows=settings.lyapunov_windows(**L["windows"]),
                         ensemble=int(L["ensemble"]), ensemble_rel=float(L["ensemble_rel"]),
                         check_members=int(L["check_members"]),
                         dop853_windows=bool(L["dop853_windows"]), rtol=float(L["rtol"]),
                         atol=float(L["atol"]), log=log, **settings.simulate_options(run))
    write_parquet(table, path_to_table)
    log.info("%d rows", len(table))


if __name__ == "__main__":
    set_threads(snakemake.threads)
    main(snakemake.input.maps, snakemake.output[0],
         log=job_logger(snakemake.log[0], snakemake.params), **snakemake.params)
