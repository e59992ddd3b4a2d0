"""The configuration: the raw file before Snakemake reads it (bytes, YAML nodes), one
canonical form of it, every check a configuration passes before any job runs, the memory and
job-size model, how point sets are cut into shards, and the library objects built from its
sections.  Light (no numba, no scipy): the workflow's own process imports it."""
