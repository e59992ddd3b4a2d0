"""CSV intermediates carry a digest like the Parquet files (issue 38, item 4): a
``pso_optima.csv`` rounded to 3 significant figures, as a spreadsheet saves it, reran 19
downstream jobs from the altered optima with no integrity error."""
import hashlib
import time

import pandas as pd
import pytest

from vivnes.io import (CorruptFileError, UndigestedFileError, corrupt_csv_files, csv_digest_path, read_csv,
                       write_csv)
from wfhelp import copy_workflow, smk

TABLE = pd.DataFrame({"criterion": ["S", "total_energy"], "flow": "band", "m_r": [0.1934567891, 0.2987654321],
                      "r_r": [0.05, 0.0512345678]})


def _spreadsheet(path):
    """The table saved again at 3 significant figures."""
    pd.read_csv(path).to_csv(path, index=False, float_format="%.3g")


def test_a_csv_is_read_back_once_its_digest_matches(tmp_path):
    p = tmp_path / "t.csv"
    write_csv(TABLE, p, float_format=None)
    assert csv_digest_path(p).read_text().strip() == hashlib.sha256(p.read_bytes()).hexdigest()
    pd.testing.assert_frame_equal(read_csv(p), TABLE)
    assert corrupt_csv_files(tmp_path) == []


def test_a_csv_saved_by_a_spreadsheet_is_refused_naming_it(tmp_path):
    p = tmp_path / "tables" / "pso_optima.csv"
    write_csv(TABLE, p, float_format=None)
    _spreadsheet(p)
    with pytest.raises(CorruptFileError, match="pso_optima.csv: content does not match its digest"):
        read_csv(p)
    assert len(corrupt_csv_files(tmp_path)) == 1


def test_a_csv_without_a_digest_is_refused_on_read_and_passes_the_start_up_check(tmp_path):
    p = tmp_path / "old.csv"
    TABLE.to_csv(p, index=False)
    with pytest.raises(UndigestedFileError, match="no vivnes digest"):
        read_csv(p)
    assert corrupt_csv_files(tmp_path, undigested_ok=True) == []
    assert "no vivnes digest" in corrupt_csv_files(tmp_path)[0]


@pytest.mark.slow
def test_the_workflow_refuses_an_altered_csv_before_any_job(tmp_path):
    d = copy_workflow(tmp_path)
    p = d / "results" / "tables" / "pso_optima.csv"
    write_csv(TABLE, p, float_format=None)
    _spreadsheet(p)
    before = {q: q.read_bytes() for q in (d / "results").rglob("*") if q.is_file()}
    t = time.perf_counter()
    r = smk(d, "all", timeout=120)
    text = r.stdout + r.stderr
    assert r.returncode != 0 and "pso_optima.csv: content does not match its digest" in text, text[-1500:]
    assert "Traceback" not in text and time.perf_counter() - t < 60  # a guard against a hang
    assert {q: q.read_bytes() for q in (d / "results").rglob("*") if q.is_file()} == before
