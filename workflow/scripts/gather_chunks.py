"""Gather shards, in order, into one table."""
import pandas as pd

from vivnes.io import write_parquet
from vivnes.logs import job_logger

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = job_logger(sm.log[0])
table = pd.concat([pd.read_parquet(p) for p in sm.input], ignore_index=True)
write_parquet(table, sm.output[0])
log.info("%d shards, %d points", len(sm.input), len(table))
