"""The Snakemake workflow end to end on a tiny configuration, in a temporary directory."""
import base64
import contextlib
import re
import struct

import numpy as np
import pandas as pd
import pytest

from vivnes.io import read_metadata
from vivnes.present.mdhtml import markdown_html

from wfhelp import copy_run, copy_workflow, planned, planned_after, smk, tiny_config, write_config

pytestmark = pytest.mark.slow  # runs Snakemake (README, "Conventions and CI")


@pytest.fixture(scope="module")
def work(tmp_path_factory, tiny_build):
    """A copy of the workflow and a tiny config, run once (the session's build, copied:
    these tests edit and rerun it)."""
    return copy_run(tiny_build, tmp_path_factory.mktemp("wf") / "work")


def test_outputs_exist_and_follow_the_contract(work):
    for fig in ("fig02", "fig03", "fig04", "fig05", "fig06", "fig07", "fig08", "fig09", "fig10",
                "fig_pso_landscape", "fig_pso_convergence", "fig_regime_map_rr",
                "fig_regime_map_mr", "fig_hysteresis", "fig_basins", "fig_phase", "fig_frequency"):
        pdf = (work / "results" / f"{fig}.pdf").read_bytes()
        assert pdf.startswith(b"%PDF") and b"%%EOF" in pdf[-32:] and b"CreationDate" not in pdf
        png = (work / "results" / f"{fig}.png").read_bytes()
        assert png.startswith(b"\x89PNG\r\n\x1a\n")
        i = png.index(b"pHYs")  # pixels per metre, both axes, unit 1 = metre
        assert struct.unpack(">IIB", png[i + 4:i + 13]) == (7874, 7874, 1)  # 200 dpi
    ts = pd.read_parquet(work / "results/data/regimes/fig02.parquet")
    assert list(ts.columns[:7]) == ["tau", "eta", "eta_dot", "theta", "theta_dot", "q", "q_dot"]
    assert {"E_LO", "E_NES", "E", "nes_share", "eta_LO"} <= set(ts.columns)
    curve = pd.read_parquet(work / "results/data/sweeps/fig07/r_r=0.05.parquet")
    need = {"m_r", "r_r", "zeta_theta", "U", "Omega", "A", "A_LO", "S", "regime", "eta_maxima",
            "blew_up"}
    assert need <= set(curve.columns) and len(curve) == 6
    assert (curve.r_r == 0.05).all() and (curve.m_r == 0.3).all()
    assert curve.U.is_monotonic_increasing
    for name in ("regime_example", "sweep_curve", "plot_regime", "plot_bifurcation", "pso_run"):
        assert any((work / "results" / "logs" / name).rglob("*.log"))
    optima = pd.read_csv(work / "results/tables/pso_optima.csv")
    assert list(optima.columns) == ["criterion", "flow", "Omega_lo", "Omega_hi", "n_flow", "m_r",
                                    "r_r", "cost", "A", "A_LO", "S", "nes_share", "dissipated_share",
                                    "regime", "U"]
    # of the fluid's work at Omega = 1 (above 100 % only where the short run still sheds energy)
    assert np.isfinite(optima.dissipated_share).all() and (optima.dissipated_share > 0).all()
    assert len(optima) == 6 and set(optima.flow) == {"band", "omega1"}
    assert optima.m_r.between(0.01, 0.3).all() and optima.r_r.between(0.05, 0.5).all()
    hist = pd.read_parquet(work / "results/data/pso/band/S.parquet")
    assert len(hist) == 4 * 3
    assert {"iteration", "particle", "m_r", "r_r", "cost", "best_cost"} <= set(hist.columns)
    assert not list(work.rglob("report.log"))
    acc = pd.read_parquet(work / "results/tables/accuracy.parquet")
    assert acc.source.isin(["fig02", "fig03", "fig04", "fig05", "fig06"]).sum() == 5
    curves = acc[acc.source.str.startswith("results/data/sweeps/")]
    assert curves.source.nunique() == 2 + 2 + 3 and (curves.groupby("source").size() >= 4).all()
    for src, g in curves.groupby("source"):  # every curve: its lock-in rows sampled (up to 8)
        c = pd.read_parquet(work / src)
        band = (c.A_LO >= 0.05) & ~c.blew_up & ~c.lo_blew_up
        assert g.in_lockin.sum() == min(8, band.sum()) and g.U.is_unique
    assert acc.criterion.notna().sum() == 3 * 3 + 3 * 1  # every optimum at each of its flow points
    survival = pd.read_csv(work / "results/tables/accuracy_optima.csv")
    assert len(survival) == 6 and survival.S_holds.dtype == bool
    assert "## Do the optima survive a converged integrator?" in (work / "results/accuracy.md").read_text()
    meta = read_metadata(work / "results/data/regimes/fig06.parquet")
    assert {"confirmed_at", "U_confirmed", "nearest_confirmed_U", "regime_reference"} <= set(meta)
    assert set(meta["confirmed_at"]) <= set(meta["checked_at"]) <= set(meta["found_at"])
    claims = pd.read_csv(work / "results/tables/claims.csv")
    assert set(claims.verdict) <= {"reproduced", "partly", "not reproduced", "undetermined"}
    assert len(claims) >= 17
    assert (work / "results/claims.md").read_text().startswith("# Which of the paper's claims")
    rmap = pd.read_parquet(work / "results/data/maps/rr.parquet")
    assert len(rmap) == 12 and len(list((work / "results/data/maps/rr").glob("chunk*.parquet"))) == 3
    assert {"U", "Omega", "m_r", "r_r", "zeta_theta", "A", "A_LO", "S", "regime", "lyapunov",
            "blew_up"} <= set(rmap.columns)
    basin = pd.read_parquet(work / "results/data/basins/fig04.parquet")
    assert len(basin) == 12 and basin.theta0.nunique() == 4


def test_frequency_data_of_the_baseline_and_every_band_optimum(work):
    """The lock-in frequency figure's data (docs/model.md §13.1), built by `all`."""
    optima = pd.read_csv(work / "results/tables/pso_optima.csv").set_index(["criterion", "flow"])
    for system in ("lo", "total_energy", "S", "nes_share"):
        d = pd.read_parquet(work / f"results/data/frequency/{system}.parquet")
        assert list(d.columns) == ["system", "m_r", "r_r", "zeta_theta", "U", "U_r", "Omega",
                                   "f_eta_over_f_n", "f_q_over_f_n", "A", "blew_up"]
        assert len(d) == 4 and (d.system == system).all() and d.U.is_monotonic_increasing
        m_r = optima.loc[("S" if system == "lo" else system, "band"), "m_r"]
        assert (d.m_r == m_r).all()  # the band optimum (the baseline: the S optimum's mass)
        ok = ~d.blew_up
        assert d.f_eta_over_f_n[ok].between(0.3, 3.0).all() and d.f_q_over_f_n[ok].between(0.3, 3.0).all()
        assert d.U_r.to_numpy() == pytest.approx(d.U.to_numpy() * 2 * 3.141592653589793 / (62.8 * 0.03))


def test_snakemake_report(work):
    r = smk(work, "--report", "results/report.html")
    assert r.returncode == 0, r.stdout + r.stderr
    html = (work / "results/report.html").read_text(errors="replace")
    assert len(html) > 10_000 and "fig07" in html
    # the front page (workflow/report/workflow.rst), rendered
    assert "vivnes: passive control of vortex-induced vibrations" in html
    assert "Where each claim is judged" in html
    # the reviews, each an HTML page of its Markdown, embedded in the report's Reviews category
    embedded = r"data:text/html;charset=utf8;filename=(\w+)\.html;base64,([A-Za-z0-9+/=]+)"
    pages = dict(re.findall(embedded, html))
    assert {"claims", "accuracy", "lyapunov"} <= set(pages) and '"Reviews"' in html
    claims = base64.b64decode(pages["claims"]).decode()
    assert claims == markdown_html((work / "results/claims.md").read_text())
    assert "<h1>Which of the paper&#x27;s claims reproduce</h1>" in claims
    assert claims.count("<tr>") >= 18 and ("<td>reproduced</td>" in claims or "<td>partly</td>" in claims)


def test_second_run_is_a_noop(work):
    assert planned(work) == {}


PLOTS = {"all": 1, "plot_regime": 5, "plot_bifurcation": 2, "plot_fig09": 1, "plot_fig10": 1,
         "plot_pso_diagnostics": 1, "plot_regime_map": 2, "plot_hysteresis": 1, "plot_basins": 1,
         "plot_phase": 1, "plot_frequency": 1, "griffin_figure": 1}


def test_one_curve_value_reruns_that_curve_and_its_figure(work):
    jobs = planned_after(work, lambda c: c["sweeps"]["fig07"]["values"].__setitem__(1, 0.15))
    assert jobs == {"all": 1, "sweep_curve": 1, "plot_bifurcation": 1, "accuracy_sample": 1,
                    "accuracy_table": 1, "claims": 1}


def test_plot_setting_reruns_plots_only(work):
    jobs = planned_after(work, lambda c: c["plot"].update(fontsize=8.0))
    assert jobs == PLOTS


def test_physics_change_reruns_every_simulation(work):
    jobs = planned_after(work, lambda c: c["physics"].update(D=0.031))
    assert jobs["regime_example"] == 5 and jobs["sweep_curve"] == 4 and jobs["pso_run"] == 6


def test_pso_setting_reruns_the_optimisation_only(work):
    jobs = planned_after(work, lambda c: c["pso"].update(seed=2))
    assert jobs["pso_run"] == 6 and "sweep_curve" not in jobs and "regime_example" not in jobs


def test_the_no_viv_level_reruns_the_regime_maps_only(work):
    """Every plot job got the whole plot section, so plot.no_viv_A, which only the regime maps
    draw, reran all of them."""
    jobs = planned_after(work, lambda c: c["plot"].update(no_viv_A=2 * tiny_config()["plot"]["no_viv_A"]))
    assert jobs == {"all": 1, "plot_regime_map": 2}


def test_the_landscape_grid_reruns_the_check_not_the_optima(work):
    """The optima table once read the landscapes too: a grid edit reran the optima and the 17
    jobs after them, whose outputs came out byte-identical."""
    grid = tiny_config()["pso"]["landscape"]
    jobs = planned_after(work, lambda c: c["pso"]["landscape"].update(n_m_r=grid["n_m_r"] + 1))
    assert jobs == {"all": 1, "pso_landscape": 2, "pso_check": 1, "pso_optima_md": 1,
                    "plot_pso_diagnostics": 1}


def test_the_dt_override_reruns_the_claims_only(work):
    """Written out as false (the default) it reran every simulation; true changes the claims' note."""
    assert planned_after(work, lambda c: c["run"].update(dt_override=False)) == {}
    assert planned_after(work, lambda c: c["run"].update(dt_override=True)) == {"all": 1, "claims": 1}


def test_invalid_config_is_refused_before_any_job(work, tmp_path):
    before = {p: p.stat().st_mtime_ns for p in (work / "results").rglob("*") if p.is_file()}
    cfg = tiny_config()
    cfg["sweeps"]["fig07"]["values"][0] = -0.1
    write_config(work, cfg)
    try:
        r = smk(work, "all")
    finally:
        write_config(work, tiny_config())
    assert r.returncode != 0
    assert "values" in r.stdout + r.stderr and "minimum" in r.stdout + r.stderr
    after = {p: p.stat().st_mtime_ns for p in (work / "results").rglob("*") if p.is_file()}
    assert after == before


@contextlib.contextmanager
def edited_source(work, relpath):
    """A content change of one file of the workflow copy (mtime alone is not), undone after."""
    path = work / relpath
    original = path.read_text()
    path.write_text(original + "\n# an edit\n")
    try:
        yield
    finally:
        path.write_text(original)


def test_plotting_code_change_reruns_plots_only(work):
    # every figure but the frequencies' and the Griffin plot's (their own modules)
    with edited_source(work, "src/vivnes/present/plotting.py"):
        others = ("plot_frequency", "griffin_figure")
        assert planned(work) == {k: n for k, n in PLOTS.items() if k not in others}
    with edited_source(work, "src/vivnes/present/frequency_figure.py"):
        assert planned(work) == {"all": 1, "plot_frequency": 1}


def test_claims_code_change_reruns_claims_only(work):
    with edited_source(work, "src/vivnes/analysis/claims.py"):
        assert planned(work) == {"all": 1, "claims": 1}


def test_report_wording_edit_reruns_no_integration(work):
    """Every report's prose is in reports.py, the Lyapunov review's too: an edit there replans
    only the jobs that write the reports, none of which integrates (no integrator in its
    code, no compile job among its inputs); the review's exponents are not recomputed."""
    with edited_source(work, "src/vivnes/present/reports.py"):
        plan = planned(work)
    assert plan == {"all": 1, "claims": 1, "accuracy_table": 1, "pso_optima_md": 1, "lyapunov_md": 1}
    inputs = rule_inputs(work)
    for name in set(plan) - {"all"}:
        mods = {p.rsplit("/", 1)[-1] for p in inputs[name] if "/src/vivnes/" in p}
        assert not mods & {"integrate.py", "dop853.py", "lyapunov.py"}, (name, sorted(mods))
        assert not any(p.endswith(".done") for p in inputs[name]), name


def test_lyapunov_agreement_setting_rewrites_the_report_only(work):
    jobs = planned_after(work, lambda c: c["review"]["lyapunov"].update(rel_tol=0.3))
    assert jobs == {"all": 1, "lyapunov_md": 1}


def test_optimisation_code_change_leaves_the_sweeps_alone(work):
    # settings.py, which nearly every script imports, no longer imports the integrator's
    # users (objective, swarm, cases) inside its functions: they were in every job's code inputs
    with edited_source(work, "src/vivnes/study/objective.py"):
        plan = planned(work)
    assert {"pso_run", "pso_landscape", "pso_optima", "optimum_curve"} <= set(plan)
    untouched = {"compile_kernels", "compile_reference", "sweep_curve", "regime_example",
                 "map_chunk", "plot_regime", "plot_bifurcation", "lyapunov_check"}
    assert not untouched & set(plan), sorted(untouched & set(plan))


def test_script_change_reruns_that_rule_only(work):
    with edited_source(work, "workflow/scripts/plot_hysteresis.py"):
        assert planned(work) == {"all": 1, "plot_hysteresis": 1}


def test_chunk_size_changes_nothing_in_the_gathered_map(work):
    before = (work / "results/data/maps/rr.parquet").read_bytes()
    cfg = tiny_config()
    cfg["maps"]["points_per_job"] = 7
    write_config(work, cfg)
    try:
        r = smk(work, "results/data/maps/rr.parquet")
        assert r.returncode == 0, r.stderr
        assert (work / "results/data/maps/rr.parquet").read_bytes() == before
    finally:
        write_config(work, tiny_config())
        assert smk(work, "results/data/maps/rr.parquet").returncode == 0


def test_a_local_run_is_scheduled_without_the_job_rate_limiter(work, tmp_path):
    """Snakemake's job-rate limiter re-arms a one-second timer at each pass of the scheduling
    loop that finds a ready job, and every finished job adds such a chain: while jobs wait
    for a core the passes pile up (docs/performance.md).  A local run removes the limiter
    when it starts, so the loop passes once at the start and once per finished job.  The
    sweep curves (four) and what reads them are rerun on one core, so that jobs wait, and
    the passes counted (Snakemake's "Ready jobs:" debug line, one per pass that found one).
    With the limiter, the same run made 56 passes for 11 jobs (and 13 on two cores)."""
    d = copy_run(work, tmp_path / "work")
    r = smk(d, "all", "--forcerun", "sweep_curve", "--verbose", "-j1")  # the last -j counts
    log = r.stdout + r.stderr
    assert r.returncode == 0, log
    assert "scheduled without Snakemake's job-rate limiter" in log
    jobs = len(re.findall(r"Finished jobid: \d+", log))
    passes = len(re.findall(r"Ready jobs: \d+", log))
    assert jobs >= 6 and 0 < passes <= jobs + 1, (jobs, passes)


def test_failing_job_logs_its_traceback(work, tmp_path):
    d = copy_workflow(tmp_path)
    script = d / "workflow" / "scripts" / "compile_kernels.py"
    text = script.read_text()
    faulty = text.replace("def main(clear_cache, log):\n",
                          "def main(clear_cache, log):\n    raise RuntimeError('an injected fault')\n", 1)
    assert faulty != text  # the fault is in (an edit of the script must not make this test pass)
    script.write_text(faulty)
    r = smk(d, "results/logs/compile_kernels.done")
    assert r.returncode != 0
    text = (d / "results" / "logs" / "compile_kernels.log").read_text()
    assert "job failed" in text and "Traceback" in text and "RuntimeError: an injected fault" in text


# last: it edits the library copy, after which everything is out of date
def test_model_change_reruns_every_simulation(work):
    everything = planned(work, "--forceall")
    with edited_source(work, "src/vivnes/model/equations.py"):
        assert planned(work) == everything


def rule_inputs(d):
    """{rule: its input files} from Snakemake's own file graph (``--filegraph``)."""
    r = smk(d, "--filegraph", "all")
    assert r.returncode == 0, r.stderr
    rules = {}
    for block in r.stdout.split("label=<<table")[1:]:
        name = re.search(r'<font point-size="18">(\w+)</font>', block).group(1)
        inputs = block.split("output &rarr;")[0]
        rules[name] = set(re.findall(r'<font face="monospace">([^<]+)</font>', inputs))
    return rules


def test_every_job_that_runs_a_kernel_waits_for_its_compile_job(work):
    """A job whose code imports an integrator depends on the job that compiles it, so that
    it loads numba's cache instead of compiling the kernels itself, beside the compile job."""
    rules = rule_inputs(work)
    assert {"results/logs/compile_kernels.done", "results/logs/compile_reference.done",
            "results/tables/pso_optima.csv"} <= rules["accuracy_optima"]  # the parser reads inputs
    assert "src/vivnes/numerics/dop853.py" in rules["regime_example"]  # relative to the workflow directory
    for name, inputs in rules.items():
        if name.startswith("compile_"):
            continue
        mods = {p.rsplit("/", 1)[-1] for p in inputs if p.startswith("src/vivnes/")}
        done = {p for p in inputs if p.endswith(".done")}
        need = {"results/logs/compile_kernels.done"} if "integrate.py" in mods else set()
        if mods & {"dop853.py", "lyapunov.py"}:
            need.add("results/logs/compile_reference.done")
        assert done == need, name
    # the two compile jobs run side by side (each refreshes only its own modules' cache)
    assert not any(p.endswith(".done") for p in rules["compile_reference"] | rules["compile_kernels"])
