"""vivnes.pipeline.checkmemo: the whole configuration's checks, skipped only for the last config that
passed them with the same schema and library."""
import pytest

import vivnes.pipeline.checkmemo as cm
from wfhelp import REPO, tiny_config

SCHEMA = str(REPO / "workflow" / "schemas" / "config.schema.yaml")


@pytest.fixture
def runs(monkeypatch):
    """The configs the checks actually ran on (the real checks, counted)."""
    seen = []
    real = cm.whole_config_problems

    def counted(config, schema_path):
        seen.append(repr(config))
        return real(config, schema_path)

    monkeypatch.setattr(cm, "whole_config_problems", counted)
    return seen


def test_a_passing_config_is_not_checked_again(tmp_path, runs):
    memo = tmp_path / "memo" / "passed.sha256"
    cfg = tiny_config()
    assert cm.remembered_config_problems(cfg, SCHEMA, str(memo)) == []
    assert memo.read_text().strip() == cm.config_digest(cfg, SCHEMA)
    assert cm.remembered_config_problems(tiny_config(), SCHEMA, str(memo)) == []
    assert len(runs) == 1


@pytest.mark.parametrize("edit", [
    lambda c: c["physics"].update(m=c["physics"]["m"] * (1 + 1e-15)),   # a value, by an ulp or so
    lambda c: c["run"].update(tau_end=int(c["run"]["tau_end"])),      # 60.0 -> 60: the type
    lambda c: c.update(variants={"D_0.05": {"physics": {"D": 0.05}}}),  # a variant added
])
def test_any_change_of_the_config_is_checked_again(tmp_path, runs, edit):
    memo = str(tmp_path / "passed.sha256")
    cfg = tiny_config()
    cm.remembered_config_problems(cfg, SCHEMA, memo)
    edit(cfg)
    assert cm.config_digest(cfg, SCHEMA) != cm.config_digest(tiny_config(), SCHEMA)
    cm.remembered_config_problems(cfg, SCHEMA, memo)
    assert len(runs) == 2


def test_a_failing_config_is_never_remembered(tmp_path, runs):
    memo = tmp_path / "passed.sha256"
    good, bad = tiny_config(), tiny_config()
    cm.remembered_config_problems(good, SCHEMA, str(memo))
    bad["run"]["dt"] = -1.0
    for _ in range(2):
        problems = cm.remembered_config_problems(bad, SCHEMA, str(memo))
        assert problems and all("run.dt" in p for p in problems), problems
    assert len(runs) == 3 and memo.read_text().strip() == cm.config_digest(good, SCHEMA)


def test_a_changed_library_schema_or_package_checks_again(tmp_path, runs, monkeypatch):
    memo = str(tmp_path / "passed.sha256")
    cm.remembered_config_problems(tiny_config(), SCHEMA, memo)
    monkeypatch.setattr(cm, "sources_digest", lambda: "another library")
    cm.remembered_config_problems(tiny_config(), SCHEMA, memo)
    monkeypatch.setattr(cm, "_checkers", lambda: "jsonschema 9.9")  # another jsonschema installed
    cm.remembered_config_problems(tiny_config(), SCHEMA, memo)
    schema = tmp_path / "schema.yaml"
    schema.write_bytes((REPO / "workflow" / "schemas" / "config.schema.yaml").read_bytes() + b"\n# edited\n")
    cm.remembered_config_problems(tiny_config(), str(schema), memo)
    assert len(runs) == 4


def test_a_memo_that_cannot_be_written_still_checks(tmp_path, runs):
    blocked = tmp_path / "a file"
    blocked.write_text("")
    for _ in range(2):
        assert cm.remembered_config_problems(tiny_config(), SCHEMA, str(blocked / "passed.sha256")) == []
    assert len(runs) == 2 and sorted(p.name for p in tmp_path.iterdir()) == ["a file"]


@pytest.mark.parametrize("content", [b"\xff\xfe not text", b"", b"0" * 64])
def test_a_memo_of_other_bytes_counts_as_none(tmp_path, runs, content):
    memo = tmp_path / "passed.sha256"
    memo.write_bytes(content)
    assert cm.remembered_config_problems(tiny_config(), SCHEMA, str(memo)) == []
    assert len(runs) == 1 and memo.read_text().strip() == cm.config_digest(tiny_config(), SCHEMA)
