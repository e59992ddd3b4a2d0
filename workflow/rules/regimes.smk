# Figs 2-6: one example of each response regime.

rule regime_example:
    """Integrate the case (NES and locked baseline, full time series) and search the
    scan grid of U for the named regime."""
    input:
        lib=LIB,
        kernels="results/logs/compile_kernels.done",
    output:
        "results/data/regimes/{fig}.parquet",
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        case=lambda w: config["regimes"][w.fig],
        scan_U=config["regimes"]["scan_U"],
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    log:
        "results/logs/regime_example/{fig}.log",
    script:
        "../scripts/regime_example.py"


rule plot_regime:
    input:
        "results/data/regimes/{fig}.parquet",
        lib=LIB_PLOT,
    output:
        report("results/{fig}.pdf", category="Figures", caption="../report/regime.rst"),
    wildcard_constraints:
        fig="fig0[2-6]",
    params:
        plot=config["plot"],
        case=lambda w: config["regimes"][w.fig],
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/plot_regime/{fig}.log",
    script:
        "../scripts/plot_regime.py"
