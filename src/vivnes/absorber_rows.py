"""The absorber study's rows (docs/model.md §18): which absorber each row is, the design
fields its swarm frees, and how each dimensionless field scales on a mistuned structure.

Plain data, in a module of its own, so that the workflow's checks and job counts
(:mod:`vivnes.checks`, :mod:`vivnes.limits`, run in Snakemake's own process before any
job) read it without loading the study's numerics (:mod:`vivnes.absorbers`: pandas, the
swarm, the kernels).
"""
from __future__ import annotations

from dataclasses import dataclass

from .params import LOG10


@dataclass(frozen=True)
class Row:
    """One row of the study: an absorber (``Parameters.absorber``) and the design fields
    the swarm searches (``log10_<field>``: that field in log10; none: not optimised)."""

    name: str
    absorber: str
    free: tuple[str, ...]


#: The rows, in the order of the table, the figure's legend and the report.
ROWS = {r.name: r for r in (
    Row("rotational_nes", "rotational", ("r_r", "zeta_theta")),
    Row("rotational_nes_paper", "rotational", ("r_r",)),
    Row("tmd", "tmd", ("f", "zeta_a")),
    Row("tmd_den_hartog", "tmd", ()),
    Row("cubic_nes", "cubic", (f"{LOG10}kappa", "zeta_a")),
)}
#: The rows the swarm optimises (one job per row and m_r).
OPTIMISED = tuple(name for name, r in ROWS.items() if r.free)
#: Every absorber design field, in the table's order (NaN where a row has none).
DESIGN_FIELDS = ("r_r", "zeta_theta", "f", "zeta_a", "kappa")
#: The fields each absorber uses (Parameters.ABSORBER_FIELDS, in DESIGN_FIELDS' order).
USES = {"rotational": ("r_r", "zeta_theta"), "tmd": ("f", "zeta_a"), "cubic": ("zeta_a", "kappa")}

#: How each dimensionless absorber parameter scales when the structure's natural frequency
#: is omega (1 + d) instead of the omega it was designed for, the absorber's physical
#: parameters (m_a, k_a, c_a, k_3, c_theta, r_0) kept: the field is multiplied by
#: (1 + d) ** exponent (docs/model.md §18.3; tests/test_absorber_study.py derives it with sympy).
MISTUNING = {
    "rotational": {"r_r": 0, "zeta_theta": -1},  # r_0 / D; c_theta / (2 m_n r_0^2 omega)
    "tmd": {"f": -1, "zeta_a": 0},                # omega_a / omega; c_a / (2 m_a omega_a)
    "cubic": {"kappa": -2, "zeta_a": -1},         # k_3 D^2 / (m_a omega^2); c_a / (2 m_a omega)
}

#: rows whose search space holds another row's designs: row -> the nested row (the paper's
#: zeta_theta lies inside rotational_nes's bounds); the better of the two optima is the row's
NESTED = {"rotational_nes": "rotational_nes_paper"}
