# Beyond the paper: regime maps (sharded), continuation sweeps (hysteresis), basins of attraction,
# the lock-in frequencies.


rule map_chunk:
    """One shard of a regime map."""
    input:
        code=code("map_chunk.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        "results/data/maps/{map}/chunk{k}.parquet",
    log:
        "results/logs/map_chunk/{map}/chunk{k}.log",
    benchmark:
        "results/benchmarks/map_chunk/{map}/chunk{k}.tsv"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        spec=lambda w: map_spec(w.map),
        size=MAPS["points_per_job"],
    script:
        "../scripts/map_chunk.py"


rule basin_chunk:
    """One shard of a basin-of-attraction grid."""
    input:
        optima=lambda w: (rules.pso_optima.output.csv if w.case.endswith("_optimum") else []),
        code=code("basin_chunk.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        "results/data/basins/{case}/chunk{k}.parquet",
    log:
        "results/logs/basin_chunk/{case}/chunk{k}.log",
    benchmark:
        "results/benchmarks/basin_chunk/{case}/chunk{k}.tsv"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        theta0_n=BASINS["theta0_n"],
        theta_dot0=BASINS["theta_dot0"],
        design=lambda w: basin_design(w.case),
        zeta_theta=PSO["zeta_theta"],
        size=BASINS["points_per_job"],
    script:
        "../scripts/basin_chunk.py"


rule gather_map:
    input:
        chunks=lambda w: map_chunks(w.map),
        code=code("gather_chunks.py"),
    output:
        "results/data/maps/{map}.parquet",
    log:
        "results/logs/gather/map_{map}.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/gather_chunks.py"


rule gather_basin:
    input:
        chunks=lambda w: basin_chunks(w.case),
        code=code("gather_chunks.py"),
    output:
        "results/data/basins/{case}.parquet",
    log:
        "results/logs/gather/basin_{case}.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/gather_chunks.py"


rule plot_regime_map:
    input:
        data=rules.gather_map.output[0],
        code=code("plot_regime_map.py"),
    output:
        pdf="results/fig_regime_map_{map}.pdf",
        png=report(
            "results/fig_regime_map_{map}.png",
            category="Beyond the paper",
            caption="../report/regime_map.rst",
        ),
    log:
        "results/logs/plot_regime_map/{map}.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=config["plot"],  # no_viv_A too
        vary=lambda w: map_spec(w.map)["vary"],
        fixed=lambda w: map_spec(w.map)["fixed"],
        lockin_A_LO_min=REVIEW["lockin_A_LO_min"],
        U_per_U_r=U_PER_U_R,
        lyapunov_min=config["classifier"]["lyapunov_min"],
    script:
        "../scripts/plot_regime_map.py"


rule hysteresis_curve:
    """The continuation sweeps (up and down) of the optimum and of its locked baseline: four
    chains in lockstep, one job (they read the same optimum and settings)."""
    input:
        optima=rules.pso_optima.output.csv,
        code=code("hysteresis_curve.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        nes_up="results/data/hysteresis/nes_up.parquet",
        nes_down="results/data/hysteresis/nes_down.parquet",
        lo_up="results/data/hysteresis/lo_up.parquet",
        lo_down="results/data/hysteresis/lo_down.parquet",
    log:
        "results/logs/hysteresis_curve.log",
    benchmark:
        "results/benchmarks/hysteresis_curve/hysteresis_curve.tsv"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=60,  # four chains
    params:
        physics=config["physics"],
        run=RUN,
        criterion=HYST["criterion"],
        zeta_theta=PSO["zeta_theta"],
        U=HYST["U"],
    script:
        "../scripts/hysteresis_curve.py"


rule plot_hysteresis:
    input:
        curves=rules.hysteresis_curve.output,
        code=code("plot_hysteresis.py"),
    output:
        pdf="results/fig_hysteresis.pdf",
        png=report(
            "results/fig_hysteresis.png",
            category="Beyond the paper",
            caption="../report/hysteresis.rst",
        ),
    log:
        "results/logs/plot_hysteresis.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
        band_tol=HYST["band_tol"],
        U_per_U_r=U_PER_U_R,
    script:
        "../scripts/plot_hysteresis.py"


rule plot_basins:
    input:
        basins=expand(rules.gather_basin.output[0], case=BASINS["cases"]),
        code=code("plot_basins.py"),
    output:
        pdf="results/fig_basins.pdf",
        png=report(
            "results/fig_basins.png",
            category="Beyond the paper",
            caption="../report/basins.rst",
        ),
    log:
        "results/logs/plot_basins.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
        cases=BASINS["cases"],
        lyapunov_min=config["classifier"]["lyapunov_min"],
        initial=config["run"]["initial"],  # the paper's initial state, starred
    script:
        "../scripts/plot_basins.py"


FREQ = config["frequency"]


rule frequency_curve:
    """The lock-in frequency data: the locked baseline and every band optimum over one U
    grid, recorded, the dominant frequencies of eta and q (Welch) per point, one job."""
    input:
        optima=rules.pso_optima.output.csv,
        code=code("frequency_curve.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        expand("results/data/frequency/{system}.parquet", system=["lo", *PSO["criteria"]]),
    log:
        "results/logs/frequency_curve.log",
    benchmark:
        "results/benchmarks/frequency_curve/frequency_curve.tsv"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        physics=config["physics"],
        run=RUN,
        criteria=PSO["criteria"],
        zeta_theta=PSO["zeta_theta"],
        baseline_of=FREQ["baseline_of"],
        U=FREQ["U"],
        welch=FREQ["welch"],
        U_per_U_r=U_PER_U_R,
    script:
        "../scripts/frequency_curve.py"


rule plot_frequency:
    input:
        curves=rules.frequency_curve.output,
        code=code("plot_frequency.py"),
    output:
        pdf="results/fig_frequency.pdf",
        png=report(
            "results/fig_frequency.png",
            category="Beyond the paper",
            caption="../report/fig_frequency.rst",
        ),
    log:
        "results/logs/plot_frequency.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
        U_per_U_r=U_PER_U_R,
        baseline_of=FREQ["baseline_of"],
    script:
        "../scripts/plot_frequency.py"
