"""The sizes of a configuration's jobs, checked before any job runs: the memory of
one batched integration, the points of the sharded grids, and the number of jobs
of ``snakemake all``.

The shard jobs of the grids are counted here, before the workflow expands a file
name per shard; the exact job count is read from the parsed rules
(:mod:`vivnes.pipeline.jobplan`).  The limits are the optional ``limits`` section of the
config (defaults :data:`LIMITS`); ``python -m vivnes simulate`` uses the memory
model too.
"""
from __future__ import annotations

import math

from vivnes.model.absorbers import OPTIMISED, ROWS
from vivnes.config.shards import n_shards
from vivnes.config.settings import lyapunov_settings, map_names, regime_cases

#: Defaults of the optional ``limits`` section of the config.  ``step_rate``: design-point
#: RK4 steps per CPU second of a whole build (each with its share of the locked baseline,
#: the summary, the swarm and the job's start-up): the default build's 2.1e9 steps over
#: its 382 CPU s on a 2-core AMD EPYC (AVX2) VM (docs/performance.md, "Runtime estimate").
LIMITS = {"job_memory_gib": 4.0, "jobs": 10_000, "points": 10_000_000, "max_hours": 48.0,
          "step_rate": 5.5e6}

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
    for name in map_names(config):
        m = maps[name]
        out.append((f"map_chunk {name}", min(maps["points_per_job"], m["values"]["n"] * m["U"]["n"]), 0,
                    "maps.points_per_job"))
    nb = basins["theta0_n"] * basins["theta_dot0"]["n"]
    out.append(("basin_chunk", min(basins["points_per_job"], nb), 0, "basins.points_per_job"))
    out.append(("hysteresis_curve", config["hysteresis"]["U"]["n"], 0, "hysteresis.U.n"))
    ab = config.get("absorbers")
    if ab:  # the absorber study (`snakemake absorbers`): its grid check and its evaluation
        band = _flow_points(pso["flows"]["band"])
        out.append(("absorbers_optimise (landscape)", ab["landscape_n"] ** 2 * band, 0,
                    "absorbers.landscape_n^2 x pso.flows.band.n"))
        cases = len(ROWS) * len(ab["m_r"]) * (1 + len(ab["detune"]))
        out.append(("absorbers_evaluate", cases * max(band, ab["wide"]["n"]), 0,
                    "absorbers.m_r, absorbers.detune and absorbers.wide.n"))
    cyl = config.get("cylinders")
    if cyl:  # the design chart (`snakemake cylinders`): a cell's grid check, over its lock-in band
        out.append(("design_cell (landscape)", cyl["landscape_n"] ** 2 * cyl["band_n"], 0,
                    "cylinders.landscape_n^2 x cylinders.band_n"))
    return out


def _swarm(pso: dict, criterion: str, key: str) -> int:
    return pso.get("per_criterion", {}).get(criterion, {}).get(key, pso[key])


def job_integrations(config: dict) -> list[tuple[str, float, str]]:
    """(jobs, design points integrated, keys that set them) of each kind of job of
    ``snakemake all``, in integrations of ``run.tau_end / run.dt`` steps of a design point
    and its locked baseline (a longer or smaller one counts as its share of that)."""
    pso, maps, basins = config["pso"], config["maps"], config["basins"]
    n_flow = sum(_flow_points(f) for f in pso["flows"].values())
    swarms = sum(_swarm(pso, c, "n_particles") * _swarm(pso, c, "iterations") for c in pso["criteria"])
    ls = pso["landscape"]
    out = [("regime_example", len(regime_cases(config)) * (config["regimes"]["scan_U"]["n"] + 1),
            "regimes.scan_U.n x the regime examples"),
           ("sweep_curve", sum(sw["U"]["n"] * len(sw["values"]) for sw in config["sweeps"].values()),
            "sweeps.*.U.n x sweeps.*.values"),
           ("pso_run", swarms * n_flow, "pso.n_particles x pso.iterations x the flows' points (pso.flows)"),
           ("pso_landscape", ls["n_m_r"] * ls["n_r_r"] * n_flow,
            "pso.landscape.n_m_r x n_r_r x the flows' points"),
           ("optimum_curve", pso["fig10_U"]["n"] * len(pso["criteria"]), "pso.fig10_U.n x pso.criteria"),
           ("map_chunk", sum(maps[m]["values"]["n"] * maps[m]["U"]["n"] for m in map_names(config)),
            "maps.*.values.n x maps.*.U.n"),
           ("basin_chunk", basins["theta0_n"] * basins["theta_dot0"]["n"] * len(basins["cases"]),
            "basins.theta0_n x basins.theta_dot0.n x basins.cases"),
           ("hysteresis_curve", 2 * config["hysteresis"]["U"]["n"], "hysteresis.U.n"),
           ("frequency_curve", (1 + len(pso["criteria"])) * config["frequency"]["U"]["n"], "frequency.U.n"),
           ("lyapunov_check", lyapunov_integrations(config),
            "review.lyapunov.check_window, windows.stop, cases, ensemble, check_members, map_sample")]
    g = config.get("griffin")
    if g:  # bare cylinders (4 states against a design point's 6 + its baseline's 4), run griffin.tau_end
        n = len(g["m_star"]) * g["alpha"]["n"] * g["U_r"]["n"] * (1 + len(g["wakes"]))
        out.append(("griffin_sweep", n * 0.4 * g["tau_end"] / config["run"]["tau_end"],
                    "griffin.m_star x griffin.alpha.n x griffin.U_r.n x the wakes, at griffin.tau_end"))
    return out


def chaotic_cases(config: dict, cases) -> list[str]:
    """The regime examples among ``cases`` (names of ``regimes``) whose regime is chaotic, in
    order (names the section lacks are left out)."""
    regimes = config.get("regimes", {})
    return [k for k in cases if isinstance(regimes.get(k), dict) and regimes[k].get("regime") == "chaotic"]


#: CPU of one run of each Lyapunov method over the same tau, in RK4 runs (the kernel, 1):
#: the tangent-linear equations along RK4 and along DOP853, at the review's tolerances
#: (rtol 1e-10, atol 1e-12), on the chaotic regime example (Fig 6), medians of three
#: (docs/performance.md, "Runtime estimate").
LYAPUNOV_COST = {"kernel": 1.0, "rk4_tangent": 6.0, "dop853_tangent": 23.0}


def lyapunov_integrations(config: dict) -> float:
    """The ``lyapunov_check`` job's integrations (:func:`vivnes.numerics.lyapunov.review_table`),
    each run from tau 0 to its window's end, counted as that end over ``run.tau_end`` times its
    method's cost (:data:`LYAPUNOV_COST`): every case over the check window by the three
    methods, each chaotic case's ``check_members`` nearby starts by the kernel and DOP853, and
    to ``windows.stop`` each chaotic case and its ``ensemble`` starts and ``map_sample`` points
    of each map by the kernel, the chaotic cases by DOP853 too with ``dop853_windows``."""
    L = lyapunov_settings(config["review"]["lyapunov"], config["run"])
    T, c = float(config["run"]["tau_end"]), LYAPUNOV_COST
    chaotic = len(chaotic_cases(config, L["cases"]))
    check = (len(L["cases"]) * sum(c.values())
             + chaotic * L["check_members"] * (c["kernel"] + c["dop853_tangent"]))
    windows = (chaotic * (1 + L["ensemble"]) + L["map_sample"] * len(map_names(config))
               + (chaotic * c["dop853_tangent"] if L["dop853_windows"] else 0.0))
    return check * float(L["check_window"][1]) / T + windows * float(L["windows"]["stop"]) / T


def runtime_estimate(config: dict) -> tuple[float, list[tuple[str, float, str]]]:
    """Estimated CPU hours of ``snakemake all`` from scratch: the design points each
    kind of job integrates, times ``run.tau_end / run.dt`` steps, over ``limits.step_rate``;
    and (job, hours, keys) of each kind, largest first."""
    rate, steps = limits(config)["step_rate"], recorded_steps(config["run"]["tau_end"], config["run"]["dt"])
    parts = sorted(((job, n * steps / rate / 3600.0, keys) for job, n, keys in job_integrations(config)),
                   key=lambda p: -p[1])
    return sum(p[1] for p in parts), parts


def design_cell_integrations(config: dict, paper: bool = False) -> float:
    """Design points one ``design_cell`` job (one cylinder of the chart, ``snakemake
    cylinders``) integrates, in integrations of ``run.tau_end / run.dt`` steps: its bare sweep
    (``cylinders.U_r.n``, at a bare cylinder's 0.4 weight), at each budget ``cylinders.m_r``
    and swarm seed each optimised row's swarm (``n_particles x iterations`` over
    ``cylinders.band_n`` points) and landscape (``landscape_n`` per free field), then every row
    on the nominal and mistuned structures over both bands, the wide range and Omega = 1.  With
    ``paper`` (the paper's cell), the same again with the absorber study's swarm (``pso``, its seed
    added to ``cylinders.seeds``) and landscape (``absorbers.landscape_n``) over ``pso.flows.band``.
    An upper bound: the swarm's revisits are not integrated again."""
    cyl, pso = config["cylinders"], config["pso"]
    seeds = cyl.get("seeds", [pso["seed"]])
    study = {k: pso[k] for k in ("n_particles", "iterations")}
    paper_band = _flow_points(pso["flows"]["band"])
    wide = _flow_points(config["absorbers"]["wide"]) + 1
    structures = len(ROWS) * (1 + len(cyl["detune"]))
    evaluation = structures * (cyl["band_n"] + wide + paper_band + wide)

    def per_budget(swarm, n_seeds, band, n):
        return sum(n_seeds * swarm["n_particles"] * swarm["iterations"] * band
                   + n ** len(ROWS[r].free) * band for r in OPTIMISED) + evaluation

    total = per_budget({**study, **cyl["swarm"]}, len(seeds), cyl["band_n"], cyl["landscape_n"])
    if paper:
        n_seeds = len({int(pso["seed"]), *(int(s) for s in seeds)})
        total += per_budget(study, n_seeds, paper_band, config["absorbers"]["landscape_n"])
    return cyl["U_r"]["n"] * 0.4 + len(cyl["m_r"]) * total


def design_cell_minutes(config: dict, headroom: float = 1.0, floor: int = 10, paper: bool = False) -> int:
    """The ``runtime`` [min] to ask for one ``design_cell`` job (the SLURM profile's
    allocation): :func:`design_cell_integrations` (``paper``: the paper's cell's) at
    ``limits.step_rate``, times ``headroom``, and at least ``floor`` minutes.  The estimate is
    itself an upper bound (a default cell used about a fifth of it: docs/model.md §20.7)."""
    steps = recorded_steps(config["run"]["tau_end"], config["run"]["dt"])
    seconds = design_cell_integrations(config, paper) * steps / limits(config)["step_rate"]
    return max(floor, math.ceil(headroom * seconds / 60.0))


def _hours_text(h: float) -> str:
    return f"{h:.3g} h" if h >= 1 else f"{h * 60:.3g} min"


def runtime_text(config: dict) -> str:
    """One line: the estimate and the two kinds of job that make most of it, with their keys."""
    total, parts = runtime_estimate(config)
    top = "; ".join(f"{job} {_hours_text(h)} ({keys})" for job, h, keys in parts[:2])
    return (f"about {_hours_text(total)} of CPU for `snakemake all` from scratch at "
            f"limits.step_rate = {limits(config)['step_rate']:.3g} steps/s (mostly {top})")


def runtime_note(config: dict) -> str | None:
    """The estimate, for a build estimated over an hour of CPU; None otherwise."""
    return f"vivnes: {runtime_text(config)}" if runtime_estimate(config)[0] > 1.0 else None


def runtime_problems(config: dict) -> list[str]:
    """A build estimated past ``limits.max_hours`` of CPU, refused with the keys to change."""
    total, _ = runtime_estimate(config)
    max_hours = limits(config)["max_hours"]
    if total <= max_hours:
        return []
    return [f"the workflow would take {runtime_text(config)}; allowed: at most {max_hours:g} h "
            f"(limits.max_hours); shrink those grids or swarms, or raise limits.max_hours"]


def map_shards(config: dict, name: str) -> int:
    """The shard jobs of the regime map ``maps.<name>``."""
    m, maps = config["maps"][name], config["maps"]
    return n_shards(m["values"]["n"] * m["U"]["n"], maps["points_per_job"])


def basin_shards(config: dict) -> int:
    """The shard jobs of each basin grid (every ``basins.cases`` entry has one)."""
    b = config["basins"]
    return n_shards(b["theta0_n"] * b["theta_dot0"]["n"], b["points_per_job"])


def grid_sizes(config: dict) -> list[tuple[str, int, int, str]]:
    """(grid, points, jobs, how) of the sharded grids."""
    maps, basins = config["maps"], config["basins"]
    out = []
    for name in map_names(config):
        m = maps[name]
        out.append((f"maps.{name}", m["values"]["n"] * m["U"]["n"], map_shards(config, name),
                    f"maps.{name}.values.n x maps.{name}.U.n = {m['values']['n']} x {m['U']['n']}"
                    f" points in shards of maps.points_per_job = {maps['points_per_job']}"))
    nb = basins["theta0_n"] * basins["theta_dot0"]["n"]
    for case in basins["cases"]:
        out.append((f"basins ({case})", nb, basin_shards(config),
                    f"basins.theta0_n x basins.theta_dot0.n = {basins['theta0_n']} x "
                    f"{basins['theta_dot0']['n']} points in shards of basins.points_per_job = "
                    f"{basins['points_per_job']}"))
    return out


def worst_grid(config: dict) -> tuple[str, int, int, str] | None:
    """The entry of :func:`grid_sizes` with the most shard jobs (None without grids)."""
    return max(grid_sizes(config), key=lambda g: g[2], default=None)


def grid_jobs(config: dict) -> int:
    """The shard jobs of every sharded grid together: a floor of the job count, known
    before the workflow expands a file name per shard (the exact count is the rules',
    :func:`vivnes.pipeline.jobplan.planned_jobs`)."""
    return sum(g[2] for g in grid_sizes(config))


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
        problems = runtime_problems(config)
    if not problems:
        total = grid_jobs(config)
        if total > lim["jobs"]:
            worst = worst_grid(config)
            problems.append(f"the workflow would run at least {total:,} jobs ({worst[0]}: {worst[2]:,} jobs "
                            f"from {worst[3]}); allowed: at most {lim['jobs']:,} jobs (limits.jobs); raise "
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
