"""The numerical methods, compiled with numba: batched fixed-step RK4 (the paper's method,
:mod:`~vivnes.numerics.integrate`), the summary contract both integrators fill
(:mod:`~vivnes.numerics.summary`, with the sample grid :mod:`~vivnes.numerics.grid`), the
adaptive DOP853 reference (:mod:`~vivnes.numerics.dop853`, its tableau, and scipy's through
:mod:`~vivnes.numerics.reference`), the tangent-linear Lyapunov exponent
(:mod:`~vivnes.numerics.lyapunov`) and numba's cache of the kernels
(:mod:`~vivnes.numerics.cache`).  Imports the model and jit layers only."""
