# Compile the integrators once, before the jobs that use them start, so that parallel jobs
# load numba's cache instead of each compiling the same kernels (the cache lives in
# src/vivnes/__pycache__ and follows the library's source).  Two rules, so that the
# reference integrators (needed only by the review jobs) compile while the simulations run.


rule compile_kernels:
    """The RK4 kernels: every simulation job waits for these."""
    input:
        code=code("compile_kernels.py"),
    output:
        done=touch("results/logs/compile_kernels.done"),
    log:
        "results/logs/compile_kernels.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/compile_kernels.py"


rule compile_reference:
    """The adaptive DOP853 reference and the tangent-linear Lyapunov kernels (review jobs)."""
    input:
        code=code("compile_reference.py"),
        kernels=rules.compile_kernels.output.done,
    output:
        done=touch("results/logs/compile_reference.done"),
    log:
        "results/logs/compile_reference.log",
    localrule: True
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/compile_reference.py"
