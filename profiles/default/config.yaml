# the local run: 2 cores (snakemake uses this profile automatically)
cores: 2
# (no rerun-incomplete here: Snakemake applies this profile over --profile's, key by key, so
# a value here would overrule profiles/slurm's rerun-incomplete: true)
printshellcmds: false
# Snakemake's default (ilp) solves a linear programme in a CBC subprocess at every pass of
# its scheduling loop; on 2 cores that takes CPU from the jobs (docs/performance.md).  Every
# job takes one thread, so there is no packing to optimise: greedy, which starts ready jobs
# by priority, keeps both cores as busy.  (The passes came many times a second, likely from
# the job-rate limiter's timers, which a local run now removes: workflow/rules/scheduler.smk.)
scheduler: greedy
