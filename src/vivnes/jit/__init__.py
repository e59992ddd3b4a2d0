"""How vivnes's kernels are compiled: the CPU numba compiles for and the RK4 kernels' compile
options (:mod:`~vivnes.jit.target`), and sin/cos of one angle with one shared range reduction
(:mod:`~vivnes.jit.trig`).  The lowest compiled layer: imports numba, nothing of vivnes above it."""
