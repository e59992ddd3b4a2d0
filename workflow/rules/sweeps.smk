# Figs 7-8: bifurcation diagrams; every curve is its own job.

rule sweep_curve:
    """One curve: every U of the grid, NES and locked baseline, in one batched call."""
    input:
        lib=LIB,
        kernels="results/logs/compile_kernels.done",
    output:
        "results/data/sweeps/{fig}/{vary}={value}.parquet",
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        fixed=lambda w: config["sweeps"][w.fig]["fixed"],
        U=lambda w: config["sweeps"][w.fig]["U"],
        design=lambda w: {w.vary: curve_value(w)},
        start=lambda w: config["sweeps"][w.fig]["start"],
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    log:
        "results/logs/sweep_curve/{fig}/{vary}={value}.log",
    script:
        "../scripts/sweep_curve.py"


rule plot_bifurcation:
    input:
        curves=lambda w: curve_files(w.fig),
        accuracy=lambda w: accuracy_files(w.fig),
        lib=LIB_PLOT,
    output:
        report("results/{fig}.pdf", category="Figures", caption="../report/bifurcation.rst"),
    wildcard_constraints:
        fig="fig0[78]",
    params:
        plot=config["plot"],
        vary=lambda w: config["sweeps"][w.fig]["vary"],
        fixed=lambda w: config["sweeps"][w.fig]["fixed"],
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/plot_bifurcation/{fig}.log",
    script:
        "../scripts/plot_bifurcation.py"
