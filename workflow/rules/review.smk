# The reviewer's view: the paper-claims report and the integrator-accuracy table.
REVIEW = config["review"]
ACC = REVIEW["accuracy"]


rule accuracy_curve:
    """A sample of one curve's points, by RK4 at two steps and by DOP853."""
    input:
        curve="results/data/sweeps/{fig}/{curve}.parquet",
        lib=LIB,
    output:
        "results/data/accuracy/{fig}/{curve}.parquet",
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        accuracy=ACC,
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    log:
        "results/logs/accuracy_curve/{fig}/{curve}.log",
    script:
        "../scripts/accuracy_points.py"


rule accuracy_regimes:
    """The regime examples, by RK4 at two steps and by DOP853."""
    input:
        lib=LIB,
    output:
        "results/data/accuracy/regimes.parquet",
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        accuracy=ACC,
        cases={k: v for k, v in config["regimes"].items() if k.startswith("fig")},
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    log:
        "results/logs/accuracy_regimes.log",
    script:
        "../scripts/accuracy_points.py"


rule accuracy_table:
    input:
        regimes="results/data/accuracy/regimes.parquet",
        curves=[f for fig in [*config["sweeps"], "fig10"] for f in accuracy_files(fig)],
        lib=LIB,
    output:
        parquet="results/tables/accuracy.parquet",
        csv=report("results/tables/accuracy.csv", category="Tables",
                   caption="../report/accuracy.rst"),
        md="results/accuracy.md",
    params:
        accuracy=ACC,
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/accuracy_table.log",
    script:
        "../scripts/accuracy_table.py"


rule claims:
    """The paper's claims with the evidence from our runs and a computed verdict."""
    input:
        regimes=expand("results/data/regimes/{fig}.parquet", fig=REGIME_CASES),
        fig07=curve_files("fig07"),
        fig08=curve_files("fig08"),
        optima="results/tables/pso_optima.csv",
        lib=LIB,
    output:
        md="results/claims.md",
        csv=report("results/tables/claims.csv", category="Tables", caption="../report/claims.rst"),
    params:
        lockin_A_LO_min=REVIEW["lockin_A_LO_min"],
        bounds=config["pso"]["bounds"],
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/claims.log",
    script:
        "../scripts/claims.py"
