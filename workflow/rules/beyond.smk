# Beyond the paper: regime maps (sharded), continuation sweeps (hysteresis), basins of attraction.
MAPS = config["maps"]
BASINS = config["basins"]
HYST = config["hysteresis"]
BEYOND_OUTPUTS = [
    "results/fig_regime_map_rr.pdf",
    "results/fig_regime_map_mr.pdf",
    "results/fig_hysteresis.pdf",
    "results/fig_basins.pdf",
]


def map_spec(name):
    """The map's grid and its fixed design fields (taken from the sweep it is 'like')."""
    m = MAPS[name]
    sw = config["sweeps"][m["like"]]
    return {"vary": sw["vary"], "values": m["values"], "U": m["U"], "fixed": sw["fixed"]}


def map_chunks(name):
    m = MAPS[name]
    n = m["values"]["n"] * m["U"]["n"]
    k = -(-n // MAPS["points_per_job"])
    return [f"results/data/maps/{name}/chunk{i}.parquet" for i in range(k)]


def basin_chunks(case):
    n = BASINS["theta0_n"] * BASINS["theta_dot0"]["n"]
    k = -(-n // BASINS["points_per_job"])
    return [f"results/data/basins/{case}/chunk{i}.parquet" for i in range(k)]


def basin_design(case):
    if case.endswith("_optimum"):
        return {"optimum": case[: -len("_optimum")]}
    c = config["regimes"][case]
    return {"m_r": c["m_r"], "r_r": c["r_r"], "zeta_theta": c["zeta_theta"], "U": c["U"]}


rule map_chunk:
    """One shard of a regime map."""
    input:
        lib=LIB,
        kernels="results/logs/compile_kernels.done",
    output:
        "results/data/maps/{map}/chunk{k}.parquet",
    wildcard_constraints:
        map="rr|mr",
        k="[0-9]+",
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        points=lambda w: {"kind": "map", **map_spec(w.map)},
        size=MAPS["points_per_job"],
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    log:
        "results/logs/map_chunk/{map}/chunk{k}.log",
    script:
        "../scripts/points_chunk.py"


rule basin_chunk:
    """One shard of a basin-of-attraction grid."""
    input:
        optima=lambda w: "results/tables/pso_optima.csv" if w.case.endswith("_optimum") else [],
        lib=LIB,
        kernels="results/logs/compile_kernels.done",
    output:
        "results/data/basins/{case}/chunk{k}.parquet",
    wildcard_constraints:
        k="[0-9]+",
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        points=lambda w: {"kind": "basin", "theta0_n": BASINS["theta0_n"],
                          "theta_dot0": BASINS["theta_dot0"], "design": basin_design(w.case),
                          "zeta_theta": config["pso"]["zeta_theta"]},
        size=BASINS["points_per_job"],
    threads: 1
    resources:
        mem_mb=1500,
        runtime=20,
    log:
        "results/logs/basin_chunk/{case}/chunk{k}.log",
    script:
        "../scripts/points_chunk.py"


rule gather_map:
    input:
        lambda w: map_chunks(w.map),
    output:
        "results/data/maps/{map}.parquet",
    wildcard_constraints:
        map="rr|mr",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/gather/map_{map}.log",
    script:
        "../scripts/gather_chunks.py"


rule gather_basin:
    input:
        lambda w: basin_chunks(w.case),
    output:
        "results/data/basins/{case}.parquet",
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/gather/basin_{case}.log",
    script:
        "../scripts/gather_chunks.py"


rule plot_regime_map:
    input:
        data="results/data/maps/{map}.parquet",
        lib=LIB_PLOT,
    output:
        report("results/fig_regime_map_{map}.pdf", category="Beyond the paper",
               caption="../report/regime_map.rst"),
    wildcard_constraints:
        map="rr|mr",
    params:
        plot=config["plot"],
        spec=lambda w: map_spec(w.map),
        lockin_A_LO_min=config["review"]["lockin_A_LO_min"],
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/plot_regime_map/{map}.log",
    script:
        "../scripts/plot_regime_map.py"


rule hysteresis_curve:
    """One continuation sweep (up or down) of the optimum or of its locked baseline."""
    input:
        optima="results/tables/pso_optima.csv",
        lib=LIB,
        kernels="results/logs/compile_kernels.done",
    output:
        "results/data/hysteresis/{system}_{direction}.parquet",
    wildcard_constraints:
        system="nes|lo",
        direction="up|down",
    params:
        physics=config["physics"],
        run=config["run"],
        criterion=HYST["criterion"],
        zeta_theta=config["pso"]["zeta_theta"],
        U=HYST["U"],
    threads: 1
    resources:
        mem_mb=1500,
        runtime=30,
    log:
        "results/logs/hysteresis_curve/{system}_{direction}.log",
    script:
        "../scripts/hysteresis_curve.py"


rule plot_hysteresis:
    input:
        curves=expand("results/data/hysteresis/{system}_{direction}.parquet", system=["lo", "nes"],
                      direction=["up", "down"]),
        lib=LIB_PLOT,
    output:
        report("results/fig_hysteresis.pdf", category="Beyond the paper",
               caption="../report/hysteresis.rst"),
    params:
        plot=config["plot"],
        hysteresis=HYST,
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/plot_hysteresis.log",
    script:
        "../scripts/plot_hysteresis.py"


rule plot_basins:
    input:
        basins=expand("results/data/basins/{case}.parquet", case=BASINS["cases"]),
        lib=LIB_PLOT,
    output:
        report("results/fig_basins.pdf", category="Beyond the paper", caption="../report/basins.rst"),
    params:
        plot=config["plot"],
        basins=BASINS,
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    log:
        "results/logs/plot_basins.log",
    script:
        "../scripts/plot_basins.py"
