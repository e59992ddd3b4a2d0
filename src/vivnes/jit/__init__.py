"""How vivnes's kernels are compiled and loaded: the CPU numba compiles for and the RK4
kernels' compile options (:mod:`~vivnes.jit.target`); sin/cos of one angle with one shared
range reduction (:mod:`~vivnes.jit.trig`); a kernel job's start-up in numba: vivnes's cached
kernels loaded without numba's refresh of its registries, and numba's BLAS check answered
without scipy (:mod:`~vivnes.jit.startup`).  The lowest compiled layer: imports
numba, nothing of vivnes above it."""
