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
          start: str = "fixed", classify: bool = True):
    """:func:`vivnes.cases.sweep` of ``design`` over the grid ``U_spec``, from config sections;
    ``classify=False`` skips the regime (and the Lyapunov exponent it needs), about half the cost."""
    from .cases import sweep as _sweep

    U = grid(U_spec)
    base = parameters(physics, run, **design, U=float(U[0]))
    return _sweep(base, U, thresholds(classifier), log=log, start=start, lyapunov=classify,
                  **simulate_options(run))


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


# --- flow-speed grids in reduced velocity, and named variants of the configuration -------

#: Units a flow-speed grid may be given in: m/s, or the reduced velocity U_r = U / (f0 D)
#: with f0 = omega0 / (2 pi) the bare cylinder's natural frequency [Hz].
FLOW_GRID_UNITS = ("m/s", "U_r")


def flow_grid_paths(config: dict) -> list[tuple[str, ...]]:
    """The key paths of every flow-speed grid of the configuration."""
    paths = [("regimes", "scan_U"), ("pso", "fig10_U"), ("hysteresis", "U")]
    paths += [("sweeps", fig, "U") for fig in config.get("sweeps", {})]
    paths += [("maps", name, "U") for name, m in config.get("maps", {}).items() if isinstance(m, dict)]
    return paths


def m_per_s_per_U_r(physics: dict) -> float:
    """Flow speed [m/s] of one unit of reduced velocity: f0 D = omega0 D / (2 pi)."""
    return float(physics["omega0"]) * float(physics["D"]) / (2.0 * np.pi)


def flow_grids_in_m_per_s(config: dict) -> dict:
    """A copy of ``config`` whose flow-speed grids given in reduced velocity
    (``unit: U_r``) are converted to m/s with this configuration's omega0 and D.

    At fixed reduced velocity U scales with D, so a grid in U_r covers the same
    part of the lock-in band whatever the diameter; grids in m/s are left as they are.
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
    return out


def deep_merge(base: dict, override: dict) -> dict:
    """``base`` with ``override``'s keys replacing its own, recursively for dicts."""
    out = dict(base)
    for k, v in override.items():
        out[k] = deep_merge(base[k], v) if isinstance(v, dict) and isinstance(base.get(k), dict) else v
    return out


def variant_configs(config: dict) -> dict[str, dict]:
    """Every named variant (``variants.<name>``) as a whole configuration: the main
    one (without ``variants``) deep-merged with the variant's overrides."""
    base = {k: v for k, v in config.items() if k != "variants"}
    return {name: deep_merge(base, override or {}) for name, override in config.get("variants", {}).items()}


def schema_problems(config: dict, schema_path: str) -> list[str]:
    """JSON-schema violations of ``config``, one message per problem, each naming its key path."""
    import jsonschema
    import yaml

    with open(schema_path) as f:
        schema = yaml.safe_load(f)
    validator = jsonschema.Draft202012Validator(schema)
    return [f"{'.'.join(map(str, e.absolute_path)) or '(top level)'}: {e.message}"
            for e in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))]


def variant_problems(config: dict, schema_path: str) -> list[str]:
    """Every variant checked like the main configuration (schema, then the checks a schema
    cannot state); each message names the key as ``variants.<name>.<key>``."""
    problems = []
    for name, cfg in variant_configs(config).items():
        found = schema_problems(cfg, schema_path) or config_problems(cfg)
        problems += [f"variants.{name}.{p}" for p in found]
    return problems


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
