# The reviewer's view: the paper-claims report and the integrator-accuracy table.

# the review.accuracy keys of vivnes.study.accuracy.compare (vivnes.config.settings.accuracy_options)
ACCURACY_COMPARE = ("dt_fine", "rtol", "atol", "rel_tol", "perturbed_starts", "perturbation")


rule accuracy_sample:
    """A sample of each curve's points of one bifurcation figure (spread over the curve's
    lock-in band, and a few over its whole grid), by RK4 at two steps and by the adaptive
    reference, in one batch."""
    input:
        curves=lambda w: curve_files(w.fig),
        code=code("accuracy_sample.py"),
        kernels=rules.compile_kernels.output.done,
        reference=rules.compile_reference.output.done,
    output:
        "results/data/accuracy/{fig}.parquet",
    log:
        "results/logs/accuracy_sample/{fig}.log",
    benchmark:
        "results/benchmarks/accuracy_sample/{fig}.tsv"
    wildcard_constraints:
        fig=alternatives([*SWEEP_FIGS, "fig10"]),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        accuracy={
            k: REVIEW["accuracy"][k] for k in (*ACCURACY_COMPARE, "points_per_curve", "points_in_lockin")
        },
        lockin_A_LO_min=REVIEW["lockin_A_LO_min"],
    script:
        "../scripts/accuracy_sample.py"


rule accuracy_regimes:
    """The regime examples, by RK4 at two steps and by the adaptive reference."""
    input:
        code=code("accuracy_regimes.py"),
        kernels=rules.compile_kernels.output.done,
        reference=rules.compile_reference.output.done,
    output:
        "results/data/accuracy/regimes.parquet",
    log:
        "results/logs/accuracy_regimes.log",
    benchmark:
        "results/benchmarks/accuracy_regimes/accuracy_regimes.tsv"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        accuracy={k: REVIEW["accuracy"][k] for k in ACCURACY_COMPARE},
        cases={k: config["regimes"][k] for k in REGIME_CASES},
    script:
        "../scripts/accuracy_regimes.py"


rule accuracy_optima:
    """Every PSO optimum at each flow point of its reading, with its locked baselines, by
    RK4 at two steps and by the adaptive reference."""
    input:
        optima=rules.pso_optima.output.csv,
        code=code("accuracy_optima.py"),
        kernels=rules.compile_kernels.output.done,
        reference=rules.compile_reference.output.done,
    output:
        "results/data/accuracy/optima.parquet",
    log:
        "results/logs/accuracy_optima.log",
    benchmark:
        "results/benchmarks/accuracy_optima/accuracy_optima.tsv"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        accuracy={k: REVIEW["accuracy"][k] for k in ACCURACY_COMPARE},
        zeta_theta=PSO["zeta_theta"],
        flows=PSO["flows"],
    script:
        "../scripts/accuracy_optima.py"


rule accuracy_table:
    """The accuracy table, and whether each optimum's band S holds under the reference."""
    input:
        regimes=rules.accuracy_regimes.output[0],
        curves=[f for fig in [*SWEEP_FIGS, "fig10"] for f in accuracy_files(fig)],
        optima=rules.accuracy_optima.output[0],
        code=code("accuracy_table.py"),
    output:
        parquet="results/tables/accuracy.parquet",
        csv=report("results/tables/accuracy.csv", category="Tables", caption="../report/accuracy.rst"),
        optima_csv="results/tables/accuracy_optima.csv",
        md="results/accuracy.md",
        html=report("results/report/accuracy.html", category="Reviews", caption="../report/accuracy.rst"),
    log:
        "results/logs/accuracy_table.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        accuracy=REVIEW["accuracy"],
        lockin_A_LO_min=REVIEW["lockin_A_LO_min"],
    script:
        "../scripts/accuracy_table.py"


rule claims:
    """The paper's claims with the evidence from our runs and a computed verdict."""
    input:
        regimes=expand(rules.regime_example.output[0], fig=REGIME_CASES),
        fig07=curve_files("fig07"),
        fig08=curve_files("fig08"),
        optima=rules.pso_optima.output.csv,
        fig09=rules.optimum_timeseries.output,
        lyapunov=rules.lyapunov_check.output[0],
        accuracy_optima=rules.accuracy_table.output.optima_csv,
        code=code("claims.py"),
    output:
        md="results/claims.md",
        html=report("results/report/claims.html", category="Reviews", caption="../report/claims.rst"),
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
        chaos_case=chaotic_cases(config, LYAP["cases"])[0],  # the config checks hold one
        dt=config["run"]["dt"],
        dt_override=config["run"].get("dt_override", False),
        dt_fine=REVIEW["accuracy"]["dt_fine"],
    script:
        "../scripts/claims.py"
