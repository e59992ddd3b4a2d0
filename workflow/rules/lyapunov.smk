# Review of the chaos indicator: the kernel's Lyapunov exponent against the tangent-linear
# estimate, finite-time exponents by window, and nearby starts of the chaotic example.
# Settings: review.lyapunov (its null windows follow the run section, so that a short test
# run gets short windows).
LYAP = lyapunov_settings(REVIEW["lyapunov"], config["run"])
LYAP_MAPS = MAP_NAMES if LYAP["map_sample"] > 0 else []


rule lyapunov_check:
    """The chaos indicator checked: kernel vs variational equations, exponents by window."""
    input:
        maps=expand(rules.gather_map.output[0], map=LYAP_MAPS),
        code=code("lyapunov_check.py"),
        kernels=rules.compile_kernels.output.done,
        reference=rules.compile_reference.output.done,
    output:
        csv=report("results/tables/lyapunov.csv", category="Tables", caption="../report/lyapunov.rst"),
        md="results/lyapunov.md",
    log:
        "results/logs/lyapunov_check.log",
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        cases={k: config["regimes"][k] for k in LYAP["cases"]},
        lyapunov=LYAP,
        map_names=LYAP_MAPS,
    script:
        "../scripts/lyapunov_check.py"
