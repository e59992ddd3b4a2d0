"""Check a configuration before any job runs.

The checks, in the order the Snakefile runs them: :func:`vivnes.config.rawconfig.raw_config_problem`
(the file's bytes and YAML nodes), :func:`precheck_problems` (every number finite, safe
names, variant names, a regime example's one flow speed), the JSON schema
(:func:`schema_problems`), :func:`config_problems`
(everything else: ordered grids, distinct curves, the sizes of
:mod:`vivnes.config.limits`, a valid and plausible case everywhere) and
:func:`variant_problems` (every variant, likewise); the targets the configuration does
not make, and the exact job count, are checked against the parsed rules
(:mod:`vivnes.pipeline.refused_targets`, :mod:`vivnes.pipeline.jobplan`).
:mod:`vivnes.pipeline.checkmemo` runs the checks that read only the configuration once
per configuration.  Every message names the key's path
(``physics.m``, ``sweeps.fig07.values[1]``).  Knows nothing of Snakemake.
"""
from __future__ import annotations

import functools
import math
import re

import numpy as np

from vivnes.model.absorbers import ROWS
from vivnes.config.limits import chaotic_cases, size_problems
from vivnes.model.params import FIELDS, ParameterError, Parameters, U_at_Omega, check_fields, is_number
from vivnes.analysis.robustness import TABLE_COLUMNS
from vivnes.analysis.design_chart import PAPER, m_star_value
from vivnes.analysis.griffin import CRITICAL_MASS, grid_cylinder
from vivnes.model.stepbound import OVERRIDE_KEY, dt_bound, within_bound
from vivnes.config.settings import (
    curve_values,
    grid,
    lyapunov_windows,
    m_per_s_per_U_r,
    flow_speeds_in_m_per_s,
    map_names,
    regime_cases,
    variant_configs,
    variant_module,
)


def _grid_problem(path: str, g: dict) -> list[str]:
    if not g["stop"] > g["start"]:
        return [f"{path}: stop ({g['stop']}) must be greater than start ({g['start']})"]
    return []


#: The design fields of a bifurcation curve: ``sweeps.figNN`` varies one, ``fixed`` gives the others.
DESIGN_FIELDS = ("m_r", "r_r", "zeta_theta")


def _sweep_problems(config: dict) -> list[str]:
    problems = _grid_problem("regimes.scan_U", config["regimes"]["scan_U"])
    for fig, sw in config["sweeps"].items():
        problems += _grid_problem(f"sweeps.{fig}.U", sw["U"])
        if sw["vary"] in sw["fixed"]:
            problems.append(f"sweeps.{fig}.fixed: must not contain the varied key {sw['vary']!r}")
        missing = [f for f in DESIGN_FIELDS if f != sw["vary"] and f not in sw["fixed"]]
        if missing:
            problems.append(f"sweeps.{fig}.fixed: {', '.join(missing)} missing; allowed: fixed gives each of "
                            f"{', '.join(f for f in DESIGN_FIELDS if f != sw['vary'])} (all but the varied "
                            f"{sw['vary']}), so that no curve takes a default of the library's")
        if sw["vary"] == "r_r" and min(sw["values"]) <= 0:
            problems.append(f"sweeps.{fig}.values: r_r must be > 0")
    return problems


def _flow_problems(name: str, f: dict) -> list[str]:
    if f["mode"] == "band":
        if not ("Omega_lo" in f and "Omega_hi" in f and "n" in f):
            return [f"pso.flows.{name}: a band needs Omega_lo, Omega_hi and n"]
        if not f["Omega_lo"] < f["Omega_hi"]:
            return [f"pso.flows.{name}: Omega_lo ({f['Omega_lo']}) must be below "
                    f"Omega_hi ({f['Omega_hi']})"]
    if f["mode"] == "fixed_U" and not f.get("U"):
        return [f"pso.flows.{name}: mode fixed_U needs a list U"]
    return []


def _pso_problems(pso: dict) -> list[str]:
    problems = [f"pso.bounds.{name}: low ({lo}) must be below high ({hi})"
                for name, (lo, hi) in pso["bounds"].items() if not lo < hi]
    for name, f in pso["flows"].items():
        problems += _flow_problems(name, f)
    return problems + _grid_problem("pso.fig10_U", pso["fig10_U"])


def _beyond_problems(config: dict) -> list[str]:
    problems = []
    for name in map_names(config):
        problems += _grid_problem(f"maps.{name}.U", config["maps"][name]["U"])
        problems += _grid_problem(f"maps.{name}.values", config["maps"][name]["values"])
    problems += _grid_problem("hysteresis.U", config["hysteresis"]["U"])
    problems += _grid_problem("frequency.U", config["frequency"]["U"])
    criteria = config["pso"]["criteria"]
    named = [("frequency.baseline_of", config["frequency"]["baseline_of"], ""),
             ("hysteresis.criterion", config["hysteresis"]["criterion"], "")]
    named += [(f"basins.cases[{i}]", case.removesuffix("_optimum"), f"{case}: the optimum of ")
              for i, case in enumerate(config["basins"]["cases"]) if case.endswith("_optimum")]
    problems += [f"{path}: {what}{c} is not one of pso.criteria ({', '.join(criteria)})"
                 for path, c, what in named if c not in criteria]
    td = config["basins"]["theta_dot0"]
    if td["n"] > 1:
        problems += _grid_problem("basins.theta_dot0", td)
    problems += basins_initial_problems(config["basins"], config["run"]["initial"])
    return problems


#: Two mistunings closer than this are one (and one this close to 0 is the nominal structure).
DETUNE_RESOLUTION = 1e-6


def _detune_problems(detune, key: str = "absorbers.detune", zero: bool = True) -> list[str]:
    """``absorbers.detune`` (or ``cylinders.detune``, ``key``): values at least
    :data:`DETUNE_RESOLUTION` apart, and none that close to 0 but (if ``zero``) 0 itself (the
    nominal structure, always in the study; the chart refuses 0 too)."""
    problems, d = [], [float(x) for x in detune]
    allowed = f"0 or |d| >= {DETUNE_RESOLUTION:g}" if zero else f"|d| >= {DETUNE_RESOLUTION:g}"
    for j, b in enumerate(d):
        if (b != 0.0 or not zero) and abs(b) < DETUNE_RESOLUTION:
            problems.append(f"{key}[{j}] = {detune[j]!r} is the nominal structure (|d| < "
                            f"{DETUNE_RESOLUTION:g}), which the study always includes; allowed: {allowed}")
        for i, a in enumerate(d[:j]):
            if abs(a - b) < DETUNE_RESOLUTION:
                problems.append(f"{key}[{i}] and {key}[{j}] are one mistuning "
                                f"({detune[i]!r} and {detune[j]!r}); allowed: values at least "
                                f"{DETUNE_RESOLUTION:g} apart")
                break
    return problems


def absorber_problems(config: dict) -> list[str]:
    """The absorber study (``absorbers``, docs/model.md §17): ordered bounds, distinct mass
    ratios, a wide range that holds the band, the figure's m_r among the study's."""
    ab, band = config["absorbers"], config["pso"]["flows"]["band"]
    problems = [f"absorbers.bounds.{row}.{name}: low ({lo}) must be below high ({hi})"
                for row, b in ab["bounds"].items() for name, (lo, hi) in b.items() if not lo < hi]
    names = {}
    for i, m in enumerate(ab["m_r"]):
        if f"{float(m):g}" in names:
            problems.append(f"absorbers.m_r[{names[f'{float(m):g}']}] and absorbers.m_r[{i}] are one "
                            f"mass ratio ({float(m):g}); allowed: values distinct to 6 significant figures")
        names.setdefault(f"{float(m):g}", i)
    problems += _detune_problems(ab["detune"])
    w = ab["wide"]
    if not w["Omega_lo"] < w["Omega_hi"]:
        problems.append(f"absorbers.wide: Omega_lo ({w['Omega_lo']}) must be below "
                        f"Omega_hi ({w['Omega_hi']})")
    elif band["mode"] == "band" and not (w["Omega_lo"] <= band["Omega_lo"]
                                         and w["Omega_hi"] >= band["Omega_hi"]):
        problems.append(f"absorbers.wide = Omega {w['Omega_lo']}-{w['Omega_hi']} must hold the band "
                        f"pso.flows.band = Omega {band['Omega_lo']}-{band['Omega_hi']}")
    if band["mode"] != "band":
        problems.append(f"pso.flows.band.mode = {band['mode']!r}: the absorber study judges over a band "
                        f"(mode band)")
    if not any(math.isclose(float(m), float(ab["figure_m_r"]), rel_tol=1e-9) for m in ab["m_r"]):
        problems.append(f"absorbers.figure_m_r = {ab['figure_m_r']!r} is not one of absorbers.m_r "
                        f"{list(ab['m_r'])}")
    return problems


def _absorber_cases(config: dict) -> list[dict]:
    """Each absorber's bounds (``log10_kappa``: kappa) at each of the study's m_r, at the
    ends of the wide range."""
    ab, cases = config["absorbers"], []
    for i, m in enumerate(ab["m_r"]):
        ends = _flow_speeds(config, "band", {**ab["wide"], "mode": "band"}, float(m))
        ends = [(u, path.replace("pso.flows.band", "absorbers.wide")) for u, path in ends]
        for row, b in ab["bounds"].items():
            for j in (0, 1):
                d = {"m_r": (m, f"absorbers.m_r[{i}]"),
                     "absorber": (ROWS[row].absorber, f"absorbers.bounds.{row}")}
                for name, pair in b.items():
                    v = 10.0 ** pair[j] if name.startswith("log10_") else pair[j]
                    d[name.removeprefix("log10_")] = (v, f"absorbers.bounds.{row}.{name}[{j}]")
                if row == "rotational_nes_paper":
                    d["zeta_theta"] = (config["pso"]["zeta_theta"], "pso.zeta_theta")
                cases += [{**d, "U": u} for u in ends]
    return cases


def basins_initial_problems(basins: dict, initial: dict) -> list[str]:
    """The basins grid must hold the paper's initial state (``run.initial``'s theta0 [rad]
    and theta_dot0 [rad per unit tau]), so that one of its cells is the paper's run: one
    message per grid that misses it (an unordered theta_dot0 grid is another check's)."""
    problems = []
    td = basins["theta_dot0"]
    ordered = td["n"] == 1 or td["stop"] > td["start"]
    if ordered and not np.isclose(grid(td), initial["theta_dot0"], rtol=0.0, atol=1e-9).any():
        problems.append(f"basins.theta_dot0: the grid misses the paper's initial theta'(0) = "
                        f"{initial['theta_dot0']:g} (run.initial.theta_dot0); take n odd and start = -stop")
    n = basins["theta0_n"]
    k = n * (initial["theta0"] % (2 * np.pi)) / (2 * np.pi)
    if abs(k - round(k)) > 1e-9 * n:
        problems.append(f"basins.theta0_n: {n} even steps of [0, 2 pi) miss the paper's initial theta(0) = "
                        f"{initial['theta0']:.6g} (run.initial.theta0); pi/2 needs a multiple of 4")
    return problems


def _run_problems(run: dict) -> list[str]:
    problems = []
    if not run["tau_end"] > run["tau_permanent"]:
        problems.append(f"run.tau_end ({run['tau_end']}) must be greater than run.tau_permanent "
                        f"({run['tau_permanent']})")
    if run["dt"] > run["tau_end"] - run["tau_permanent"]:
        problems.append(f"run.dt ({run['dt']}) must not exceed run.tau_end - run.tau_permanent "
                        f"({run['tau_end'] - run['tau_permanent']:g}), the permanent regime")
    return problems


def review_problems(config: dict) -> list[str]:
    """``review``: the accuracy check's finer RK4 step below ``run.dt``, the Lyapunov check's
    window ordered, its finite-time windows a whole number of widths (as the job cuts them:
    :func:`vivnes.config.settings.lyapunov_windows`), a chaotic regime example among its cases."""
    problems, dt = [], config["run"]["dt"]
    dt_fine = config["review"]["accuracy"]["dt_fine"]
    if not dt_fine < dt:
        problems.append(f"review.accuracy.dt_fine ({dt_fine}) must be below run.dt ({dt}): it is the "
                        f"accuracy check's finer RK4 step; allowed: 0 < dt_fine < run.dt (run.dt / 4 = "
                        f"{dt / 4:g}, say)")
    L = config["review"]["lyapunov"]
    if L["check_window"] is not None and not L["check_window"][1] > L["check_window"][0]:
        a, b = L["check_window"]
        problems.append(f"review.lyapunov.check_window = [{a}, {b}]: the end must be above the start; "
                        f"allowed: [a, b] with 0 <= a < b [tau], or null ([run.tau_permanent, run.tau_end])")
    if L["windows"] is not None:
        try:
            lyapunov_windows(**L["windows"])
        except ValueError as exc:
            problems.append(f"review.lyapunov.windows: {exc}")
    if not chaotic_cases(config, L["cases"]):
        problems.append(f"review.lyapunov.cases = [{', '.join(L['cases'])}] holds no regime example whose "
                        f"regimes.<name>.regime is chaotic; allowed: at least one (the claim \"the chaos "
                        f"persists\" follows it)")
    return problems


def _curve_problems(config: dict) -> list[str]:
    problems = []
    for fig, sw in config["sweeps"].items():
        try:
            curve_values(sw, f"sweeps.{fig}")
        except ValueError as exc:
            problems.append(str(exc))
    return problems


def griffin_problems(config: dict) -> list[str]:
    """The Griffin-plot study (``griffin``, docs/model.md §20): increasing grids, distinct mass
    ratios, a permanent regime inside the run; names the key and what is allowed."""
    g = config["griffin"]
    problems = _grid_problem("griffin.alpha", g["alpha"]) + _grid_problem("griffin.U_r", g["U_r"])
    names = {}
    for i, m in enumerate(g["m_star"]):
        if f"{float(m):g}" in names:
            problems.append(f"griffin.m_star[{names[f'{float(m):g}']}] and griffin.m_star[{i}] are one mass "
                            f"ratio ({float(m):g}); allowed: values distinct to 6 significant figures")
        names.setdefault(f"{float(m):g}", i)
    c = config["cylinders"]
    problems += _grid_problem("cylinders.U_r", c["U_r"])
    ph = config["physics"]
    m_stars = [m_star_value(v, ph["m"], ph["rho"], ph["D"]) for v in c["m_star"]]
    problems += [
        f"cylinders.m_star[{i}] = paper is physics' cylinder, m* = m / (rho pi D^2 / 4) = {v:g} "
        f"(physics.m = {ph['m']}, physics.rho = {ph['rho']}, physics.D = {ph['D']}); allowed: "
        f"m* above {CRITICAL_MASS} (Govardhan & Williamson's critical mass), as for a number"
        for i, (entry, v) in enumerate(zip(c["m_star"], m_stars)) if entry == PAPER and not v > CRITICAL_MASS
    ]
    for key, values in (("m_star", m_stars), ("zeta", c["zeta"]), ("m_r", c["m_r"])):
        seen = {}
        for i, v in enumerate(values):
            if f"{float(v):g}" in seen:
                problems.append(f"cylinders.{key}[{seen[f'{float(v):g}']}] and cylinders.{key}[{i}] are one "
                                f"value ({float(v):g}); allowed: values distinct to 6 significant figures")
            seen.setdefault(f"{float(v):g}", i)
    if not any(abs(float(m) - float(c["pareto_m_r"])) <= 1e-9 * float(m) for m in c["m_r"]):
        problems.append(f"cylinders.pareto_m_r ({c['pareto_m_r']}) is not one of cylinders.m_r "
                        f"({', '.join(f'{float(m):g}' for m in c['m_r'])}); allowed: one of them")
    problems += _detune_problems(c["detune"], "cylinders.detune", zero=False)
    problems += [f"griffin.wakes.{name}: a name ending in _curves is the file of wake "
                 f"{name.removesuffix('_curves')}'s curves (results/data/griffin/{name}.parquet); "
                 f"allowed: a name not ending in _curves" for name in g["wakes"] if name.endswith("_curves")]
    if not g["tau_permanent"] < g["tau_end"]:
        problems.append(f"griffin.tau_permanent ({g['tau_permanent']}) must be below griffin.tau_end "
                        f"({g['tau_end']})")
    return problems


def config_problems(config: dict) -> list[str]:
    """Checks a JSON schema cannot state, on a config the schema accepted: ordered
    bounds and increasing grids, distinct curve names, the sizes of grids, jobs and
    per-job memory (:func:`vivnes.config.limits.size_problems`), and a valid, plausible
    :class:`~vivnes.model.params.Parameters` for every configured case
    (:func:`case_problems`).  Run :func:`precheck_problems` (NaN, unsafe names)
    before the schema.

    Returns one message per problem, each naming the key's path in the YAML.
    """
    problems = (_sweep_problems(config) + _pso_problems(config["pso"]) + _beyond_problems(config)
                + _run_problems(config["run"]) + review_problems(config) + _curve_problems(config)
                + absorber_problems(config) + griffin_problems(config))
    if problems:  # the checks below assume ordered grids and distinct curves
        return problems
    problems = size_problems(config)
    if problems:  # the cases below would be as many as the points
        return problems
    in_m_per_s = flow_speeds_in_m_per_s(config)  # the cases in m/s
    # then run.dt against the RK4 bound of every case (docs/model.md §7.5)
    return case_problems(in_m_per_s) or step_problems(in_m_per_s)


# ---- every number finite ----------------------------------------------------------


def key_path(parts) -> str:
    """``physics.m``, ``sweeps.fig07.values[1]``: a key's path in the YAML."""
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def finite_problems(config) -> list[str]:
    """Every non-finite number (NaN, +-inf: YAML's ``.nan``, ``.inf``) anywhere in
    ``config``, by its key path.  JSON Schema bounds never reject NaN (every
    comparison with NaN is false), so this runs before the schema."""
    problems = []

    def walk(x, parts):
        if isinstance(x, dict):
            for k, v in x.items():
                walk(v, [*parts, str(k)])
        elif isinstance(x, (list, tuple)):
            for i, v in enumerate(x):
                walk(v, [*parts, i])
        elif is_number(x) and not isinstance(x, int):
            if not math.isfinite(float(x)):
                problems.append(f"{key_path(parts)}: must be a finite number, got {x!r}")

    walk(config, [])
    return problems


#: A name that becomes part of a file path (flows, criteria, cases): no "/", no leading dot.
SAFE_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


def name_problems(config) -> list[str]:
    """Names that become file names (``pso.flows``, ``pso.criteria``, ``basins.cases``)
    that are not safe names."""
    problems = []
    pso = config.get("pso") if isinstance(config, dict) else None
    named = []
    if isinstance(pso, dict):
        if isinstance(pso.get("flows"), dict):
            named += [("pso.flows", k) for k in pso["flows"]]
        if isinstance(pso.get("criteria"), list):
            named += [(f"pso.criteria[{i}]", k) for i, k in enumerate(pso["criteria"])]
    basins = config.get("basins") if isinstance(config, dict) else None
    if isinstance(basins, dict) and isinstance(basins.get("cases"), list):
        named += [(f"basins.cases[{i}]", k) for i, k in enumerate(basins["cases"])]
    for path, name in named:
        if not (isinstance(name, str) and SAFE_NAME.match(name)):
            problems.append(f"{path}: {name!r} is not a safe name; allowed: letters, digits and _ . - "
                            f"(not first: . -), pattern {SAFE_NAME.pattern}")
    return problems


#: Names no variant may take: the robustness table's own columns and the main run's.
RESERVED_VARIANT_NAMES = ("main", *TABLE_COLUMNS)


def variant_name_problems(config) -> list[str]:
    """Variant names (``variants.<name>``) that would collide or break a path: not a
    string (YAML reads ``off:``, ``0.05:``, ``~:`` as other types), not folder-safe, a
    reserved word of the robustness table, or one Snakemake module name for two
    variants (``D-0.05`` and ``D_0.05``); and a ``variants:`` inside a variant (a
    variant has no variants of its own)."""
    variants = config.get("variants") if isinstance(config, dict) else None
    if not isinstance(variants, dict):
        return []
    problems, modules = [], {}
    for name, override in variants.items():
        if not isinstance(name, str) or not SAFE_NAME.match(name):
            problems.append(f"variants: {name!r} ({type(name).__name__}) is not a variant name; allowed: "
                            f"a string of letters, digits and _ . - (not first: . -); quote it in the YAML")
            continue
        if name in RESERVED_VARIANT_NAMES:
            problems.append(f"variants.{name}: {name!r} is reserved (a column of the robustness table); "
                            f"reserved: {', '.join(RESERVED_VARIANT_NAMES)}")
        module = variant_module(name)
        if module in modules:
            problems.append(f"variants.{name}: one module name ({module}) with variants.{modules[module]}; "
                            f"names must differ in more than their punctuation")
        modules.setdefault(module, name)
        if isinstance(override, dict) and "variants" in override:
            problems.append(f"variants.{name}.variants: a variant cannot have variants of its own; "
                            f"name each as a variant of the main configuration")
    return problems


def regime_speed_problems(config) -> list[str]:
    """A regime example (``regimes.figNN``) gives its flow speed once: ``U`` [m/s] or
    ``U_r`` (reduced velocity, converted with the configuration's own D)."""
    regimes = config.get("regimes") if isinstance(config, dict) else None
    if not isinstance(regimes, dict):
        return []
    problems = []
    for fig, case in regimes.items():
        if not (isinstance(case, dict) and str(fig).startswith("fig")):
            continue
        given = [k for k in ("U", "U_r") if k in case]
        if len(given) != 1:
            problems.append(f"regimes.{fig}: give the flow speed as U (m/s) or as U_r (reduced velocity), "
                            f"exactly one; got {' and '.join(given) or 'neither'}")
    return problems


def precheck_problems(config) -> list[str]:
    """What must be refused before the schema runs: :func:`finite_problems` (the
    schema lets NaN through), :func:`name_problems` (names become paths),
    :func:`variant_name_problems` and :func:`regime_speed_problems`."""
    return (finite_problems(config) + name_problems(config) + variant_name_problems(config)
            + regime_speed_problems(config))


# ---- the schema, and every variant ---------------------------------------------------


def load_schema(schema_path: str) -> dict:
    """The JSON schema in the YAML file ``schema_path``: one object for every caller in
    the process that reads the same text, which reads it and never modifies it (tested).

    Parsed once per process and text: a Snakemake run checks the main configuration and
    every variant against it, and parsing it each time was about an eighth of a no-op
    rerun (docs/performance.md)."""
    with open(schema_path, "rb") as f:
        return _parsed_yaml(f.read())


@functools.lru_cache(maxsize=4)
def _parsed_yaml(text: bytes) -> dict:
    """The data of the YAML document ``text`` (libyaml's safe loader where PyYAML has it:
    a tenth of the pure-Python loader's time on the schema)."""
    import yaml

    return yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))


def schema_problems(config: dict, schema_path: str) -> list[str]:
    """JSON-schema violations of ``config``, one line per problem: the key's dotted path
    and what is allowed there (never the schema itself)."""
    import jsonschema

    schema = load_schema(schema_path)
    validator = jsonschema.Draft202012Validator(schema)
    out = []
    for e in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path))):
        msg = e.message if len(e.message) <= 300 else e.message[:297] + "..."
        if e.validator in ("anyOf", "oneOf"):  # "... is not valid under any of the given schemas"
            msg += "; allowed: " + " or ".join(_described(s) for s in e.validator_value)
        out.append(f"{key_path(e.absolute_path) or '(top level)'}: {msg}")
    return out


def _described(schema: dict) -> str:
    """A schema alternative in words, for a refused value of an ``anyOf``: ``paper``, a number
    above 0.54, ..."""
    if "const" in schema:
        return repr(schema["const"]) if not isinstance(schema["const"], str) else schema["const"]
    if "enum" in schema:
        return "one of " + ", ".join(map(str, schema["enum"]))
    kind = {"number": "a number", "integer": "an integer", "string": "a string", "boolean": "true or false",
            "array": "a list", "object": "a mapping", "null": "null"}.get(schema.get("type"), "a value")
    bounds = [f"{w} {schema[k]:g}" for k, w in (("exclusiveMinimum", "above"), ("minimum", "at least"),
                                                 ("exclusiveMaximum", "below"), ("maximum", "at most"))
              if isinstance(schema.get(k), (int, float))]
    return " ".join([kind, " and ".join(bounds)]).strip()


#: The configuration's sections: a key path in a message starts with one of them.
_SECTION = re.compile(r"(?<![\w.\[])(physics|run|classifier|regimes|sweeps|pso|maps|basins|hysteresis|"
                      r"frequency|review|plot|absorbers|griffin|cylinders)(?=[.\[ :]|$)")


def variant_problems(config: dict, schema_path: str) -> list[str]:
    """Every variant checked like the main configuration (schema, then the checks a schema
    cannot state), built as the workflow builds it (:func:`vivnes.config.settings.variant_configs`
    of the configuration as written); every key path in a message is named as
    ``variants.<name>.<key>``."""
    configured = config.get("variants") or {}
    problems = [f"{section}.variants[{i}] = {v!r} is not a configured variant; allowed: "
                f"{sorted(configured) or 'none (no variants: configured)'}"
                for section in ("absorbers", "cylinders")
                for i, v in enumerate(config[section].get("variants", [])) if v not in configured]
    for name, cfg in variant_configs(config).items():
        found = schema_problems(cfg, schema_path) or config_problems(cfg)
        for p in found:
            named, n = _SECTION.subn(lambda m: f"variants.{name}.{m[1]}", p)
            problems.append(named if n else f"variants.{name}: {p.removeprefix('(top level): ')}")
    return problems


# ---- every configured case: a valid, plausible Parameters ---------------------------


#: Most flow speed per step: Omega * dt <= 2 pi, i.e. at least one RK4 step per
#: shedding period (beyond it the scheme cannot follow the forcing; it blows up
#: well before: Omega dt ~ 2.8).
MAX_OMEGA_DT = 2 * math.pi


def _labels(config: dict) -> dict[str, str]:
    lab = {k: f"physics.{k}" for k in config["physics"]}
    lab.update({k: f"run.{k}" for k in ("tau_end", "dt", "tau_permanent")})
    lab.update({k: f"run.initial.{k}" for k in config["run"].get("initial", {})})
    return lab


def _case_parameters(config: dict, design: dict[str, tuple[float, str]]):
    """The Parameters of ``physics`` + ``run`` + ``design`` ({field: (value, key path)}; an
    absorber's name too), and the key path of each field; ``ParameterError`` naming the key
    path of a refused field."""
    physics, run = config["physics"], config["run"]
    values = {f: getattr(Parameters, f) for f in FIELDS}  # class defaults
    values.update(physics)
    values.update({k: run[k] for k in ("tau_end", "dt", "tau_permanent")})
    values.update(run.get("initial", {}))
    lab = _labels(config)
    for f, (v, path) in design.items():
        values[f] = v
        lab[f] = path
    label = lambda f: lab.get(f, f"{f} (default)")  # noqa: E731
    return Parameters(**check_fields(values, label)), label


def case_problem(config: dict, design: dict[str, tuple[float, str]], plausible: bool = True) -> str | None:
    """Why the Parameters of ``physics`` + ``run`` + ``design`` ({field: (value, key
    path)}) are refused, naming key paths, or None."""
    try:
        p, label = _case_parameters(config, design)
    except ParameterError as exc:
        return str(exc)
    if plausible and p.Omega * p.dt > MAX_OMEGA_DT:
        U_max = U_at_Omega(MAX_OMEGA_DT / p.dt, p)
        return (f"{label('U')} = {p.U!r} m/s is implausible: Omega = {p.Omega:.4g} at {label('dt')} = "
                f"{p.dt!r} is fewer than one RK4 step per shedding period (Omega dt = "
                f"{p.Omega * p.dt:.3g} > 2 pi); allowed: U <= {U_max:.4g} m/s for this design")
    return None


def _corners(pso: dict) -> list[dict[str, tuple[float, str]]]:
    b = pso["bounds"]
    return [{"m_r": (b["m_r"][i], f"pso.bounds.m_r[{i}]"), "r_r": (b["r_r"][j], f"pso.bounds.r_r[{j}]"),
             "zeta_theta": (pso["zeta_theta"], "pso.zeta_theta")} for i in (0, 1) for j in (0, 1)]


def _ends(spec: dict, path: str):
    return [(spec["start"], f"{path}.start"), (spec["stop"], f"{path}.stop")]


def _regime_design(config: dict, fig: str) -> dict[str, tuple[float, str]]:
    c = config["regimes"][fig]
    return {k: (c[k], f"regimes.{fig}.{k}") for k in ("m_r", "r_r", "zeta_theta", "U")}


def _regime_cases(config: dict) -> list[dict]:
    cases = []
    for fig in regime_cases(config):
        d = _regime_design(config, fig)
        cases.append(d)
        cases += [{**d, "U": u} for u in _ends(config["regimes"]["scan_U"], "regimes.scan_U")]
    return cases


def _sweep_cases(config: dict) -> list[dict]:
    cases = []
    for fig, sw in config["sweeps"].items():
        fixed = {k: (v, f"sweeps.{fig}.fixed.{k}") for k, v in sw["fixed"].items()}
        for i, v in enumerate(sw["values"]):
            for u in _ends(sw["U"], f"sweeps.{fig}.U"):
                cases.append({**fixed, sw["vary"]: (v, f"sweeps.{fig}.values[{i}]"), "U": u})
    return cases


def _flow_speeds(config: dict, name: str, f: dict, m_r: float) -> list[tuple[float, str]]:
    """The ends of the flow ``pso.flows.<name>`` as (U [m/s], key path), at mass ratio ``m_r``."""
    if f["mode"] == "fixed_U":
        return [(u, f"pso.flows.{name}.U[{i}]") for i, u in enumerate(f.get("U", []))]
    if f["mode"] == "band":
        omegas = [(f[k], f"U (at pso.flows.{name}.{k} = {f[k]:g})") for k in ("Omega_lo", "Omega_hi")]
    else:
        omegas = [(1.0, f"U (at Omega = 1, pso.flows.{name})")]
    out = []
    for om, path in omegas:
        try:
            out.append((U_at_Omega(om, _physics_only(config), m_r), path))
        except (ParameterError, ZeroDivisionError, OverflowError, ValueError):
            continue  # the physics itself is refused by the regime cases
    return out


def _pso_cases(config: dict) -> list[dict]:
    pso, cases = config["pso"], []
    grids = ((pso["fig10_U"], "pso.fig10_U"), (config["hysteresis"]["U"], "hysteresis.U"),
             (config["frequency"]["U"], "frequency.U"))
    for corner in _corners(pso):
        for name, f in pso["flows"].items():
            cases += [{**corner, "U": u} for u in _flow_speeds(config, name, f, corner["m_r"][0])]
        cases += [{**corner, "U": u} for spec, path in grids for u in _ends(spec, path)]
    return cases


def _map_cases(config: dict) -> list[dict]:
    cases = []
    for name in map_names(config):
        m = config["maps"][name]
        sw = config["sweeps"][m["like"]]
        fixed = {k: (v, f"sweeps.{m['like']}.fixed.{k}") for k, v in sw["fixed"].items()}
        for val in _ends(m["values"], f"maps.{name}.values"):
            cases += [{**fixed, sw["vary"]: val, "U": u} for u in _ends(m["U"], f"maps.{name}.U")]
    return cases


def _basin_cases(config: dict) -> list[dict]:
    b, cases = config["basins"], []
    for case in b["cases"]:
        d = _regime_design(config, case) if case in regime_cases(config) else {**_corners(config["pso"])[0]}
        cases += [{**d, "theta_dot0": td} for td in _ends(b["theta_dot0"], "basins.theta_dot0")]
    return cases


def _accuracy_cases(config: dict) -> list[dict]:
    """The first regime example at the accuracy check's fine step."""
    figs = regime_cases(config)
    dt_fine = (config["review"]["accuracy"]["dt_fine"], "review.accuracy.dt_fine")
    return [{**_regime_design(config, figs[0]), "dt": dt_fine}] if figs else []


def _griffin_cases(config: dict) -> list[dict]:
    """The Griffin study's bare cylinders (no absorber, as :func:`vivnes.study.griffin.cells`
    makes them) at the lightest and heaviest m*, the ends of its alpha and U_r grids, under
    each wake (its run's length, ``griffin.tau_end``, is :func:`griffin_problems`' to check)."""
    g, ph = config["griffin"], config["physics"]
    wakes = [((ph["lam"], "physics.lam"), (ph["A0"], "physics.A0"))]
    wakes += [((w["lam"], f"griffin.wakes.{name}.lam"), (w["A0"], f"griffin.wakes.{name}.A0"))
              for name, w in g["wakes"].items()]
    bare = {"m_r": (0.0, "griffin (a bare cylinder)")}
    U_r = [(float(u) * m_per_s_per_U_r(ph), path) for u, path in _ends(g["U_r"], "griffin.U_r")]
    cases = []
    by_mass = sorted(range(len(g["m_star"])), key=lambda k: float(g["m_star"][k]))
    for i in sorted({by_mass[0], by_mass[-1]}):
        for alpha, a_path in _ends(g["alpha"], "griffin.alpha"):
            c = grid_cylinder(g["m_star"][i], alpha, g["C_A"], g["fluids"], g["water_below_m_star"],
                              float(ph["D"]))
            cell = {"m": (c["m"], f"griffin.m_star[{i}]"),
                    "rho": (c["rho"], f"griffin.fluids.{c['fluid']}.rho"),
                    "zeta": (c["zeta"], f"{a_path} / (griffin.m_star[{i}] + griffin.C_A)")}
            cases += [{**bare, **cell, "lam": lam, "A0": A0, "U": U} for lam, A0 in wakes for U in U_r]
    return cases


def _cylinder_cases(config: dict) -> list[dict]:
    """The design chart's bare cylinders (as :func:`vivnes.study.design.chart_cells` makes them)
    at the lightest and heaviest m*, the smallest and largest zeta, and the ends of its U_r grid;
    the absorbers on them are the absorber study's rows, whose bounds :func:`_absorber_cases` holds."""
    c, g, ph = config["cylinders"], config["griffin"], config["physics"]
    m_stars = [m_star_value(v, ph["m"], ph["rho"], ph["D"]) for v in c["m_star"]]
    by_mass = sorted(range(len(m_stars)), key=lambda k: m_stars[k])
    by_zeta = sorted(range(len(c["zeta"])), key=lambda k: float(c["zeta"][k]))
    U_r = [(float(u) * m_per_s_per_U_r(ph), path) for u, path in _ends(c["U_r"], "cylinders.U_r")]
    cases = []
    for i in sorted({by_mass[0], by_mass[-1]}):
        for j in sorted({by_zeta[0], by_zeta[-1]}):
            z = float(c["zeta"][j])
            if c["m_star"][i] == PAPER:
                m, rho = (ph["m"], "physics.m"), (ph["rho"], "physics.rho")
            else:
                cyl = grid_cylinder(m_stars[i], (m_stars[i] + g["C_A"]) * z, g["C_A"], g["fluids"],
                                    g["water_below_m_star"], float(ph["D"]))
                m = (cyl["m"], f"cylinders.m_star[{i}]")
                rho = (cyl["rho"], f"griffin.fluids.{cyl['fluid']}.rho")
            cell = {"m_r": (0.0, "cylinders (a bare cylinder)"), "m": m, "rho": rho,
                    "zeta": (z, f"cylinders.zeta[{j}]")}
            cases += [{**cell, "U": U} for U in U_r]
    return cases


def configured_cases(config: dict) -> list[dict[str, tuple[float, str]]]:
    """The designs at the corners of everything the workflow will integrate: every
    regime example, sweep curve, PSO bound, flow, map and basin grid, at the ends of
    its U grid, and the Griffin study's and the design chart's cylinders, as {field: (value, key
    path)}."""
    return (_regime_cases(config) + _sweep_cases(config) + _pso_cases(config) + _map_cases(config)
            + _basin_cases(config) + _accuracy_cases(config) + _absorber_cases(config)
            + _griffin_cases(config) + _cylinder_cases(config))


def _physics_only(config: dict) -> Parameters:
    return Parameters(**{k: float(v) for k, v in config["physics"].items()})


def case_problems(config: dict, most: int = 10) -> list[str]:
    """:func:`case_problem` of every :func:`configured_cases`, each message once (at
    most ``most`` of them).  The physics and run sections are checked first, on
    their own: a problem there is one message, not one per case."""
    base = case_problem(config, {f: (getattr(Parameters, f), f"{f} (any design)")
                                 for f in ("m_r", "r_r", "zeta_theta", "U")}, plausible=False)
    if base:
        return [base]
    seen, out = set(), []
    for d in configured_cases(config):
        m = case_problem(config, d, plausible="dt" not in d)
        if m and m not in seen:
            seen.add(m)
            out.append(m)
    if len(out) > most:
        out = out[:most] + [f"... and {len(out) - most} more"]
    return out


def step_problems(config: dict) -> list[str]:
    """``run.dt`` against :func:`vivnes.model.stepbound.dt_bound` of every configured case
    (:func:`configured_cases`, flow speeds in m/s) at
    ``review.accuracy.rel_tol``: one message naming the key, the bound, the case that sets
    it and the override, or none (none either under ``run.dt_override: true``)."""
    run = config["run"]
    if run.get("dt_override", False):
        return []
    rel_tol = config["review"]["accuracy"]["rel_tol"]
    worst = None
    for case in configured_cases(config):
        if "dt" in case:  # the review's own finer step
            continue
        try:
            p = _case_parameters(config, case)[0]
        except ParameterError:
            continue  # refused by the case checks
        if within_bound(p, run["dt"], rel_tol):
            continue
        bound, why = dt_bound(p, rel_tol)
        if worst is None or bound < worst[0]:
            worst = (bound, why, ", ".join(path for _, path in case.values()))
    if worst is None:
        return []
    bound, why, where = worst
    return [f"run.dt = {run['dt']!r} is past the RK4 accuracy bound dtau <= {bound:.3g}, set by {why} "
            f"at {where} (review.accuracy.rel_tol = {rel_tol:g}; docs/model.md §7.5); allowed: run.dt <= "
            f"{bound:.3g}, or {OVERRIDE_KEY}: true to run with it anyway (the claims report then says so)"]
