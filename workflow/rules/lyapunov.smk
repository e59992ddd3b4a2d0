# Review of the chaos indicator: the kernel's Lyapunov exponent against the tangent-linear
# estimate, finite-time exponents by window, and nearby starts of the chaotic example.
# Settings: review.lyapunov (its null windows follow the run section, so that a short test
# run gets short windows).
LYAP = lyapunov_settings(REVIEW["lyapunov"], RUN)
LYAP_MAPS = MAP_NAMES if LYAP["map_sample"] > 0 else []


rule lyapunov_check:
    """The chaos indicator checked: kernel vs variational equations, exponents by window
    (the numbers; results/lyapunov.md is lyapunov_md's)."""
    input:
        maps=expand(rules.gather_map.output[0], map=LYAP_MAPS),
        code=code("lyapunov_check.py"),
        kernels=rules.compile_kernels.output.done,
        reference=rules.compile_reference.output.done,
    output:
        "results/data/lyapunov/review.parquet",
    log:
        "results/logs/lyapunov_check.log",
    benchmark:
        "results/benchmarks/lyapunov_check/lyapunov_check.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        physics=config["physics"],
        run=RUN,
        cases={k: config["regimes"][k] for k in LYAP["cases"]},
        lyapunov={k: v for k, v in LYAP.items() if k != "rel_tol"},  # rel_tol: lyapunov_md's
        map_names=LYAP_MAPS,
    script:
        "../scripts/lyapunov_check.py"


rule lyapunov_md:
    """The Lyapunov review as a table and as Markdown, from lyapunov_check's numbers (a
    wording edit reruns this job only)."""
    input:
        table=rules.lyapunov_check.output[0],
        code=code("lyapunov_md.py"),
    output:
        csv=report("results/tables/lyapunov.csv", category="Tables", caption="../report/lyapunov.rst"),
        md="results/lyapunov.md",
        html=report("results/report/lyapunov.html", category="Reviews", caption="../report/lyapunov.rst"),
    log:
        "results/logs/lyapunov_md.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    params:
        lyapunov_min=config["classifier"]["lyapunov_min"],
        rel_tol=LYAP["rel_tol"],
        cases=LYAP["cases"],  # these two for the caption
        check_window=LYAP["check_window"],
    script:
        "../scripts/lyapunov_md.py"
