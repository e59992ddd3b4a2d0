# Figs 2-6: one example of each response regime.


rule regime_example:
    """Integrate the case (NES and locked baseline, full time series), search the scan
    grid of U for the named regime, and confirm it there with the reference integrator."""
    input:
        code=code("regime_example.py"),
        kernels=rules.compile_kernels.output.done,
        reference=rules.compile_reference.output.done,
    output:
        "results/data/regimes/{fig}.parquet",
    log:
        "results/logs/regime_example/{fig}.log",
    benchmark:
        "results/benchmarks/regime_example/{fig}.tsv"
    wildcard_constraints:
        fig=alternatives(REGIME_CASES),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        case=lambda w: config["regimes"][w.fig],
        scan_U=config["regimes"]["scan_U"],
        accuracy={k: REVIEW["accuracy"][k] for k in ("dt_fine", "rtol", "atol", "confirm_points")},
    script:
        "../scripts/regime_example.py"


rule plot_regime:
    input:
        data=rules.regime_example.output[0],
        code=code("plot_regime.py"),
    output:
        pdf="results/{fig}.pdf",
        png=report(
            "results/{fig}.png",
            category="Figures",
            caption="../report/regime.rst",
            labels=lambda w: figure_labels(w.fig, f"{config['regimes'][w.fig]['regime']} regime"),
        ),
    log:
        "results/logs/plot_regime/{fig}.log",
    wildcard_constraints:
        fig=alternatives(REGIME_CASES),
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
    script:
        "../scripts/plot_regime.py"


rule plot_phase:
    """Phase portraits of the regime examples with their Poincaré sections."""
    input:
        examples=expand(rules.regime_example.output[0], fig=REGIME_CASES),
        code=code("plot_phase.py"),
    output:
        pdf="results/fig_phase.pdf",
        png=report(
            "results/fig_phase.png",
            category="Figures",
            caption="../report/phase.rst",
            labels=figure_labels("fig_phase", "phase portraits and Poincare sections"),
        ),
    log:
        "results/logs/plot_phase.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
        figs=REGIME_CASES,
    script:
        "../scripts/plot_phase.py"
