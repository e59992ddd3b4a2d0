"""Build library objects from plain settings (the sections of ``config.yaml``),
and check a configuration before any job runs.

Knows the layout of the configuration, nothing of Snakemake (but for
:func:`command_line_targets`).  The checks, in the order the Snakefile runs
them: :func:`raw_config_problem` (the file's bytes: UTF-8, no YTE templating,
YAML syntax), :func:`precheck_problems` (every number finite, safe names),
the JSON schema, :func:`config_problems` (everything else), and
:func:`target_problems` (targets the configuration does not make).  Every
message names the key's path (``physics.m``, ``sweeps.fig07.values[1]``).
"""
from __future__ import annotations

import math
import re

import numpy as np

from .params import FIELDS, ParameterError, Parameters, U_at_Omega, check_fields, is_number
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


def swarm_settings(pso: dict, criterion: str) -> dict:
    """Keyword arguments of :func:`vivnes.swarm.run_pso` for one criterion
    (the common settings, then that criterion's ``per_criterion`` overrides)."""
    keys = ("n_particles", "iterations", "c1", "c2", "w", "seed", "bh_strategy")
    out = {k: pso[k] for k in keys}
    out.update(pso.get("per_criterion", {}).get(criterion, {}))
    b = pso["bounds"]
    out["bounds"] = {"m_r": tuple(b["m_r"]), "r_r": tuple(b["r_r"])}
    return out


def config_problems(config: dict) -> list[str]:
    """Checks a JSON schema cannot state, on a config the schema accepted: ordered
    bounds and increasing grids, distinct curve names, the sizes of grids, jobs and
    per-job memory (:func:`size_problems`), and a valid, plausible
    :class:`~vivnes.params.Parameters` for every configured case
    (:func:`case_problems`).  Run :func:`precheck_problems` (NaN, unsafe names)
    before the schema.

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
    for fig, sw in config["sweeps"].items():
        try:
            curve_values(sw, f"sweeps.{fig}")
        except ValueError as exc:
            problems.append(str(exc))
    if problems:  # the checks below assume ordered grids and distinct curves
        return problems
    problems += size_problems(config)
    if problems:  # the cases below would be as many as the points
        return problems
    problems += case_problems(flow_grids_in_m_per_s(config))  # the cases in m/s
    return problems


def sweep_inputs(physics: dict, run: dict, classifier: dict, design: dict, U_spec: dict):
    """The arguments of :func:`vivnes.cases.sweep` for ``design`` over the grid ``U_spec``,
    from config sections: ``(base, U, thresholds, options)``, to be called as
    ``sweep(base, U, thresholds, ..., **options)``.  (This module builds objects and
    calls no integrator, so a job that only reads the configuration does not depend
    on the integrator's code.)"""
    U = grid(U_spec)
    base = parameters(physics, run, **design, U=float(U[0]))
    return base, U, thresholds(classifier), simulate_options(run)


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


def precheck_problems(config) -> list[str]:
    """What must be refused before the schema runs: :func:`finite_problems` (the
    schema lets NaN through) and :func:`name_problems` (names become paths)."""
    return finite_problems(config) + name_problems(config)


# ---- the raw file: before Snakemake reads it ---------------------------------------

#: The marker of Snakemake's YTE templating: a config with it runs Python code when loaded.
YTE_MARKER = "__use_yte__"


def raw_config_problem(path: str) -> str | None:
    """What is wrong with the file ``path`` before it is parsed, as one message, or None
    (also None when the file does not exist: Snakemake says so itself).

    Refused: bytes that are not UTF-8 text, YTE templating (``__use_yte__``: the
    config is data, and a YTE config runs code as it is loaded, even under
    ``snakemake -n``), and YAML syntax errors (with their line)."""
    import yaml

    try:
        with open(path, "rb") as f:
            raw = f.read()
    except FileNotFoundError:
        return None
    except OSError as exc:
        return f"{path}: cannot be read: {exc.strerror or exc}"
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        return (f"{path}: not a UTF-8 text file (byte 0x{raw[exc.start]:02x} at line {line}, "
                f"offset {exc.start}); the config must be YAML text")
    if "\x00" in text:
        return f"{path}: not a text file (it contains NUL bytes); the config must be YAML text"
    if YTE_MARKER in text:
        line = text[:text.index(YTE_MARKER)].count("\n") + 1
        return (f"{path}: line {line}: {YTE_MARKER} (YTE templating, which runs Python code while "
                f"the config is read) is refused: the vivnes config is plain data")
    try:
        yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "unknown line"
        return f"{path}: YAML syntax error at {where}: {getattr(exc, 'problem', exc)}"
    return None


def yaml_problem(path: str) -> str | None:
    """A problem of the raw file ``path`` (see :func:`raw_config_problem`): a YAML
    syntax error with its line, non-UTF-8 bytes, YTE templating; or None."""
    return raw_config_problem(path)


def raw_configs_problems(paths) -> list[str]:
    """:func:`raw_config_problem` of several files (``--configfile`` ones, say)."""
    return [m for m in (raw_config_problem(str(p)) for p in paths) if m]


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


# ---- limits: sizes checked before any job --------------------------------------------

#: Defaults of the optional ``limits`` section of the config.
LIMITS = {"job_memory_gib": 4.0, "jobs": 10_000, "points": 10_000_000}
#: Memory estimate of a batched integration: per design point (it and its locked
#: baseline: arrays, the table and its lists of maxima), per kept maximum, and per
#: recorded step of a full time series (states of both runs, the energies, the table).
BYTES_PER_POINT = 4096
BYTES_PER_PEAK = 96
BYTES_PER_RECORDED_STEP = 512
GIB = 2 ** 30


def limits(config: dict) -> dict:
    return {**LIMITS, **(config.get("limits") or {})}


def job_bytes(points: int, max_peaks: int, recorded_steps: int = 0) -> int:
    """Estimated peak memory [bytes] of one batched integration of ``points`` designs
    (each with its baseline) keeping ``max_peaks`` maxima, and of a full time
    series of ``recorded_steps`` steps."""
    return int(points) * (BYTES_PER_POINT + BYTES_PER_PEAK * int(max_peaks)) \
        + BYTES_PER_RECORDED_STEP * int(recorded_steps)


def recorded_steps(tau_end: float, dt: float) -> int:
    q = tau_end / dt
    return math.ceil(q) + 1 if math.isfinite(q) else 2 ** 62


def _flow_points(f: dict) -> int:
    return {"band": f.get("n", 1), "omega1": 1, "fixed_U": len(f.get("U", []) or [1])}[f["mode"]]


def size_text(b: float) -> str:
    for unit, k in (("TiB", 2 ** 40), ("GiB", 2 ** 30), ("MiB", 2 ** 20)):
        if b >= k:
            return f"{b / k:.3g} {unit}"
    return f"{b / 1024:.3g} KiB"


def job_sizes(config: dict) -> list[tuple[str, int, int, str]]:
    """(job, points of its largest batch, recorded steps, keys that set them) of every
    kind of job the workflow runs."""
    run, pso, maps, basins = config["run"], config["pso"], config["maps"], config["basins"]
    rec = recorded_steps(run["tau_end"], run["dt"])
    out = [("regime_example (full time series)", 1, rec, "run.tau_end / run.dt"),
           ("regime_example (scan)", config["regimes"]["scan_U"]["n"], 0, "regimes.scan_U.n"),
           ("optimum_timeseries (full time series)", 1, rec, "run.tau_end / run.dt")]
    for fig, sw in config["sweeps"].items():
        out.append((f"sweep_curve {fig}", sw["U"]["n"], 0, f"sweeps.{fig}.U.n"))
    n_flow = max(_flow_points(f) for f in pso["flows"].values())
    for c in pso["criteria"]:
        n_part = pso.get("per_criterion", {}).get(c, {}).get("n_particles", pso["n_particles"])
        out.append((f"pso_run {c}", n_part * n_flow, 0,
                    "pso.n_particles x the flow's points (pso.flows.*.n)"))
    ls = pso["landscape"]
    out.append(("pso_landscape", ls["n_m_r"] * ls["n_r_r"] * n_flow, 0,
                "pso.landscape.n_m_r x n_r_r x the flow's points"))
    out.append(("optimum_curve", pso["fig10_U"]["n"], 0, "pso.fig10_U.n"))
    for name in ("rr", "mr"):
        m = maps[name]
        out.append((f"map_chunk {name}", min(maps["points_per_job"], m["values"]["n"] * m["U"]["n"]), 0,
                    "maps.points_per_job"))
    nb = basins["theta0_n"] * basins["theta_dot0"]["n"]
    out.append(("basin_chunk", min(basins["points_per_job"], nb), 0, "basins.points_per_job"))
    out.append(("hysteresis_curve", config["hysteresis"]["U"]["n"], 0, "hysteresis.U.n"))
    return out


def grid_sizes(config: dict) -> list[tuple[str, int, int, str]]:
    """(grid, points, jobs, how) of the sharded grids."""
    maps, basins = config["maps"], config["basins"]
    out = []
    for name in ("rr", "mr"):
        m = maps[name]
        n = m["values"]["n"] * m["U"]["n"]
        out.append((f"maps.{name}", n, -(-n // maps["points_per_job"]),
                    f"maps.{name}.values.n x maps.{name}.U.n = {m['values']['n']} x {m['U']['n']}"
                    f" points in shards of maps.points_per_job = {maps['points_per_job']}"))
    nb = basins["theta0_n"] * basins["theta_dot0"]["n"]
    for case in basins["cases"]:
        out.append((f"basins ({case})", nb, -(-nb // basins["points_per_job"]),
                    f"basins.theta0_n x basins.theta_dot0.n = {basins['theta0_n']} x "
                    f"{basins['theta_dot0']['n']} points in shards of basins.points_per_job = "
                    f"{basins['points_per_job']}"))
    return out


def n_jobs(config: dict) -> int:
    """Number of jobs of ``snakemake all`` from scratch (a close upper estimate)."""
    pso = config["pso"]
    n_curves = sum(len(sw["values"]) for sw in config["sweeps"].values()) + len(pso["criteria"])
    n_flows = len(pso["flows"])
    return (1 + 2 * 5 + 2 * n_curves + len(config["sweeps"]) + 1
            + n_flows * (len(pso["criteria"]) + 1) + 2 * len(pso["criteria"]) + 5
            + sum(j + 2 for _, _, j, _ in grid_sizes(config)) + 1 + 4 + 1 + 4)


def size_problems(config: dict) -> list[str]:
    """Grids, job counts and per-job memory over the limits (``limits.*``), each
    with the estimate and the keys to change."""
    lim = limits(config)
    problems = []
    for grid_name, n, jobs, how in grid_sizes(config):
        if n > lim["points"]:
            problems.append(f"{grid_name}: {how}: {n:,} points; allowed: at most {lim['points']:,} "
                            f"points per grid (limits.points)")
    if not problems:
        total = n_jobs(config)
        if total > lim["jobs"]:
            worst = max(grid_sizes(config), key=lambda g: g[2])
            problems.append(f"the workflow would run {total:,} jobs ({worst[0]}: {worst[2]:,} jobs from "
                            f"{worst[3]}); allowed: at most {lim['jobs']:,} jobs (limits.jobs); raise "
                            f"the points per job or shrink the grid")
    cap = lim["job_memory_gib"] * GIB
    max_peaks = config["run"]["max_peaks"]
    limit = f"allowed: at most {lim['job_memory_gib']:g} GiB per job (limits.job_memory_gib)"
    if job_bytes(1, max_peaks) > cap:  # one point alone is too big: one message
        return problems + [f"run.max_peaks = {max_peaks:,}: one point alone would need about "
                           f"{size_text(job_bytes(1, max_peaks))}; {limit}; lower run.max_peaks"]
    rec = recorded_steps(config["run"]["tau_end"], config["run"]["dt"])
    if job_bytes(1, max_peaks, rec) > cap:
        return problems + [f"run.tau_end / run.dt = {config['run']['tau_end']!r} / {config['run']['dt']!r}: "
                           f"a full time series of {rec:,} steps (Figs 2-6, 9) would need about "
                           f"{size_text(job_bytes(1, max_peaks, rec))}; {limit}; lower run.tau_end or "
                           f"raise run.dt"]
    for job, points, rec, keys in job_sizes(config):
        b = job_bytes(points, max_peaks, rec)
        if b > cap:
            problems.append(f"{job}: would need about {size_text(b)} ({points:,} points x run.max_peaks "
                            f"= {max_peaks:,}); {limit}; lower run.max_peaks or {keys}")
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


def case_problem(config: dict, design: dict[str, tuple[float, str]], plausible: bool = True) -> str | None:
    """Why the Parameters of ``physics`` + ``run`` + ``design`` ({field: (value, key
    path)}) are refused, naming key paths, or None."""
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
    try:
        v = check_fields(values, label)
    except ParameterError as exc:
        return str(exc)
    p = Parameters(**v)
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


def configured_cases(config: dict) -> list[dict[str, tuple[float, str]]]:
    """The designs at the corners of everything the workflow will integrate: every
    regime example, sweep curve, PSO bound, flow, map and basin grid, at the ends of
    its U grid, as {field: (value, key path)}."""
    cases = []
    regimes = {k: v for k, v in config["regimes"].items() if k.startswith("fig")}
    for fig, c in regimes.items():
        d = {k: (c[k], f"regimes.{fig}.{k}") for k in ("m_r", "r_r", "zeta_theta", "U")}
        cases.append(d)
        for u in _ends(config["regimes"]["scan_U"], "regimes.scan_U"):
            cases.append({**d, "U": u})
    for fig, sw in config["sweeps"].items():
        fixed = {k: (v, f"sweeps.{fig}.fixed.{k}") for k, v in sw["fixed"].items()}
        for i, v in enumerate(sw["values"]):
            for u in _ends(sw["U"], f"sweeps.{fig}.U"):
                cases.append({**fixed, sw["vary"]: (v, f"sweeps.{fig}.values[{i}]"), "U": u})
    pso = config["pso"]
    for corner in _corners(pso):
        m_r = corner["m_r"][0]
        for name, f in pso["flows"].items():
            if f["mode"] == "band":
                omegas = [(f[k], f"U (at pso.flows.{name}.{k} = {f[k]:g})") for k in ("Omega_lo", "Omega_hi")]
            elif f["mode"] == "omega1":
                omegas = [(1.0, f"U (at Omega = 1, pso.flows.{name})")]
            else:
                omegas = []
                for i, u in enumerate(f.get("U", [])):
                    cases.append({**corner, "U": (u, f"pso.flows.{name}.U[{i}]")})
            for om, path in omegas:
                try:
                    u = U_at_Omega(om, _physics_only(config), m_r)
                except (ParameterError, ZeroDivisionError, OverflowError, ValueError):
                    continue  # the physics itself is refused by the regime cases
                cases.append({**corner, "U": (u, path)})
        for spec, path in ((pso["fig10_U"], "pso.fig10_U"), (config["hysteresis"]["U"], "hysteresis.U")):
            for u in _ends(spec, path):
                cases.append({**corner, "U": u})
    for name in ("rr", "mr"):
        m = config["maps"][name]
        sw = config["sweeps"][m["like"]]
        fixed = {k: (v, f"sweeps.{m['like']}.fixed.{k}") for k, v in sw["fixed"].items()}
        for val in _ends(m["values"], f"maps.{name}.values"):
            for u in _ends(m["U"], f"maps.{name}.U"):
                cases.append({**fixed, sw["vary"]: val, "U": u})
    b = config["basins"]
    for case in b["cases"]:
        if case in regimes:
            c = regimes[case]
            d = {k: (c[k], f"regimes.{case}.{k}") for k in ("m_r", "r_r", "zeta_theta", "U")}
        else:
            d = {**_corners(pso)[0]}
        for td in _ends(b["theta_dot0"], "basins.theta_dot0"):
            cases.append({**d, "theta_dot0": td})
    acc = config["review"]["accuracy"]
    if regimes:
        fig, c = next(iter(regimes.items()))
        cases.append({**{k: (c[k], f"regimes.{fig}.{k}") for k in ("m_r", "r_r", "zeta_theta", "U")},
                      "dt": (acc["dt_fine"], "review.accuracy.dt_fine")})
    return cases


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


# ---- targets on the command line -----------------------------------------------------


def command_line_targets(argv: list[str] | None = None) -> list[str]:
    """The targets given to the ``snakemake`` command that is running (empty when it
    cannot tell: the API, a job of a cluster run with ``--target-jobs``)."""
    import sys

    argv = sys.argv[1:] if argv is None else argv
    if "--target-jobs" in argv:
        return []
    try:
        from snakemake.cli import get_argument_parser

        args, _ = get_argument_parser().parse_known_args(argv)
    except (Exception, SystemExit):  # not Snakemake's command line
        return []
    return [str(t) for t in (getattr(args, "targets", None) or [])]


def _norm(path: str) -> str:
    import os

    return os.path.normpath(path)


def target_problem(target: str, declared: set[str], config: dict) -> str | None:
    """Why ``target`` (a path under results/) is not something this configuration
    makes, naming the config key that lists what is; None if it is declared."""
    t = _norm(target)
    if t in declared or not t.startswith("results/") or t.startswith(("results/logs/", "results/variants/")):
        return None  # a variant's targets are its module's to judge
    sweeps, pso, basins = config["sweeps"], config["pso"], config["basins"]
    m = re.fullmatch(r"results/data/accuracy/([^/]+)\.parquet", t)
    if m:
        figs = [*sweeps, "fig10"]
        return (f"no such accuracy table {m[1]} (one per bifurcation figure of sweeps, and fig10: "
                f"{', '.join(figs)}; and regimes, optima)")
    m = re.fullmatch(r"results/data/sweeps/([^/]+)/([^/]+)\.parquet", t)
    if m:
        fig, curve = m[1], m[2]
        if fig == "fig10":
            return (f"no such curve {curve} of fig10 in pso.criteria "
                    f"(configured: {', '.join(pso['criteria'])})")
        if fig not in sweeps:
            return f"no such figure {fig} in sweeps (configured: {', '.join([*sweeps, 'fig10'])})"
        names = curve_values(sweeps[fig], f"sweeps.{fig}")
        return f"no such curve {curve} in sweeps.{fig}.values (configured: {', '.join(names)})"
    m = re.fullmatch(r"results/data/(maps|basins)/([^/]+)/chunk([^/]*)\.parquet", t)
    if m:
        kind, name, k = m[1], m[2], m[3]
        names = ["rr", "mr"] if kind == "maps" else list(basins["cases"])
        key = "maps" if kind == "maps" else "basins.cases"
        if name not in names:
            return f"no such {kind[:-1]} {name} in {key} (configured: {', '.join(names)})"
        grid = next(g for g in grid_sizes(config)
                    if g[0] == (f"maps.{name}" if kind == "maps" else f"basins ({name})"))
        return (f"no such shard chunk{k} of {grid[0]}: {grid[3]} make {grid[2]} shards "
                f"(chunk0 .. chunk{grid[2] - 1})")
    m = re.fullmatch(r"results/data/(maps|basins)/([^/]+)\.parquet", t)
    if m:
        names = ["rr", "mr"] if m[1] == "maps" else list(basins["cases"])
        key = "maps" if m[1] == "maps" else "basins.cases"
        return f"no such {m[1][:-1]} {m[2]} in {key} (configured: {', '.join(names)})"
    m = re.fullmatch(r"results/data/regimes/([^/]+)\.parquet", t)
    if m:
        figs = [k for k in config["regimes"] if k.startswith("fig")]
        return f"no such regime example {m[1]} in regimes (configured: {', '.join(figs)})"
    m = re.fullmatch(r"results/data/pso/([^/]+)/([^/]+)\.parquet", t)
    if m:
        if m[1] not in pso["flows"] and m[1] != "band":
            return f"no such flow {m[1]} in pso.flows (configured: {', '.join(pso['flows'])})"
        return (f"no such PSO output {m[2]} of flow {m[1]} (pso.criteria: {', '.join(pso['criteria'])}; "
                f"and landscape)")
    m = re.fullmatch(r"results/(fig[^/]*)\.(pdf|png)", t)
    if m:
        figs = sorted(p[len("results/"):-len(".pdf")] for p in declared
                      if re.fullmatch(r"results/fig[^/]*\.pdf", p))
        return (f"no such figure {m[1]} (configured: {', '.join(figs)}; regimes.figNN and "
                f"sweeps.figNN name them)")
    return f"no such output {target}: not among the outputs of this configuration (see `snakemake -n all`)"


def target_problems(targets, declared, config: dict) -> list[str]:
    """:func:`target_problem` of every target."""
    declared = {_norm(str(p)) for p in declared} | {"results/logs/compile_kernels.done"}
    return [m for m in (target_problem(str(t), declared, config) for t in targets) if m]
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
