"""Build library objects from plain settings (the sections of ``config.yaml``).

Knows the layout of the configuration's ``physics``, ``run`` and
``classifier`` sections, nothing of Snakemake.
"""
from __future__ import annotations

import numpy as np

from .params import Parameters
from .regimes import RegimeThresholds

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
    """Keyword arguments of :func:`vivnes.integrate.simulate` from the ``run`` section."""
    return {k: run[k] for k in _SIM_KEYS if k in run}


def thresholds(classifier: dict) -> RegimeThresholds:
    return RegimeThresholds(**{k: float(v) for k, v in classifier.items()})


def grid(spec: dict) -> np.ndarray:
    """An evenly spaced grid {start, stop, n}, both ends included."""
    if spec["n"] > 1 and not spec["stop"] > spec["start"]:
        raise ValueError(f"grid: stop ({spec['stop']}) must be greater than start ({spec['start']})")
    return np.linspace(float(spec["start"]), float(spec["stop"]), int(spec["n"]))


def flow(spec: dict):
    """A :class:`vivnes.optimize.Flow` from one entry of ``pso.flows``."""
    from .optimize import Flow

    spec = dict(spec)
    if "U" in spec:
        spec["U"] = tuple(float(u) for u in spec["U"])
    return Flow(**spec)


def swarm_settings(pso: dict, criterion: str) -> dict:
    """Keyword arguments of :func:`vivnes.optimize.run_pso` for one criterion
    (the common settings, then that criterion's ``per_criterion`` overrides)."""
    keys = ("n_particles", "iterations", "c1", "c2", "w", "seed", "bh_strategy")
    out = {k: pso[k] for k in keys}
    out.update(pso.get("per_criterion", {}).get(criterion, {}))
    b = pso["bounds"]
    out["bounds"] = {"m_r": tuple(b["m_r"]), "r_r": tuple(b["r_r"])}
    return out


def config_problems(config: dict) -> list[str]:
    """Checks a JSON schema cannot state: ordered bounds and increasing grids.

    Returns one message per problem, each naming the key's path in the YAML.
    """
    problems = []

    def grid_ok(path, g):
        if not g["stop"] > g["start"]:
            problems.append(f"{path}: stop ({g['stop']}) must be greater than start ({g['start']})")

    grid_ok("regimes.scan_U", config["regimes"]["scan_U"])
    for fig, sw in config["sweeps"].items():
        grid_ok(f"sweeps.{fig}.U", sw["U"])
        if sw["vary"] in sw["fixed"]:
            problems.append(f"sweeps.{fig}.fixed: must not contain the varied key {sw['vary']!r}")
        if sw["vary"] == "r_r" and min(sw["values"]) <= 0:
            problems.append(f"sweeps.{fig}.values: r_r must be > 0")
    pso = config["pso"]
    for name, (lo, hi) in pso["bounds"].items():
        if not lo < hi:
            problems.append(f"pso.bounds.{name}: low ({lo}) must be below high ({hi})")
    for name, f in pso["flows"].items():
        if f["mode"] == "band":
            if not ("Omega_lo" in f and "Omega_hi" in f and "n" in f):
                problems.append(f"pso.flows.{name}: a band needs Omega_lo, Omega_hi and n")
            elif not f["Omega_lo"] < f["Omega_hi"]:
                problems.append(f"pso.flows.{name}: Omega_lo ({f['Omega_lo']}) must be below "
                                f"Omega_hi ({f['Omega_hi']})")
        if f["mode"] == "fixed_U" and not f.get("U"):
            problems.append(f"pso.flows.{name}: mode fixed_U needs a list U")
    grid_ok("pso.fig10_U", pso["fig10_U"])
    for name in ("rr", "mr"):
        grid_ok(f"maps.{name}.U", config["maps"][name]["U"])
        grid_ok(f"maps.{name}.values", config["maps"][name]["values"])
    grid_ok("hysteresis.U", config["hysteresis"]["U"])
    td = config["basins"]["theta_dot0"]
    if td["n"] > 1 and not td["stop"] > td["start"]:
        problems.append(f"basins.theta_dot0: stop ({td['stop']}) must be greater than start ({td['start']})")
    run = config["run"]
    if not run["tau_end"] > run["tau_permanent"]:
        problems.append(f"run.tau_end ({run['tau_end']}) must be greater than run.tau_permanent "
                        f"({run['tau_permanent']})")
    if run["dt"] > run["tau_end"] - run["tau_permanent"]:
        problems.append("run.dt must not exceed run.tau_end - run.tau_permanent")
    return problems


def sweep(physics: dict, run: dict, classifier: dict, design: dict, U_spec: dict, log=None,
          start: str = "fixed"):
    """:func:`vivnes.cases.sweep` of ``design`` over the grid ``U_spec``, from config sections."""
    from .cases import sweep as _sweep

    U = grid(U_spec)
    base = parameters(physics, run, **design, U=float(U[0]))
    return _sweep(base, U, thresholds(classifier), log=log, start=start, **simulate_options(run))


def yaml_problem(path: str) -> str | None:
    """A YAML syntax error in the file ``path`` as one message with its line, or None."""
    import yaml

    try:
        with open(path) as f:
            yaml.safe_load(f)
    except FileNotFoundError:
        return None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "unknown line"
        return f"{path}: YAML syntax error at {where}: {getattr(exc, 'problem', exc)}"
    return None


def accuracy_options(accuracy: dict) -> dict:
    """Keyword arguments of :func:`vivnes.accuracy.compare` from ``review.accuracy``."""
    return {k: accuracy[k] for k in ("dt_fine", "rtol", "atol", "rel_tol")}
