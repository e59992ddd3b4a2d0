"""results/lyapunov.md: the kernel's Lyapunov exponent against the tangent-linear
estimate, finite-time exponents by window, and nearby starts of the chaotic example."""
import pandas as pd

from vivnes import settings
from vivnes.io import atomic_path
from vivnes.logs import describe, job_logger
from vivnes.lyapunov import chaotic_sample, review_markdown, review_table, windows

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
P = sm.params
L = P.lyapunov
log.info("settings %s", describe(**L))


def design(row):
    return settings.parameters(P.physics, P.run, m_r=float(row["m_r"]), r_r=float(row["r_r"]),
                               zeta_theta=float(row["zeta_theta"]), U=float(row["U"]))


cases = {name: (c["regime"], design(c)) for name, c in P.cases.items()}
maps = {name: pd.read_parquet(path) for name, path in zip(P.map_names, sm.input.maps)}
picked = chaotic_sample(maps, int(L["map_sample"]))
sample = {f"{r['map']}:{r['row']}": (r["regime"], design(r)) for _, r in picked.iterrows()}
log.info("%d chaotic map points sampled", len(sample))
W = windows(**L["windows"])
table = review_table(cases, sample, check_window=L["check_window"], windows=W,
                     ensemble=int(L["ensemble"]), ensemble_rel=float(L["ensemble_rel"]),
                     check_members=int(L["check_members"]),
                     dop853_windows=bool(L["dop853_windows"]), rtol=float(L["rtol"]),
                     atol=float(L["atol"]), log=log, **settings.simulate_options(P.run))
threshold = float(P.classifier["lyapunov_min"])
with atomic_path(sm.output.csv) as tmp:
    table.to_csv(tmp, index=False)
with atomic_path(sm.output.md) as tmp:
    tmp.write_text(review_markdown(table, threshold, float(L["rel_tol"])))
log.info("%d rows", len(table))
