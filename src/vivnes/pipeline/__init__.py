"""The only code that knows Snakemake: what the running command asks for, each rule's code
inputs (the import closure of its script), the memo of the configuration checks, and the
library each job must import.  Light: the workflow's own process imports it on every run."""
