# The reviewer's view: the paper-claims report and the integrator-accuracy table.


rule accuracy_curve:
    """A sample of one curve's points, by RK4 at two steps and by the adaptive reference."""
    input:
        curve="results/data/sweeps/{fig}/{curve}.parquet",
        code=code("accuracy_curve.py"),
        kernels=rules.compile_reference.output.done,
    output:
        "results/data/accuracy/{fig}/{curve}.parquet",
    log:
        "results/logs/accuracy_curve/{fig}/{curve}.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        accuracy=REVIEW["accuracy"],
    script:
        "../scripts/accuracy_curve.py"


rule accuracy_regimes:
    """The regime examples, by RK4 at two steps and by the adaptive reference."""
    input:
        code=code("accuracy_regimes.py"),
        kernels=rules.compile_reference.output.done,
    output:
        "results/data/accuracy/regimes.parquet",
    log:
        "results/logs/accuracy_regimes.log",
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        accuracy=REVIEW["accuracy"],
        cases={k: config["regimes"][k] for k in REGIME_CASES},
    script:
        "../scripts/accuracy_regimes.py"


rule accuracy_table:
    input:
        regimes=rules.accuracy_regimes.output[0],
        curves=[f for fig in [*SWEEP_FIGS, "fig10"] for f in accuracy_files(fig)],
        code=code("accuracy_table.py"),
    output:
        parquet="results/tables/accuracy.parquet",
        csv=report("results/tables/accuracy.csv", category="Tables", caption="../report/accuracy.rst"),
        md="results/accuracy.md",
    log:
        "results/logs/accuracy_table.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        accuracy=REVIEW["accuracy"],
    script:
        "../scripts/accuracy_table.py"


rule claims:
    """The paper's claims with the evidence from our runs and a computed verdict."""
    input:
        regimes=expand(rules.regime_example.output[0], fig=REGIME_CASES),
        fig07=curve_files("fig07"),
        fig08=curve_files("fig08"),
        optima=rules.pso_optima.output.csv,
        fig09=expand(rules.optimum_timeseries.output[0], criterion=PSO["criteria"]),
        lyapunov=rules.lyapunov_check.output.csv,
        code=code("claims.py"),
    output:
        md="results/claims.md",
        csv=report("results/tables/claims.csv", category="Tables", caption="../report/claims.rst"),
    log:
        "results/logs/claims.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        lockin_A_LO_min=REVIEW["lockin_A_LO_min"],
        bounds=PSO["bounds"],
        criteria=PSO["criteria"],
        tau_permanent=config["run"]["tau_permanent"],
        chaos_from=config["run"]["tau_end"],
        lyapunov_min=config["classifier"]["lyapunov_min"],
        share_level=REVIEW["share_level"],
        chaos_case=next(k for k in LYAP["cases"] if config["regimes"][k]["regime"] == "chaotic"),
    script:
        "../scripts/claims.py"
