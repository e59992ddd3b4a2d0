# Beyond the paper: the absorbers compared at equal mass (docs/model.md §17), built by
# `snakemake -j2 absorbers` into results/absorbers.md, results/tables/absorbers.csv and
# results/fig_absorbers.{pdf,png}; not part of `all` (its cost: docs/model.md §17.6).

from vivnes.model.absorbers import OPTIMISED as ABSORBER_OPTIMISED

ABSORBERS = config["absorbers"]
ABSORBER_MASSES = {f"{float(m):g}": float(m) for m in ABSORBERS["m_r"]}  # file name: value


# the swarm settings of the criterion S (pso: and its per_criterion.S), without the paper's
# (m_r, r_r) bounds: each absorber row has its own (absorbers.bounds)
ABSORBER_SWARM = {k: v for k, v in settings_for("S").items() if k != "bounds"}


rule compile_absorber_kernels:
    """The translational absorbers' RK4 kernel (TMD and cubic NES), into the cache the paper's
    compile job filled: only the absorber jobs wait for it, so the paper's runs never compile
    it (DOP853 has one kernel for every model: compile_reference compiles it)."""
    input:
        code=code("absorbers_compile.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        done=touch("results/logs/compile_absorber_kernels.done"),
    log:
        "results/logs/compile_absorber_kernels.log",
    benchmark:
        "results/benchmarks/compile_absorber_kernels/compile_absorber_kernels.tsv"
    localrule: True
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/absorbers_compile.py"


rule absorbers_optimise:
    """One absorber row at one mass ratio: the swarm for band S and its landscape check."""
    input:
        code=code("absorbers_optimise.py"),
        kernels=rules.compile_absorber_kernels.output.done,
    output:
        swarm="results/data/absorbers/{row}/m_r_{m}.parquet",
        landscape="results/data/absorbers/{row}/m_r_{m}_landscape.parquet",
    log:
        "results/logs/absorbers_optimise/{row}/m_r_{m}.log",
    benchmark:
        "results/benchmarks/absorbers_optimise/{row}/m_r_{m}.tsv"
    wildcard_constraints:
        row=alternatives(ABSORBER_OPTIMISED),
        m=alternatives(ABSORBER_MASSES),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        physics=config["physics"],
        run=RUN,
        m_r=lambda w: ABSORBER_MASSES[w.m],
        zeta_theta=PSO["zeta_theta"],
        flow=PSO["flows"]["band"],
        swarm=ABSORBER_SWARM,
        bounds=lambda w: {w.row: ABSORBERS["bounds"][w.row]},  # only this row's: an edit reruns its jobs
        n_grid=ABSORBERS["landscape_n"],
    script:
        "../scripts/absorbers_optimise.py"


ABSORBER_OPTIMA = expand(rules.absorbers_optimise.output.swarm, row=ABSORBER_OPTIMISED, m=ABSORBER_MASSES)


rule absorbers_evaluate:
    """Every design, nominal and mistuned, by RK4: band S, S_wide, the dissipated share,
    and the regime and peak energy share at Omega = 1."""
    input:
        optima=ABSORBER_OPTIMA,
        code=code("absorbers_evaluate.py"),
        kernels=rules.compile_absorber_kernels.output.done,
    output:
        "results/data/absorbers/evaluation.parquet",
    log:
        "results/logs/absorbers_evaluate.log",
    benchmark:
        "results/benchmarks/absorbers_evaluate/absorbers_evaluate.tsv"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        zeta_theta=PSO["zeta_theta"],
        band=PSO["flows"]["band"],
        wide=ABSORBERS["wide"],
        masses=ABSORBERS["m_r"],
        detunes=ABSORBERS["detune"],
        lockin_A_LO_min=REVIEW["lockin_A_LO_min"],
    script:
        "../scripts/absorbers_evaluate.py"


rule absorbers_dop853:
    """Every design's band S, nominal and mistuned, by the DOP853 reference."""
    input:
        optima=ABSORBER_OPTIMA,
        code=code("absorbers_dop853.py"),
        kernels=rules.compile_reference.output.done,
    output:
        "results/data/absorbers/dop853.parquet",
    log:
        "results/logs/absorbers_dop853.log",
    benchmark:
        "results/benchmarks/absorbers_dop853/absorbers_dop853.tsv"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    params:
        physics=config["physics"],
        run=RUN,
        zeta_theta=PSO["zeta_theta"],
        band=PSO["flows"]["band"],
        masses=ABSORBERS["m_r"],
        detunes=ABSORBERS["detune"],
        rtol=REVIEW["accuracy"]["rtol"],
        atol=REVIEW["accuracy"]["atol"],
    script:
        "../scripts/absorbers_dop853.py"


rule absorbers_table:
    """The table (one row per absorber, m_r and detune) and the report with its verdicts."""
    input:
        evaluation=rules.absorbers_evaluate.output[0],
        dop853=rules.absorbers_dop853.output[0],
        code=code("absorbers_table.py"),
    output:
        csv=report(
            "results/tables/absorbers.csv",
            category="Absorbers",
            caption="../report/absorbers.rst",
        ),
        md="results/absorbers.md",
        html=report(
            "results/report/absorbers.html",
            category="Reviews",
            caption="../report/absorbers.rst",
        ),
        verdicts="results/tables/absorbers_verdicts.csv",  # claims.csv's columns: robustness
    log:
        "results/logs/absorbers_table.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        S_tol=REVIEW["accuracy"]["S_tol"],
        study={
            "band": PSO["flows"]["band"],
            "wide": ABSORBERS["wide"],
            "zeta_theta": PSO["zeta_theta"],
            "bounds": ABSORBERS["bounds"],
            "figure_m_r": ABSORBERS["figure_m_r"],
        },
    script:
        "../scripts/absorbers_table.py"


rule absorbers_figure:
    input:
        table=rules.absorbers_table.output.csv,
        code=code("absorbers_figure.py"),
    output:
        pdf="results/fig_absorbers.pdf",
        png=report(
            "results/fig_absorbers.png",
            category="Absorbers",
            caption="../report/absorbers_figure.rst",
        ),
    log:
        "results/logs/absorbers_figure.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
        figure_m_r=ABSORBERS["figure_m_r"],
    script:
        "../scripts/absorbers_figure.py"


rule absorbers:
    """The absorber comparison (not part of `all`)."""
    input:
        rules.absorbers_table.output,
        rules.absorbers_figure.output,
        # the intermediates too, so that a deleted one is rebuilt (as `all` requests its own)
        rules.absorbers_evaluate.output,
        rules.absorbers_dop853.output,
        ABSORBER_OPTIMA,
        expand(rules.absorbers_optimise.output.landscape, row=ABSORBER_OPTIMISED, m=ABSORBER_MASSES),
    localrule: True
