# The reproduction article (ReScience C form) and the results archive: `snakemake -j2 paper`
# builds results/paper/article.pdf from paper/ and the results; neither target is part of
# `all`, which needs no TeX.
import glob

from vivnes import __version__ as VIVNES_VERSION

PAPER = {"robustness": False, "design_chart": False, **(config.get("paper") or {})}  # the schema's defaults
PAPER_SOURCES = sorted(
    os.path.relpath(p)
    for pattern in ("*.sty", "*.bib", "sections/*.tex")
    for p in glob.glob(os.path.join(CHECKOUT, "paper", pattern))
)
PAPER_FIGURES = [
    f"results/{s}.pdf"
    for s in (
        *REGIME_CASES,
        *SWEEP_FIGS,
        "fig09",
        "fig10",
        "fig_pso_landscape",
        "fig_pso_convergence",
        *(f"fig_regime_map_{m}" for m in MAP_NAMES),
        "fig_hysteresis",
        "fig_basins",
        "fig_frequency",
        "fig_phase",
        *(["fig_design_chart"] if PAPER["design_chart"] else []),  # paper.design_chart: `cylinders`
    )
]
# paper.design_chart: the chart's outputs, which `paper` requests (never a variant's: the
# robustness table does not run the chart per variant, docs/model.md §18.1)
PAPER_CHART = [str(f) for f in rules.cylinders.input] if PAPER["design_chart"] else []
# the article's targets, which (with paper.robustness) need the variants' modules
PAPER_TARGETS = {"paper", "results/paper/article.pdf"}
PAPER_VARIANT_TARGETS = PAPER_TARGETS if PAPER["robustness"] else set()


rule paper_numbers:
    """One macro per number the article prints, and the ReScience metadata as macros."""
    input:
        claims=rules.claims.output.csv,
        optima=rules.pso_optima.output.csv,
        regimes=expand(rules.regime_example.output[0], fig=REGIME_CASES),
        accuracy=rules.accuracy_table.output.csv,
        accuracy_optima=rules.accuracy_table.output.optima_csv,
        lyapunov=rules.lyapunov_check.output[0],
        absorber_verdicts=rules.absorbers_table.output.verdicts,
        design_chart=[rules.design_table.output.claims] if PAPER["design_chart"] else [],
        metadata=os.path.relpath(os.path.join(CHECKOUT, "paper", "metadata.yaml")),
        code=code("paper_numbers.py"),
    output:
        numbers="results/paper/numbers.tex",
        metadata="results/paper/metadata.tex",
    log:
        "results/logs/paper_numbers.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        config={k: config[k] for k in ("physics", "run", "classifier", "regimes", "sweeps", "pso", "review")},
        chaos_case=rules.claims.params.chaos_case,  # the claims' chaotic example
    script:
        "../scripts/paper_numbers.py"


rule paper_claims_table:
    """The claims table as LaTeX, generated from claims.csv."""
    input:
        claims=rules.claims.output.csv,
        code=code("paper_tables.py"),
    output:
        claims="results/paper/claims.tex",
    log:
        "results/logs/paper_claims_table.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/paper_tables.py"


rule paper_absorbers_table:
    """The absorber study's verdicts as LaTeX, generated from absorbers_verdicts.csv."""
    input:
        absorber_verdicts=rules.absorbers_table.output.verdicts,
        code=code("paper_tables.py"),
    output:
        absorbers="results/paper/absorbers.tex",
    log:
        "results/logs/paper_absorbers_table.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/paper_tables.py"


rule paper_robustness_table:
    """The robustness table as LaTeX (paper.robustness), or a sentence that it is not built."""
    input:
        robustness=["results/tables/robustness.csv"] if PAPER["robustness"] else [],
        code=code("paper_optional.py"),
    output:
        robustness="results/paper/robustness.tex",
    log:
        "results/logs/paper_robustness_table.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        robustness=PAPER["robustness"],
    script:
        "../scripts/paper_optional.py"


rule paper_design_chart:
    """The design chart's figure and verdicts as LaTeX (paper.design_chart), or a sentence that
    it is not built."""
    input:
        design_chart=[rules.design_table.output.claims] if PAPER["design_chart"] else [],
        code=code("paper_optional.py"),
    output:
        design_chart="results/paper/design_chart.tex",
    log:
        "results/logs/paper_design_chart.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        design_chart=PAPER["design_chart"],
    script:
        "../scripts/paper_optional.py"


rule paper_pdf:
    """The article, by latexmk and pdflatex; byte-identical from the same inputs."""
    input:
        main=os.path.relpath(os.path.join(CHECKOUT, "paper", "article.tex")),
        sources=PAPER_SOURCES,
        numbers=rules.paper_numbers.output.numbers,
        metadata=rules.paper_numbers.output.metadata,
        tables=[
            rules.paper_claims_table.output.claims,
            rules.paper_absorbers_table.output.absorbers,
            rules.paper_robustness_table.output.robustness,
            rules.paper_design_chart.output.design_chart,
        ],
        figures=PAPER_FIGURES,
        absorbers_figure=rules.absorbers_figure.output.pdf,
        code=code("paper_pdf.py"),
    output:
        pdf="results/paper/article.pdf",
        log="results/paper/article.log",
    log:
        "results/logs/paper_pdf.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/paper_pdf.py"


rule paper:
    """The reproduction article, results/paper/article.pdf (not part of `all`; needs TeX),
    and what it is built from, so that a deleted intermediate is rebuilt (Snakemake does not
    rebuild a missing input of an up-to-date output): the generated numbers and tables, and
    what `all` and `absorbers` (and, with paper.design_chart, `cylinders`) request."""
    input:
        rules.paper_pdf.output.pdf,
        rules.paper_pdf.input.numbers,
        rules.paper_pdf.input.metadata,
        rules.paper_pdf.input.tables,
        lambda w: [*rules.all.input, *rules.absorbers.input, *PAPER_CHART],
    localrule: True


# what `all` and `absorbers` request (and, with paper.robustness, the robustness table; with
# paper.design_chart, the chart): the archive job runs once they are built
ARCHIVE_NEEDS = ["results/tables/robustness.csv", "results/robustness.md"] if PAPER["robustness"] else []
ARCHIVE_NEEDS += PAPER_CHART


rule archive_results:
    """The result files this configuration makes (archive_files: `all` and `absorbers`, and
    with paper.robustness the variants, with paper.design_chart the chart), their
    MANIFEST.sha256, the config as read, the packages' versions, the commit and the CPU, as
    one deterministic .tar.gz."""
    input:
        results=lambda w: archive_files(),
        code=code("archive_results.py"),
    output:
        f"results/archive/vivnes-{VIVNES_VERSION}-results.tar.gz",
    log:
        "results/logs/archive_results.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        config=config,
        workdir=CHECKOUT,
        files=lambda w, input: list(input.results),  # archive_files(), walked once for the input
    script:
        "../scripts/archive_results.py"


rule archive:
    """The results archive, results/archive/vivnes-<version>-results.tar.gz (not part of
    `all`), and every file it packs (a deleted one is rebuilt)."""
    input:
        rules.archive_results.output,
        lambda w: archive_files(),
    localrule: True
