# Sec. 4.3: PSO of (m_r, r_r) for the three criteria, under each flow reading; Figs 9-10,
# the optima table, the landscape check and the convergence plot.
PSO = config["pso"]
PSO_FLOWS = list(PSO["flows"])
PSO_OUTPUTS = [
    "results/fig09.pdf",
    "results/fig10.pdf",
    "results/fig_pso_landscape.pdf",
    "results/fig_pso_convergence.pdf",
    "results/tables/pso_optima.csv",
    "results/tables/pso_optima.md",
]


rule pso_run:
    """One swarm: one criterion under one flow reading."""
    input:
        lib=LIB,
        kernels="results/logs/compile_kernels.done",
    output:
        "results/data/pso/{flow}/{criterion}.parquet",
    wildcard_constraints:
        criterion="total_energy|S|nes_share",
    params:
        physics=config["physics"],
        run=config["run"],
        zeta_theta=PSO["zeta_theta"],
        flow=lambda w: PSO["flows"][w.flow],
        swarm=lambda w: settings_for(w.criterion),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    log:
        "results/logs/pso_run/{flow}/{criterion}.log",
    script:
        "../scripts/pso_run.py"


rule pso_landscape:
    """Every criterion's cost on a dense (m_r, r_r) grid, in one batched call."""
    input:
        lib=LIB,
        kernels="results/logs/compile_kernels.done",
    output:
        "results/data/pso/{flow}/landscape.parquet",
    params:
        physics=config["physics"],
        run=config["run"],
        zeta_theta=PSO["zeta_theta"],
        flow=lambda w: PSO["flows"][w.flow],
        bounds=PSO["bounds"],
        landscape=PSO["landscape"],
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    log:
        "results/logs/pso_landscape/{flow}.log",
    script:
        "../scripts/pso_landscape.py"


rule pso_optima:
    """The optima table: a fresh evaluation of each optimum, its regime at Omega = 1,
    and PSO's best cost beside the grid's."""
    input:
        runs=expand("results/data/pso/{flow}/{criterion}.parquet", flow=PSO_FLOWS,
                    criterion=PSO["criteria"]),
        landscapes=expand("results/data/pso/{flow}/landscape.parquet", flow=PSO_FLOWS),
        lib=LIB,
    output:
        csv=report("results/tables/pso_optima.csv", category="Tables",
                   caption="../report/pso_optima.rst"),
        md="results/tables/pso_optima.md",
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        zeta_theta=PSO["zeta_theta"],
        flows=PSO["flows"],
        pso=PSO,
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    log:
        "results/logs/pso_optima.log",
    script:
        "../scripts/pso_optima.py"


rule optimum_timeseries:
    """Fig 9 data: the band optimum of one criterion at Omega = 1, full time series."""
    input:
        optima="results/tables/pso_optima.csv",
        lib=LIB,
    output:
        "results/data/pso/band/{criterion}_timeseries.parquet",
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        zeta_theta=PSO["zeta_theta"],
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    log:
        "results/logs/optimum_timeseries/{criterion}.log",
    script:
        "../scripts/optimum_timeseries.py"


rule optimum_curve:
    """Fig 10 data: the band optimum of one criterion over the U grid."""
    input:
        optima="results/tables/pso_optima.csv",
        lib=LIB,
    output:
        "results/data/sweeps/fig10/{criterion}.parquet",
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        zeta_theta=PSO["zeta_theta"],
        U=PSO["fig10_U"],
        start=PSO["fig10_start"],
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    log:
        "results/logs/optimum_curve/{criterion}.log",
    script:
        "../scripts/optimum_curve.py"


rule plot_fig09:
    input:
        series=expand("results/data/pso/band/{criterion}_timeseries.parquet",
                      criterion=PSO["criteria"]),
        lib=LIB_PLOT,
    output:
        report("results/fig09.pdf", category="Figures", caption="../report/fig09.rst"),
    params:
        plot=config["plot"],
        pso=PSO,
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/plot_fig09.log",
    script:
        "../scripts/plot_fig09.py"


rule plot_fig10:
    input:
        curves=curve_files("fig10"),
        accuracy=accuracy_files("fig10"),
        lib=LIB_PLOT,
    output:
        report("results/fig10.pdf", category="Figures", caption="../report/fig10.rst"),
    params:
        plot=config["plot"],
        pso=PSO,
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/plot_fig10.log",
    script:
        "../scripts/plot_fig10.py"


rule plot_pso_diagnostics:
    """The cost landscapes with the swarm's path, and the convergence of the best cost."""
    input:
        runs=expand("results/data/pso/{flow}/{criterion}.parquet", flow=PSO_FLOWS,
                    criterion=PSO["criteria"]),
        landscapes=expand("results/data/pso/{flow}/landscape.parquet", flow=PSO_FLOWS),
        lib=LIB_PLOT,
    output:
        landscape=report("results/fig_pso_landscape.pdf", category="Optimisation",
                         caption="../report/pso_landscape.rst"),
        convergence=report("results/fig_pso_convergence.pdf", category="Optimisation",
                           caption="../report/pso_convergence.rst"),
    params:
        plot=config["plot"],
        flows=PSO_FLOWS,
        criteria=PSO["criteria"],
        pso=PSO,
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/plot_pso_diagnostics.log",
    script:
        "../scripts/plot_pso_diagnostics.py"
