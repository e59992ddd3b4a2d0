# the local run: 2 cores (snakemake uses this profile automatically)
cores: 2
rerun-incomplete: false
printshellcmds: false
