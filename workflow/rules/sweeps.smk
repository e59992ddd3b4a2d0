# Figs 7-8: bifurcation diagrams; every curve is its own job.


rule sweep_curve:
    """One curve: every U of the grid, NES and locked baseline, in one batched call."""
    input:
        code=code("sweep_curve.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        "results/data/sweeps/{fig}/{vary}={value}.parquet",
    log:
        "results/logs/sweep_curve/{fig}/{vary}={value}.log",
    benchmark:
        "results/benchmarks/sweep_curve/{fig}/{vary}={value}.tsv"
    wildcard_constraints:
        fig=alternatives(SWEEP_FIGS),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        fixed=lambda w: config["sweeps"][w.fig]["fixed"],
        U=lambda w: config["sweeps"][w.fig]["U"],
        design=lambda w: {w.vary: curve_value(w)},
        start=lambda w: config["sweeps"][w.fig]["start"],
        classify=lambda w: config["sweeps"][w.fig]["classify"],
    script:
        "../scripts/sweep_curve.py"


rule plot_bifurcation:
    input:
        curves=lambda w: curve_files(w.fig),
        accuracy=lambda w: accuracy_files(w.fig),
        code=code("plot_bifurcation.py"),
    output:
        pdf="results/{fig}.pdf",
        png=report(
            "results/{fig}.png",
            category="Figures",
            caption="../report/bifurcation.rst",
            labels=lambda w: figure_labels(
                w.fig, f"bifurcation diagram over {config['sweeps'][w.fig]['vary']}"
            ),
        ),
    log:
        "results/logs/plot_bifurcation/{fig}.log",
    wildcard_constraints:
        fig=alternatives(SWEEP_FIGS),
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
        vary=lambda w: config["sweeps"][w.fig]["vary"],
        fixed=lambda w: config["sweeps"][w.fig]["fixed"],
        U_per_U_r=U_PER_U_R,
    script:
        "../scripts/plot_bifurcation.py"
