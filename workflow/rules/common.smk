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


def curve_name(vary, value):
    return f"{vary}={float(value):g}"


def curve_files(fig):
    if fig == "fig10":  # the PSO optima, one curve per criterion
        return [f"results/data/sweeps/fig10/{c}.parquet" for c in config["pso"]["criteria"]]
    sw = config["sweeps"][fig]
    return [f"results/data/sweeps/{fig}/{curve_name(sw['vary'], v)}.parquet" for v in sw["values"]]


def accuracy_files(fig):
    return [f.replace("/sweeps/", "/accuracy/") for f in curve_files(fig)]


wildcard_constraints:
    fig="fig[0-9]+",
    vary="r_r|m_r|zeta_theta",
    value="[0-9.eE+-]+",
    curve="[A-Za-z0-9_.=+-]+",
    case="S_optimum|total_energy_optimum|nes_share_optimum|fig0[2-6]",


def settings_for(criterion):
    from vivnes.settings import swarm_settings

    return swarm_settings(config["pso"], criterion)
