"""The design chart's cost and scale (docs/model.md §20.7): the runtime a design_cell job asks
for, and the larger grid meant for the SLURM profile (config/cylinders-slurm.yaml)."""
import copy
import re
import shutil
import sys

import pytest
import yaml

from vivnes.config.checks import griffin_problems
from vivnes.config.limits import design_cell_integrations, design_cell_minutes

import forkrun
from wfhelp import REPO, copy_workflow

MAIN = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
LARGE = yaml.safe_load((REPO / "config" / "cylinders-slurm.yaml").read_text())


def _with(cylinders):
    cfg = copy.deepcopy(MAIN)
    cfg["cylinders"].update(cylinders)
    return cfg


def test_a_cells_integrations_grow_with_its_budgets_swarm_and_band():
    base = design_cell_integrations(MAIN)
    cyl = MAIN["cylinders"]
    more = design_cell_integrations(_with({"m_r": [*cyl["m_r"], 0.3]}))
    # one budget more: one budget's share more (the bare sweep is shared)
    assert more - base == pytest.approx((base - 0.4 * cyl["U_r"]["n"]) / len(cyl["m_r"]))
    n, its = cyl["swarm"]["n_particles"], cyl["swarm"]["iterations"]
    swarm = design_cell_integrations(_with({"swarm": {"n_particles": n + 10, "iterations": its}}))
    per_budget = len(cyl["seeds"]) * 4 * 10 * its * cyl["band_n"]  # 4 optimised rows, 10 particles more
    assert swarm - base == pytest.approx(len(cyl["m_r"]) * per_budget)
    assert design_cell_integrations(_with({"band_n": 12})) > base


def test_the_runtime_asked_is_the_estimate_with_headroom_and_a_floor():
    assert design_cell_minutes(MAIN) == 10  # the default cell: under a minute of CPU, the floor
    big = _with(LARGE["cylinders"])
    steps = MAIN["run"]["tau_end"] / MAIN["run"]["dt"]
    seconds = design_cell_integrations(big) * steps / 5.5e6
    assert design_cell_minutes(big) == -(-seconds // 60) > 10
    assert design_cell_minutes(big, headroom=3.0) > design_cell_minutes(big)


def test_the_large_grid_is_a_valid_overlay_of_the_cylinders_only():
    assert set(LARGE) == {"cylinders"} and set(LARGE["cylinders"]) <= set(MAIN["cylinders"])
    assert griffin_problems(_with(LARGE["cylinders"])) == []
    c = LARGE["cylinders"]
    assert len(c["m_star"]) * len(c["zeta"]) >= 60 and "paper" in c["m_star"] and 0.0013 in c["zeta"]


def test_the_paper_cell_asks_for_the_absorber_studys_optimisations_too():
    cyl, pso, ab = MAIN["cylinders"], MAIN["pso"], MAIN["absorbers"]
    extra = design_cell_integrations(MAIN, paper=True) - design_cell_integrations(MAIN)
    seeds = len({pso["seed"], *cyl["seeds"]})
    band = pso["flows"]["band"]["n"]
    swarms = seeds * 4 * pso["n_particles"] * pso["iterations"] * band  # 4 optimised rows
    grids = (3 * ab["landscape_n"] ** 2 + ab["landscape_n"]) * band  # three rows of 2 free fields, one of 1
    assert extra > len(cyl["m_r"]) * (swarms + grids)  # and the band rows' evaluation
    big = _with(LARGE["cylinders"])
    assert design_cell_minutes(big, paper=True) > design_cell_minutes(big)


@pytest.mark.slow
def test_the_slurm_profile_plans_the_large_grid_with_its_runtime(tmp_path):
    d = copy_workflow(tmp_path / "w", MAIN)
    shutil.copytree(REPO / "profiles", d / "profiles")
    shutil.copy(REPO / "config" / "cylinders-slurm.yaml", d / "config")
    cmd = [sys.executable, "-m", "snakemake", "-n", "cylinders", "--profile", "profiles/slurm",
           "--configfile", "config/config.yaml", "config/cylinders-slurm.yaml"]
    r = forkrun.run(cmd, cwd=d)
    assert r.returncode == 0, r.stdout + r.stderr
    c = LARGE["cylinders"]
    assert re.search(rf"^design_cell +{len(c['m_star']) * len(c['zeta'])}$", r.stdout, re.M), r.stdout[-2000:]
    minutes, paper = design_cell_minutes(_with(c)), design_cell_minutes(_with(c), paper=True)
    paper_k = c["m_star"].index("paper") * len(c["zeta"]) + c["zeta"].index(MAIN["physics"]["zeta"])
    jobs = [j.split("\n\n")[0] for j in r.stdout.split("rule design_cell:")[1:]]
    assert len(jobs) == len(c["m_star"]) * len(c["zeta"])
    for j in jobs:
        k = int(re.search(r"wildcards: k=(\d+)", j).group(1))
        assert f"runtime={paper if k == paper_k else minutes}," in j, j
