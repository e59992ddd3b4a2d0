# Sec. 4.3: PSO of (m_r, r_r) for the three criteria, under each flow reading; Figs 9-10,
# the optima table, the landscape check and the convergence plot.


rule pso_run:
    """One swarm: one criterion under one flow reading."""
    input:
        code=code("pso_run.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        "results/data/pso/{flow}/{criterion}.parquet",
    log:
        "results/logs/pso_run/{flow}/{criterion}.log",
    benchmark:
        "results/benchmarks/pso_run/{flow}/{criterion}.tsv"
    priority: 10  # the longest chain of the run starts first
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        physics=config["physics"],
        run=RUN,
        zeta_theta=PSO["zeta_theta"],
        flow=lambda w: PSO["flows"][w.flow],
        swarm=lambda w: settings_for(w.criterion),
    script:
        "../scripts/pso_run.py"


rule pso_landscape:
    """Every criterion's cost on a dense (m_r, r_r) grid, in one batched call."""
    input:
        code=code("pso_landscape.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        "results/data/pso/{flow}/landscape.parquet",
    log:
        "results/logs/pso_landscape/{flow}.log",
    benchmark:
        "results/benchmarks/pso_landscape/{flow}.tsv"
    priority: 10  # the longest chain of the run starts first
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        physics=config["physics"],
        run=RUN,
        zeta_theta=PSO["zeta_theta"],
        flow=lambda w: PSO["flows"][w.flow],
        bounds=PSO["bounds"],
        landscape_grid=PSO["landscape"],
    script:
        "../scripts/pso_landscape.py"


rule pso_optima:
    """The optima table: a fresh evaluation of each optimum and its regime at Omega = 1
    (the landscapes are pso_check's: an edit of the grid reruns only the check)."""
    input:
        runs=expand(rules.pso_run.output[0], flow=PSO_FLOWS, criterion=PSO["criteria"]),
        code=code("pso_optima.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        csv=report(
            "results/tables/pso_optima.csv",
            category="Tables",
            caption="../report/pso_optima.rst",
        ),
    log:
        "results/logs/pso_optima.log",
    benchmark:
        "results/benchmarks/pso_optima/pso_optima.tsv"
    priority: 10  # the longest chain of the run starts first
    threads: 1
    resources:
        mem_mb=1500,
        runtime=15,
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        zeta_theta=PSO["zeta_theta"],
        flows=PSO["flows"],
    script:
        "../scripts/pso_optima.py"


rule pso_check:
    """PSO's best cost beside the grid's (vivnes.analysis.swarm_check)."""
    input:
        runs=rules.pso_optima.input.runs,
        landscapes=expand(rules.pso_landscape.output[0], flow=PSO_FLOWS),
        code=code("pso_check.py"),
    output:
        "results/tables/pso_check.csv",
    log:
        "results/logs/pso_check.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/pso_check.py"


rule pso_optima_md:
    """The optima table and the swarm-versus-grid check as Markdown."""
    input:
        optima=rules.pso_optima.output.csv,
        check=rules.pso_check.output[0],
        code=code("pso_optima_md.py"),
    output:
        "results/tables/pso_optima.md",
    log:
        "results/logs/pso_optima_md.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/pso_optima_md.py"


rule optimum_timeseries:
    """Fig 9 data: the band optimum of each criterion at Omega = 1, full time series (one
    job: every series reads the same optima table and settings)."""
    input:
        optima=rules.pso_optima.output.csv,
        code=code("optimum_timeseries.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        expand("results/data/pso/band/{criterion}_timeseries.parquet", criterion=PSO["criteria"]),
    log:
        "results/logs/optimum_timeseries.log",
    benchmark:
        "results/benchmarks/optimum_timeseries/optimum_timeseries.tsv"
    priority: 10  # the longest chain of the run starts first
    threads: 1
    resources:
        mem_mb=1500,
        runtime=45,  # three criteria
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        zeta_theta=PSO["zeta_theta"],
        criteria=PSO["criteria"],
    script:
        "../scripts/optimum_timeseries.py"


rule optimum_curve:
    """Fig 10 data: the band optimum of each criterion over the U grid (one job: every curve
    reads the same optima table and settings)."""
    input:
        optima=rules.pso_optima.output.csv,
        code=code("optimum_curve.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        curve_files("fig10"),
    log:
        "results/logs/optimum_curve.log",
    benchmark:
        "results/benchmarks/optimum_curve/optimum_curve.tsv"
    priority: 10  # the longest chain of the run starts first
    threads: 1
    resources:
        mem_mb=1500,
        runtime=45,  # three criteria
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        zeta_theta=PSO["zeta_theta"],
        U=PSO["fig10_U"],
        start=PSO["fig10_start"],
        classify=PSO["fig10_classify"],
        criteria=PSO["criteria"],
    script:
        "../scripts/optimum_curve.py"


rule plot_fig09:
    input:
        series=rules.optimum_timeseries.output,
        code=code("plot_fig09.py"),
    output:
        pdf="results/fig09.pdf",
        png=report(
            "results/fig09.png",
            category="Figures",
            caption="../report/fig09.rst",
            labels=figure_labels("fig09", "the optima's time series"),
        ),
    log:
        "results/logs/plot_fig09.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
    script:
        "../scripts/plot_fig09.py"


rule plot_fig10:
    input:
        curves=rules.optimum_curve.output,
        accuracy=accuracy_files("fig10"),
        code=code("plot_fig10.py"),
    output:
        pdf="results/fig10.pdf",
        png=report(
            "results/fig10.png",
            category="Figures",
            caption="../report/fig10.rst",
            labels=figure_labels("fig10", "the optima's bifurcation diagrams"),
        ),
    log:
        "results/logs/plot_fig10.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
        zeta_theta=PSO["zeta_theta"],
        U_per_U_r=U_PER_U_R,
    script:
        "../scripts/plot_fig10.py"


rule plot_pso_diagnostics:
    """The cost landscapes with the swarm's path, and the convergence of the best cost."""
    input:
        runs=rules.pso_optima.input.runs,
        landscapes=rules.pso_check.input.landscapes,
        code=code("plot_pso_diagnostics.py"),
    output:
        landscape_pdf="results/fig_pso_landscape.pdf",
        landscape_png=report(
            "results/fig_pso_landscape.png",
            category="Optimisation",
            caption="../report/pso_landscape.rst",
        ),
        convergence_pdf="results/fig_pso_convergence.pdf",
        convergence_png=report(
            "results/fig_pso_convergence.png",
            category="Optimisation",
            caption="../report/pso_convergence.rst",
        ),
    log:
        "results/logs/plot_pso_diagnostics.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
    script:
        "../scripts/plot_pso_diagnostics.py"
