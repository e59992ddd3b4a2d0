# Beyond the paper: the bare cylinder against the Griffin plot (docs/model.md §20), into
# results/fig_griffin.{pdf,png}, results/tables/griffin.csv and results/griffin.md (in `all`).

from vivnes.analysis.design_chart import paper_cell_index
from vivnes.config.limits import design_cell_minutes

GRIFFIN = config["griffin"]
# the paper's wake constants (physics.lam, physics.A0) and every configured one, by name
GRIFFIN_WAKES = {
    "paper": {"lam": config["physics"]["lam"], "A0": config["physics"]["A0"]},
    **GRIFFIN["wakes"],
}
# what a sweep reads: not the wakes (each job gets its own) nor the verdicts' factor
GRIFFIN_SWEEP = {k: v for k, v in GRIFFIN.items() if k not in ("wakes", "factor")}


rule griffin_sweep:
    """The bare cylinder (no absorber) over the (m*, alpha) grid and the U_r grid, one wake."""
    input:
        code=code("griffin_sweep.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        summary="results/data/griffin/{wake}.parquet",
        curves="results/data/griffin/{wake}_curves.parquet",
    log:
        "results/logs/griffin_sweep/{wake}.log",
    benchmark:
        "results/benchmarks/griffin_sweep/{wake}.tsv"
    wildcard_constraints:
        wake=alternatives(GRIFFIN_WAKES),
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    params:
        physics=config["physics"],
        run=RUN,
        griffin=GRIFFIN_SWEEP,
        wake=lambda w: {"name": w.wake, **GRIFFIN_WAKES[w.wake]},
        U_per_U_r=U_PER_U_R,
    script:
        "../scripts/griffin_sweep.py"


GRIFFIN_SUMMARIES = expand(rules.griffin_sweep.output.summary, wake=GRIFFIN_WAKES)


rule griffin_table:
    """The table of every cell and wake with both fits, and the verdict page."""
    input:
        sweeps=GRIFFIN_SUMMARIES,
        code=code("griffin_table.py"),
    output:
        csv=report(
            "results/tables/griffin.csv",
            category="Beyond the paper",
            caption="../report/griffin.rst",
        ),
        md="results/griffin.md",
        html=report(
            "results/report/griffin.html",
            category="Reviews",
            caption="../report/griffin.rst",
        ),
    log:
        "results/logs/griffin_table.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        griffin=GRIFFIN,
        St=config["physics"]["St"],
    script:
        "../scripts/griffin_table.py"


rule griffin_figure:
    input:
        table=rules.griffin_table.output.csv,
        code=code("griffin_figure.py"),
    output:
        pdf="results/fig_griffin.pdf",
        png=report(
            "results/fig_griffin.png",
            category="Beyond the paper",
            caption="../report/griffin_figure.rst",
        ),
    log:
        "results/logs/griffin_figure.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
        factor=GRIFFIN["factor"],
    script:
        "../scripts/griffin_figure.py"


# what `all` requests of this study: the main workflow's only (a variant's claims never read it)
GRIFFIN_OUTPUTS = (
    []
    if VARIANT is not None
    else [
        *figures("fig_griffin"),
        *rules.griffin_table.output,
        *GRIFFIN_SUMMARIES,
        *expand(rules.griffin_sweep.output.curves, wake=GRIFFIN_WAKES),
    ]
)


# Issue 35, item 2: the design chart (docs/model.md §20.7), `snakemake -j2 cylinders` (not in `all`)
CYLINDERS = config["cylinders"]
DESIGN_CELLS = range(len(CYLINDERS["m_star"]) * len(CYLINDERS["zeta"]))
# cell k's own cylinder (m* then zeta, chart_cells' order): each job gets its own, so that a
# cylinder added at the end of cylinders.m_star reruns no other cell
DESIGN_CYLINDERS = [(m, z) for m in CYLINDERS["m_star"] for z in CYLINDERS["zeta"]]
# the cylinders keys a cell reads (stroke_limit_D, pareto_m_r and variants are the table's and
# the robustness study's)
CELL_KEYS = ("U_r", "band_n", "m_r", "detune", "swarm", "landscape_n", "seeds")
# the paper's own cylinder (cylinders.m_star's `paper` at physics.zeta), or None: there the chart
# also optimises for the paper's band, as the absorber study, and is held to the study's rows
PAPER_CELL = paper_cell_index(CYLINDERS["m_star"], CYLINDERS["zeta"], config["physics"]["zeta"])


rule design_cell:
    """One cylinder of the chart: its lock-in band, the absorber rows optimised over it at every m_r."""
    input:
        code=code("design_cell.py"),
        kernels=rules.compile_absorber_kernels.output.done,
        reference=rules.compile_reference.output.done,
    output:
        table="results/data/design/cell{k}.parquet",
        designs="results/data/design/cell{k}_designs.parquet",
    log:
        "results/logs/design_cell/cell{k}.log",
    benchmark:
        "results/benchmarks/design_cell/cell{k}.tsv"
    threads: 1
    resources:
        mem_mb=1500,
        runtime=lambda wildcards: design_cell_minutes(config, paper=int(wildcards.k) == PAPER_CELL),
    params:
        physics=config["physics"],
        run=RUN,
        classifier=config["classifier"],
        griffin={k: GRIFFIN[k] for k in ("C_A", "fluids", "water_below_m_star", "lockin_fraction")},
        cylinders={k: CYLINDERS[k] for k in CELL_KEYS},
        m_star=lambda w: DESIGN_CYLINDERS[int(w.k)][0],
        zeta=lambda w: DESIGN_CYLINDERS[int(w.k)][1],
        zeta_theta=PSO["zeta_theta"],
        band=PSO["flows"]["band"],
        wide=ABSORBERS["wide"],
        swarm=ABSORBER_SWARM,
        bounds=ABSORBERS["bounds"],
        lockin_A_LO_min=REVIEW["lockin_A_LO_min"],
        U_per_U_r=U_PER_U_R,
        reference={k: REVIEW["accuracy"][k] for k in ("rtol", "atol", "S_tol")},
        # the absorber study's swarm and landscape, for the paper's cell only (None elsewhere, so
        # that an edit of them reruns that cell alone)
        paper_study=lambda w: (
            {"swarm": ABSORBER_SWARM, "n_grid": ABSORBERS["landscape_n"]} if int(w.k) == PAPER_CELL else None
        ),
    script:
        "../scripts/design_cell.py"


rule design_table:
    """The chart's table, its winners, its verdicts in the claims' form and the verdict page."""
    input:
        cells=expand(rules.design_cell.output.table, k=DESIGN_CELLS),
        designs=expand(rules.design_cell.output.designs, k=DESIGN_CELLS),
        # the absorber study's rows, which the paper's cell's band rows must reproduce
        study=rules.absorbers_evaluate.output[0] if PAPER_CELL is not None else [],
        code=code("design_table.py"),
    output:
        csv="results/tables/design_chart.csv",
        winners="results/tables/design_chart_winners.csv",
        designs="results/tables/design_chart_designs.csv",
        claims="results/tables/design_chart_claims.csv",
        md="results/design_chart.md",
        html="results/report/design_chart.html",
    log:
        "results/logs/design_table.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        settings={
            "lockin_fraction": GRIFFIN["lockin_fraction"],
            "band": PSO["flows"]["band"],
            **CYLINDERS,
        },
    script:
        "../scripts/design_table.py"


rule design_figure:
    input:
        table=rules.design_table.output.csv,
        winners=rules.design_table.output.winners,
        code=code("design_figure.py"),
    output:
        pdf="results/fig_design_chart.pdf",
        png="results/fig_design_chart.png",
    log:
        "results/logs/design_figure.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
    script:
        "../scripts/design_figure.py"


rule design_pareto:
    """Residual against stroke, each absorber's Pareto front, at cylinders.pareto_m_r on the paper's cylinder."""
    input:
        table=rules.design_table.output.csv,
        designs=rules.design_table.output.designs,
        code=code("design_pareto.py"),
    output:
        pdf="results/fig_design_pareto.pdf",
        png="results/fig_design_pareto.png",
    log:
        "results/logs/design_pareto.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        plot=PLOT,
        m_r=CYLINDERS["pareto_m_r"],
        stroke_limit_D=CYLINDERS["stroke_limit_D"],
        paper={k: config["physics"][k] for k in ("m", "rho", "D", "zeta")},
    script:
        "../scripts/design_pareto.py"


rule cylinders:
    """The design chart (not part of `all`)."""
    input:
        rules.design_table.output,
        rules.design_figure.output,
        rules.design_pareto.output,
        # the cells too, so that a deleted one is rebuilt
        expand(rules.design_cell.output.table, k=DESIGN_CELLS),
        expand(rules.design_cell.output.designs, k=DESIGN_CELLS),
    localrule: True
