# Compile the integrator once, before the simulation jobs start, so that parallel jobs
# load numba's cache instead of each compiling the same kernels (the cache lives in
# src/vivnes/__pycache__ and follows the library's source).


rule compile_kernels:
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
