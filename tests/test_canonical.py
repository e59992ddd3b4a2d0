"""vivnes.config.canonical: equal settings written differently have one form."""
import yaml

from vivnes.config.canonical import canonical

from wfhelp import REPO, tiny_config

SCHEMA = yaml.safe_load((REPO / "workflow/schemas/config.schema.yaml").read_text())


def test_numbers_become_floats_and_counts_stay_integers():
    cfg = tiny_config()
    cfg["run"]["tau_end"] = 60
    cfg["physics"]["A0"] = 15
    cfg["sweeps"]["fig07"]["values"] = [1, 0.5]
    out = canonical(cfg, SCHEMA)
    assert repr(out["run"]["tau_end"]) == "60.0" and repr(out["physics"]["A0"]) == "15.0"
    assert [repr(v) for v in out["sweeps"]["fig07"]["values"]] == ["1.0", "0.5"]
    assert repr(out["run"]["max_peaks"]) == repr(cfg["run"]["max_peaks"])  # an integer
    assert isinstance(out["pso"]["seed"], int) and isinstance(out["regimes"]["scan_U"]["n"], int)
    assert out["pso"]["fig10_classify"] is False  # a bool is no number
    assert cfg["run"]["tau_end"] == 60 and isinstance(cfg["run"]["tau_end"], int)  # input untouched


def test_key_order_is_the_schema_order():
    cfg, shuffled = tiny_config(), tiny_config()
    for section in ("physics", "run", "plot"):
        shuffled[section] = dict(reversed(list(shuffled[section].items())))
    assert list(shuffled["physics"]) != list(cfg["physics"])
    a, b = canonical(cfg, SCHEMA), canonical(shuffled, SCHEMA)
    for section in ("physics", "run", "plot"):
        assert repr(a[section]) == repr(b[section])


def test_null_or_value_alternatives():
    cfg = tiny_config()
    cfg["review"]["lyapunov"]["check_window"] = [30, 60]
    out = canonical(cfg, SCHEMA)
    assert repr(out["review"]["lyapunov"]["check_window"]) == "[30.0, 60.0]"
    assert canonical(tiny_config(), SCHEMA)["review"]["lyapunov"]["windows"] is None


def test_a_per_criterion_setting_equal_to_the_common_one_is_folded():
    cfg = tiny_config()
    cfg["pso"]["per_criterion"] = {"S": {"n_particles": cfg["pso"]["n_particles"], "iterations": 7},
                                   "nes_share": {"c1": cfg["pso"]["c1"]}}
    assert canonical(cfg, SCHEMA)["pso"]["per_criterion"] == {"S": {"iterations": 7}}


def test_the_default_dt_override_written_out_is_folded():
    """``run.dt_override: false`` spelled out once reran every simulation job."""
    cfg = tiny_config()
    cfg["run"]["dt_override"] = False
    assert repr(canonical(cfg, SCHEMA)) == repr(canonical(tiny_config(), SCHEMA))
    cfg["run"]["dt_override"] = True
    assert canonical(cfg, SCHEMA)["run"]["dt_override"] is True
