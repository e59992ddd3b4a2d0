# Compile the integrators once, before the jobs that use them start, so that parallel jobs
# load numba's cache (src/vivnes/__pycache__) instead of each compiling the same kernels.
# A compile job reruns when any source it imports changes, and then clears its modules'
# cache if it was built from other sources (numba does not notice an edit of a module a
# kernel inlines; vivnes.numerics.cache.refresh_cache).  Two rules, each refreshing only its own
# modules, so that they compile side by side on the two cores at the start of a run.  A
# variant's compile jobs wait for the main ones and clear nothing.


rule compile_kernels:
    """The RK4 kernels: every simulation job waits for these."""
    input:
        code=code("compile_kernels.py"),
        main=MAIN_COMPILED["kernels"],
    output:
        done=touch("results/logs/compile_kernels.done"),
    log:
        "results/logs/compile_kernels.log",
    benchmark:
        "results/benchmarks/compile_kernels/compile_kernels.tsv"
    localrule: True
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        clear_cache=VARIANT is None,
    script:
        "../scripts/compile_kernels.py"


rule compile_reference:
    """The adaptive DOP853 reference and the tangent-linear Lyapunov kernels (review jobs)."""
    input:
        code=code("compile_reference.py"),
        main=MAIN_COMPILED["reference"],
    output:
        done=touch("results/logs/compile_reference.done"),
    log:
        "results/logs/compile_reference.log",
    benchmark:
        "results/benchmarks/compile_reference/compile_reference.tsv"
    localrule: True
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    params:
        clear_cache=VARIANT is None,
    script:
        "../scripts/compile_reference.py"
