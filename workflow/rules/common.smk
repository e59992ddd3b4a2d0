# Shared helpers: the library's source files (inputs of the rules, so that a change of
# the code reruns what depends on it) and the configuration slices each job gets.
import glob
import os

_SRC = sorted(glob.glob(os.path.join(workflow.basedir, "src", "vivnes", "*.py")))
# plotting code: inputs of the plot rules only (a plot also depends on its data)
LIB_PLOT = [f for f in _SRC if os.path.basename(f) in ("plotting.py", "io.py")]
# everything a computing job can import (the command line and the benchmark excepted)
LIB = [f for f in _SRC if os.path.basename(f) not in ("plotting.py", "cli.py", "bench.py", "__main__.py")]
REGIME_CASES = [k for k in config["regimes"] if k.startswith("fig")]
REGIME_FIGS = expand("results/{fig}.pdf", fig=REGIME_CASES)
SWEEP_FIGS = expand("results/{fig}.pdf", fig=list(config["sweeps"]))


def curve_files(fig):
    if fig == "fig10":  # the PSO optima, one curve per criterion
        return [f"results/data/sweeps/fig10/{c}.parquet" for c in config["pso"]["criteria"]]
    from vivnes.settings import curve_values  # names may be rounded; values are the configured ones

    return [f"results/data/sweeps/{fig}/{n}.parquet" for n in curve_values(config["sweeps"][fig])]


def curve_value(w):
    """The configured value of the curve {w.vary}={w.value} of sweeps.{w.fig} (not the rounded name)."""
    from vivnes.settings import curve_value as value

    return value(config, w.fig, w.vary, w.value)


def accuracy_files(fig):
    return [f.replace("/sweeps/", "/accuracy/") for f in curve_files(fig)]


def data_outputs():
    """Every intermediate file `all` needs (Parquet and tables), from the functions the
    rules use: `all` requests them too, so that a missing one is rebuilt."""
    out = expand("results/data/regimes/{fig}.parquet", fig=REGIME_CASES)
    out += ["results/data/accuracy/regimes.parquet"]
    for fig in [*config["sweeps"], "fig10"]:
        out += curve_files(fig) + accuracy_files(fig)
    out += expand("results/data/pso/{flow}/{criterion}.parquet", flow=PSO_FLOWS, criterion=PSO["criteria"])
    out += expand("results/data/pso/{flow}/landscape.parquet", flow=PSO_FLOWS)
    out += expand("results/data/pso/band/{criterion}_timeseries.parquet", criterion=PSO["criteria"])
    for name in ("rr", "mr"):
        out += map_chunks(name) + [f"results/data/maps/{name}.parquet"]
    for case in BASINS["cases"]:
        out += basin_chunks(case) + [f"results/data/basins/{case}.parquet"]
    out += expand("results/data/hysteresis/{system}_{direction}.parquet", system=["lo", "nes"],
                  direction=["up", "down"])
    out += ["results/tables/pso_optima.csv", "results/tables/pso_optima.md", "results/tables/claims.csv",
            "results/tables/accuracy.parquet", "results/tables/accuracy.csv"]
    return out


def final_outputs():
    return [*REGIME_FIGS, *SWEEP_FIGS, *PSO_OUTPUTS, "results/claims.md", "results/accuracy.md",
            *BEYOND_OUTPUTS]


def _one_of(names):
    import re

    return "|".join(re.escape(str(n)) for n in names)


# only configured names match (a job never starts on a name the config does not list)
wildcard_constraints:
    fig="fig[0-9]+",
    vary="r_r|m_r|zeta_theta",
    value=_one_of(sorted({f.rsplit("=", 1)[1][: -len(".parquet")] for fig in config["sweeps"]
                          for f in curve_files(fig)})),
    curve=_one_of([f.rsplit("/", 1)[1][: -len(".parquet")] for fig in [*config["sweeps"], "fig10"]
                   for f in curve_files(fig)]),
    case=_one_of(config["basins"]["cases"]),
    flow=_one_of(config["pso"]["flows"]),


def settings_for(criterion):
    from vivnes.settings import swarm_settings

    return swarm_settings(config["pso"], criterion)
