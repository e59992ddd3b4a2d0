"""Build library objects from plain settings (the sections of ``config.yaml``).

Knows the layout of the configuration, nothing of Snakemake: the
:class:`~vivnes.model.params.Parameters` of a case, the grids, the swarm settings of a
criterion, the curves of a sweep and the other names the workflow's jobs are
made of, flow-speed grids given in reduced velocity, and the named variants.
The checks of a configuration are in :mod:`vivnes.config.checks`, the sizes of its
jobs in :mod:`vivnes.config.limits`.  This module builds objects and calls no
integrator, so a job that only reads the configuration does not depend on the
integrator's code.
"""
from __future__ import annotations

import math
import re

import numpy as np

from vivnes.model.params import Parameters
from vivnes.analysis.regimes import RegimeThresholds

_SIM_KEYS = ("max_peaks", "blowup_bound", "lyap_d0", "lyap_renorm")


def parameters(physics: dict, run: dict, **design: float) -> Parameters:
    """Parameters from the ``physics`` and ``run`` sections plus the design
    fields (m_r, r_r, zeta_theta, U, ...)."""
    fields = dict(physics)
    fields.update({k: run[k] for k in ("tau_end", "dt", "tau_permanent")})
    fields.update(run.get("initial", {}))
    fields.update(design)
    return Parameters(**{k: float(v) for k, v in fields.items()})


def simulate_options(run: dict) -> dict:
    """Keyword arguments of :func:`vivnes.numerics.integrate.simulate` from the ``run`` section."""
    return {k: run[k] for k in _SIM_KEYS if k in run}


def thresholds(classifier: dict) -> RegimeThresholds:
    return RegimeThresholds(**{k: float(v) for k, v in classifier.items()})


def grid(spec: dict) -> np.ndarray:
    """An evenly spaced grid {start, stop, n}, both ends included."""
    if spec["n"] > 1 and not spec["stop"] > spec["start"]:
        raise ValueError(f"grid: stop ({spec['stop']}) must be greater than start ({spec['start']})")
    return np.linspace(float(spec["start"]), float(spec["stop"]), int(spec["n"]))


def swarm_settings(pso: dict, criterion: str) -> dict:
    """Keyword arguments of :func:`vivnes.study.swarm.run_pso` for one criterion
    (the common settings, then that criterion's ``per_criterion`` overrides)."""
    keys = ("n_particles", "iterations", "c1", "c2", "w", "seed", "bh_strategy")
    out = {k: pso[k] for k in keys}
    out.update(pso.get("per_criterion", {}).get(criterion, {}))
    b = pso["bounds"]
    out["bounds"] = {"m_r": tuple(b["m_r"]), "r_r": tuple(b["r_r"])}
    return out


def sweep_inputs(physics: dict, run: dict, classifier: dict, design: dict, U_spec: dict):
    """The arguments of :func:`vivnes.study.cases.sweep` for ``design`` over the grid ``U_spec``,
    from config sections: ``(base, U, thresholds, options)``, to be called as
    ``sweep(base, U, thresholds, ..., **options)``.  (This module builds objects and
    calls no integrator, so a job that only reads the configuration does not depend
    on the integrator's code.)"""
    U = grid(U_spec)
    base = parameters(physics, run, **design, U=float(U[0]))
    return base, U, thresholds(classifier), simulate_options(run)


def accuracy_options(accuracy: dict) -> dict:
    """Keyword arguments of :func:`vivnes.study.accuracy.compare` from ``review.accuracy``."""
    return {k: accuracy[k] for k in ("dt_fine", "rtol", "atol", "rel_tol", "perturbed_starts",
                                     "perturbation")}


# ---- curves of a sweep --------------------------------------------------------------


def curve_name(vary: str, value: float) -> str:
    """The file name of a curve (without .parquet): the value to 6 significant figures."""
    return f"{vary}={float(value):g}"


def curve_values(sweep_cfg: dict, path: str = "sweeps") -> dict[str, float]:
    """{curve name: configured value} of one ``sweeps.figNN`` section.  The name may
    be rounded, the value is the configured one; two values with one name are
    refused (``ValueError`` naming both keys)."""
    out: dict[str, float] = {}
    where: dict[str, int] = {}
    for i, v in enumerate(sweep_cfg["values"]):
        name = curve_name(sweep_cfg["vary"], v)
        if name in out:
            raise ValueError(f"{path}.values[{where[name]}] = {out[name]!r} and {path}.values[{i}] = "
                             f"{v!r} are one curve (both named {name}); allowed: values that differ "
                             f"in their first 6 significant figures")
        out[name], where[name] = float(v), i
    return out


def curve_value(config: dict, fig: str, vary: str, value: str) -> float:
    """The configured value of the curve named ``{vary}={value}`` of ``sweeps.{fig}``."""
    sw = config["sweeps"].get(fig)
    if sw is None:
        raise ValueError(f"no such figure {fig} in sweeps (configured: {', '.join(config['sweeps'])})")
    names = curve_values(sw, f"sweeps.{fig}")
    name = f"{vary}={value}"
    if name not in names:
        raise ValueError(f"no such curve {name} in sweeps.{fig}.values (configured: {', '.join(names)})")
    return names[name]


# ---- the names the workflow's jobs are made of ---------------------------------------


def regime_cases(config: dict) -> list[str]:
    """The regime examples (``regimes.figNN``), in their configured order."""
    return [k for k in config["regimes"] if k.startswith("fig")]


def curve_stems(config: dict, fig: str) -> list[str]:
    """The curves of one bifurcation figure: one per swept value (its name may be
    rounded, see :func:`curve_values`), or one per PSO criterion (fig10)."""
    if fig == "fig10":
        return list(config["pso"]["criteria"])
    return list(curve_values(config["sweeps"][fig]))


def map_names(config: dict) -> list[str]:
    """The regime maps (every ``maps`` entry but ``points_per_job``)."""
    return [k for k in config["maps"] if k != "points_per_job"]


# --- flow-speed grids in reduced velocity, and named variants of the configuration -------


def flow_grid_paths(config: dict) -> list[tuple[str, ...]]:
    """The key paths of every flow-speed grid of the configuration."""
    paths = [("regimes", "scan_U"), ("pso", "fig10_U"), ("hysteresis", "U"), ("frequency", "U")]
    paths += [("sweeps", fig, "U") for fig in config.get("sweeps", {})]
    paths += [("maps", name, "U") for name, m in config.get("maps", {}).items() if isinstance(m, dict)]
    return paths


def m_per_s_per_U_r(physics: dict) -> float:
    """Flow speed [m/s] of one unit of reduced velocity: f0 D = omega0 D / (2 pi)."""
    return float(physics["omega0"]) * float(physics["D"]) / (2.0 * np.pi)


def flow_speeds_in_m_per_s(config: dict) -> dict:
    """A copy of ``config`` whose flow speeds given in reduced velocity are in m/s,
    converted with this configuration's omega0 and D: the grids with ``unit: U_r``, and
    the regime examples given as ``U_r`` instead of ``U`` (``regimes.figNN.U_r``).

    At fixed reduced velocity U scales with D, so a grid or an example in U_r sits at the
    same place in the lock-in band whatever the diameter (a D variant inherits it so);
    speeds in m/s are left as they are.
    """
    import copy

    out = copy.deepcopy(config)
    factor = m_per_s_per_U_r(out["physics"])
    for path in flow_grid_paths(out):
        parent = out
        for key in path[:-1]:
            parent = parent[key]
        g = parent[path[-1]]
        if g.pop("unit", "m/s") == "U_r":
            g["start"], g["stop"] = g["start"] * factor, g["stop"] * factor
    for fig in regime_cases(out):
        case = out["regimes"][fig]
        if "U_r" in case:
            case["U"] = case.pop("U_r") * factor
    return out


def deep_merge(base: dict, override: dict) -> dict:
    """``base`` with ``override``'s keys replacing its own, recursively for dicts."""
    out = dict(base)
    for k, v in override.items():
        out[k] = deep_merge(base[k], v) if isinstance(v, dict) and isinstance(base.get(k), dict) else v
    return out


def variant_configs(config: dict) -> dict[str, dict]:
    """Every named variant (``variants.<name>``) as a whole configuration: the main
    one (without ``variants``) deep-merged with the variant's overrides.  Give it the
    configuration as written (flow speeds in their own units): each variant converts its
    reduced velocities with its own D, so what is checked is what is built.

    A regime example's ``U`` and ``U_r`` are alternatives: a variant that gives one
    replaces the other it inherits (a D variant gives its examples in U_r)."""
    base = {k: v for k, v in config.items() if k != "variants"}
    out = {}
    for name, override in config.get("variants", {}).items():
        cfg = deep_merge(base, override or {})
        for fig, case in ((override or {}).get("regimes") or {}).items():
            for given, other in (("U", "U_r"), ("U_r", "U")):
                if isinstance(case, dict) and given in case and other not in case:
                    cfg["regimes"][fig].pop(other, None)
        out[name] = cfg
    return out


def lyapunov_windows(start: float, stop: float, width: float) -> list[tuple[float, float]]:
    """Consecutive windows [start, start + width], ..., ending at ``stop`` [tau], for the
    finite-time Lyapunov exponents (``review.lyapunov.windows``)."""
    n = int(round((stop - start) / width))
    if n < 1 or not math.isclose(start + n * width, stop):
        raise ValueError(f"stop - start ({stop} - {start}) must be a positive whole multiple of width "
                         f"({width}); allowed: stop = start + n width, n >= 1")
    return [(start + i * width, start + (i + 1) * width) for i in range(n)]


def lyapunov_settings(lyapunov: dict, run: dict) -> dict:
    """``review.lyapunov`` with its null windows resolved from the ``run`` section:
    the check over [tau_permanent, tau_end], and nine windows as long as the permanent
    regime from tau_permanent on (1000-2000, ..., 9000-10000 at the paper's settings)."""
    out = dict(lyapunov)
    start = float(run["tau_permanent"])
    width = float(run["tau_end"]) - start
    if out["check_window"] is None:
        out["check_window"] = [start, start + width]
    if out["windows"] is None:
        out["windows"] = {"start": start, "stop": start + 9 * width, "width": width}
    return out


#: How every variant's module name begins (and no other module's the workflow loads).
VARIANT_PREFIX = "variant_"


def variant_module(name: str) -> str:
    """The module (and rule-name prefix) the workflow builds the variant ``name`` in: its name
    with every character that is not a letter, digit or ``_`` replaced by ``_``, between
    :data:`VARIANT_PREFIX` and ``_``."""
    return VARIANT_PREFIX + re.sub(r"\W", "_", name) + "_"
