# Named variants of the configuration (config `variants:`), each built by the same rules into
# results/variants/<name>/ as a Snakemake module with its own config, and the robustness table
# that lines up their claims.  Only the main workflow includes this file (a variant has no
# variants of its own).
VARIANTS = variant_configs(CONFIG_AS_WRITTEN)

ABSORBER_RUNS = runs_named("absorbers")  # main and absorbers.variants
DESIGN_RUNS = runs_named("cylinders")  # main and cylinders.variants

for _variant, _vconfig in VARIANTS.items():
    _vmodule = variant_module(_variant)

    module:
        name: _vmodule
        snakefile:
            "../Snakefile"
        config:
            _vconfig
        replace_prefix:
            {"results/": f"results/variants/{_variant}/"}

    use rule * from _vmodule as _vmodule*


rule robustness_table:
    """The claims and the band optima of the main run and of every variant, side by side."""
    input:
        claims=[rules.claims.output.csv, *(variant_rule(v, "claims").output.csv for v in VARIANTS)],
        optima=[
            rules.pso_optima.output.csv,
            *(variant_rule(v, "pso_optima").output.csv for v in VARIANTS),
        ],
        absorbers=[run_rule(v, "absorbers_table").output.verdicts for v in ABSORBER_RUNS],
        design=[run_rule(v, "design_table").output.claims for v in DESIGN_RUNS],
        code=code("robustness.py"),
    output:
        md="results/robustness.md",
        html=report("results/report/robustness.html", category="Reviews", caption="../report/robustness.rst"),
        csv=report("results/tables/robustness.csv", category="Tables", caption="../report/robustness.rst"),
    log:
        "results/logs/robustness.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        names=["main", *VARIANTS],
        absorber_runs=ABSORBER_RUNS,
        design_runs=DESIGN_RUNS,
        overrides=config.get("variants", {}),
    script:
        "../scripts/robustness.py"


rule robustness:
    """Every variant's claims and optima, and the robustness table (not part of `all`).
    Like `all`, it also requests the intermediates they are built from (every variant's)
    and the tables the robustness table reads, so that a missing one is rebuilt
    (Snakemake does not rebuild a missing input of an up-to-date output)."""
    input:
        rules.robustness_table.output,
        rules.robustness_table.input.claims,
        rules.robustness_table.input.optima,
        [variant_intermediates(v) for v in VARIANTS],
    localrule: True
