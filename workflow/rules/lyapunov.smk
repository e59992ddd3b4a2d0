# Review of the chaos indicator: the kernel's Lyapunov exponent against the tangent-linear
# estimate, finite-time exponents by window, and nearby starts of the chaotic example.
# Settings: review.lyapunov; the defaults below apply to the keys it does not set (null: from
# the run section, so that a short test run gets short windows).
LYAP = {
    "cases": ["fig06", "fig03"],  # regime examples checked (one chaotic, one periodic)
    "check_window": None,         # [a, b]: tau window of the check; null: [tau_permanent, tau_end]
    "rtol": 1.0e-10,              # DOP853 tolerances
    "atol": 1.0e-12,
    "rel_tol": 0.2,               # chaotic case: |DOP853 - kernel| / kernel allowed
    "check_members": 10,          # nearby starts of each chaotic example checked by DOP853 too
    "windows": None,              # {start, stop, width} [tau]; null: 9 windows as long as the
                                  # permanent regime, from tau_permanent (1000-2000, ..., 9000-10000)
    "map_sample": 10,             # chaotic points taken from each regime map (0: none)
    "ensemble": 20,               # nearby starts of each chaotic example ...
    "ensemble_rel": 1.0e-6,       # ... eta(0) (1 + k ensemble_rel), k = 1..ensemble
    "dop853_windows": False,      # also DOP853 by window for the chaotic cases (slow: ~15 s)
    **config.get("review", {}).get("lyapunov", {}),
}
_perm = float(config["run"]["tau_permanent"])
_len = float(config["run"]["tau_end"]) - _perm
if LYAP["check_window"] is None:
    LYAP["check_window"] = [_perm, _perm + _len]
if LYAP["windows"] is None:
    LYAP["windows"] = {"start": _perm, "stop": _perm + 9 * _len, "width": _len}
LYAP_MAPS = ["rr", "mr"]


rule lyapunov_check:
    """The chaos indicator checked: kernel vs variational equations, exponents by window."""
    input:
        maps=expand("results/data/maps/{map}.parquet", map=LYAP_MAPS) if LYAP["map_sample"] > 0 else [],
        lib=LIB,
        kernels="results/logs/compile_kernels.done",
    output:
        csv=report("results/tables/lyapunov.csv", category="Tables", caption="../report/lyapunov.rst"),
        md="results/lyapunov.md",
    params:
        physics=config["physics"],
        run=config["run"],
        classifier=config["classifier"],
        cases={k: config["regimes"][k] for k in LYAP["cases"]},
        lyapunov=LYAP,
        map_names=LYAP_MAPS if LYAP["map_sample"] > 0 else [],
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    log:
        "results/logs/lyapunov_check.log",
    script:
        "../scripts/lyapunov_check.py"
