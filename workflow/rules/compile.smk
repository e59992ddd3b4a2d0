# Compile the integrator once, before the simulation jobs start, so that parallel jobs
# load numba's cache instead of each compiling the same kernels (the cache lives in
# src/vivnes/__pycache__ and follows the library's source).

rule compile_kernels:
    input:
        lib=LIB,
    output:
        touch("results/logs/compile_kernels.done"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        "results/logs/compile_kernels.log",
    script:
        "../scripts/compile_kernels.py"
