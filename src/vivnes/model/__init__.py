"""The model: its parameters (:mod:`~vivnes.model.params`, plain Python), the equations of
motion (:mod:`~vivnes.model.equations`: the paper's Eq. (2), the locked baseline and the two
translational absorbers, compiled with numba) and the absorbers compared at equal mass
(:mod:`~vivnes.model.absorbers`: their rows, Den Hartog's tuning, mistuning; plain Python).

Importing this package imports none of its modules: ``params`` and ``absorbers`` are light
(the workflow's own process reads them), ``equations`` loads numba."""
