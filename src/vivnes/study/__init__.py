"""The studies that run the integrators: designs with their locked baselines (cases, sweeps,
continuation), regime maps and basins, the quantities of a recorded trajectory, the PSO costs
and the swarm, the absorber comparison's optimisation and evaluation, the accuracy sample and
the lock-in frequencies.  Loads numba (through :mod:`vivnes.numerics`)."""
