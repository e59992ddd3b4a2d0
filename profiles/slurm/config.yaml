# Run the pipeline on a SLURM cluster through snakemake-executor-plugin-slurm:
#   snakemake --profile profiles/slurm all
# Set your site's partition (and slurm_account, or pass --slurm-no-account) below, in
# default-resources: a --default-resources on the command line replaces that whole list
# (mem_mb, runtime and cpus_per_task too), so repeat them there if you use it.
# profiles/default (cores: 2, the greedy scheduler) applies too, as the workflow's profile.
executor: slurm
jobs: 50                  # at most this many jobs queued or running at once
latency-wait: 60          # seconds to wait for outputs on a shared file system
retries: 1
scheduler: greedy        # as profiles/default: no linear programme per scheduling pass
rerun-incomplete: true
default-resources:
  slurm_partition: "debug"
  mem_mb: 1000
  runtime: 20             # minutes
  cpus_per_task: 1
# per-rule overrides (each rule also declares its own threads, mem_mb and runtime).
# Set a rule's mem_mb from the max RSS its jobs reached (`python tools/job_seconds.py`,
# from results/benchmarks/<rule>/: MB as Snakemake writes them) on the full config,
# with headroom (about 1.5x); runtime likewise from its job-seconds.
set-resources:
  pso_landscape:
    mem_mb: 2000
    runtime: 30
  hysteresis_curve:
    runtime: 60
