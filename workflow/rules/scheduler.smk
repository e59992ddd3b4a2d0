# How a local run is scheduled (the main workflow's onstart calls this; docs/performance.md).
from snakemake.logging import logger

from vivnes.pipeline.snakemake_internals import drop_job_rate_limiter


def without_rate_limiter():
    """A local run is scheduled without Snakemake's job-rate limiter, whose re-arming timers
    pile up with the finished jobs (vivnes.pipeline.snakemake_internals.drop_job_rate_limiter)."""
    if drop_job_rate_limiter(workflow):
        logger.debug("vivnes: a local run, scheduled without Snakemake's job-rate limiter")
