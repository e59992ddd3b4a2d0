# How a local run is scheduled (the main workflow's onstart calls this; docs/performance.md,
# "2026-12-22, evening").
from snakemake.logging import logger


def without_rate_limiter():
    """A local run is scheduled without Snakemake's job-rate limiter.  Snakemake 9's command
    line always sets one (100 jobs a second, or a --max-jobs-per-timespan given, which a
    local run thus ignores).  With it, each pass of the scheduling loop that finds a ready
    job arms a one-second timer that runs the loop again, and each finished job starts one
    more such chain: while jobs wait for a core, after n jobs the loop runs up to n times a
    second, each pass stat-ing the inputs of every ready job.  Snakemake's own API has no
    limiter by default; a local run has nothing to limit.  A cluster run keeps it, and its
    timers (it spaces the submissions); so does a run with --no-hooks."""
    scheduler = getattr(workflow, "scheduler", None)
    if workflow.local_exec and getattr(scheduler, "job_rate_limiter", None) is not None:
        scheduler.job_rate_limiter = None
        logger.debug("vivnes: a local run, scheduled without Snakemake's job-rate limiter")
