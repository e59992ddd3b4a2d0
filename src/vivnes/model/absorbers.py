"""The absorbers compared at equal mass (docs/model.md §17): the study's rows (which absorber,
which design fields the swarm searches), Den Hartog's classical tuning of a TMD, and how each
absorber's dimensionless parameters scale on a mistuned structure.  Plain Python: the
workflow's own process reads the rows (its rules, checks and job counts), and so do the table
and figure jobs; the optimisation and evaluation that run the integrators are
:mod:`vivnes.study.absorbers`."""
from __future__ import annotations

import math
from dataclasses import dataclass

#: The prefix of a design field the swarm searches in log10 (``log10_kappa``).
LOG10 = "log10_"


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
#: (1 + d) ** exponent (docs/model.md §17.3; tests/test_absorber_study.py derives it with sympy).
MISTUNING = {
    "rotational": {"r_r": 0, "zeta_theta": -1},  # r_0 / D; c_theta / (2 m_n r_0^2 omega)
    "tmd": {"f": -1, "zeta_a": 0},                # omega_a / omega; c_a / (2 m_a omega_a)
    "cubic": {"kappa": -2, "zeta_a": -1},         # k_3 D^2 / (m_a omega^2); c_a / (2 m_a omega)
}


def den_hartog(m_r: float) -> dict[str, float]:
    """Den Hartog's tuning of a TMD of mass ratio mu = m_r, in this model's groups [-].

    Den Hartog: omega_a = omega_p / (1 + mu), omega_p = sqrt(k / m) the primary without the
    absorber, and zeta_a = sqrt(3 mu / (8 (1 + mu)^3)).  This model's f is omega_a / omega,
    omega = omega_p / sqrt(1 + mu) (docs/model.md §6.2), so f = 1 / sqrt(1 + mu); zeta_a is
    defined on omega_a as Den Hartog's is (docs/model.md §16.2).
    """
    mu = float(m_r)
    return {"f": 1.0 / math.sqrt(1.0 + mu), "zeta_a": math.sqrt(3.0 * mu / (8.0 * (1.0 + mu) ** 3))}


def mistuned(design: dict[str, float], absorber: str, detune: float) -> dict[str, float]:
    """The dimensionless fields of ``design`` (an ``absorber``'s, by name) on a structure
    whose natural frequency is omega (1 + ``detune``), the absorber's physical parameters
    kept (:data:`MISTUNING`)."""
    scale = MISTUNING[absorber]
    s = 1.0 + float(detune)
    if not s > 0:
        raise ValueError(f"detune = {detune!r}: the structure's frequency omega (1 + detune) must be > 0")
    return {k: float(v) * s ** scale[k] for k, v in design.items()}


#: rows whose search space holds another row's designs: row -> the nested row (the paper's
#: zeta_theta lies inside rotational_nes's bounds); the better of the two optima is the row's
NESTED = {"rotational_nes": "rotational_nes_paper"}
