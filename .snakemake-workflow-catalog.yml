# How the Snakemake workflow catalog shows vivnes' standardized usage (snakedeploy deploy-workflow).
usage:
  mandatory-flags:
    desc: >-
      None beyond the core count: `snakemake -j2 all` rebuilds every figure and table of the paper
      from config/config.yaml. The library the workflow runs is its own checkout's src/ (the
      module's, when the workflow is used as a module); install its pinned environment first
      (pip install -r environment-pip.txt in the checkout). The environment is pinned through pip,
      not conda.
    flags: -j2
  software-stack-deployment:
    conda: false
    apptainer: false
    apptainer+conda: false
  report: true
