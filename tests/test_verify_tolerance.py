"""`verify` against an archive: a Parquet or CSV table whose bytes differ has its numbers
compared with the archive's copy to the tolerance of the archive's TOLERANCE.json; within
it the table passes and is listed, outside it (or a changed string, a figure) fails, and a
MANIFEST.sha256 alone can only compare bytes (docs/model.md §18.3)."""
import json
import tarfile
from pathlib import Path

import pandas as pd

from vivnes.cli import main as cli
from vivnes.io import write_csv, write_parquet
from vivnes.pipeline import archive

TABLE = "results/data/pso/S.parquet"
CSV = "results/tables/optima.csv"
FULL = "results/tables/check.csv"
PDF = "results/fig07.pdf"


def _frame(a=1.0, regime="periodic"):
    return pd.DataFrame({"U": [0.5, 1.0, 1.5], "A": [0.25, a, 0.75],
                         "regime": ["locked", regime, "SMR"], "n": [3, 4, 5]})


def _tables(root: Path, a=1.0, regime="periodic", meta=2.5, csv_value=1.0, full_value=0.1, count=7):
    write_parquet(_frame(a, regime), root / TABLE, {"S": meta, "verdict": "ok"})
    write_csv(pd.DataFrame({"m_r": [0.1, 0.2], "S": [csv_value, 2.5], "n": [count, 8]}), root / CSV)
    write_csv(pd.DataFrame({"S": [full_value, 0.3]}), root / FULL, float_format=None)


def _tree(root: Path) -> Path:
    (root / "results" / "data" / "pso").mkdir(parents=True)
    (root / "results" / "tables").mkdir()
    _tables(root)
    (root / PDF).write_bytes(b"%PDF-1.4 a figure")
    return root


def _archive(root: Path) -> Path:
    out = root / "results" / "archive" / "a.tar.gz"
    archive.write_archive(out, root, archive.result_files(root), {"provenance.json": "{}\n"})
    return out


def _verify(capsys, source, root, *flags):
    status = cli(["verify", str(source), "--root", str(root), *flags])
    return status, capsys.readouterr().out.splitlines()


def _line(lines, path):
    (line,) = [x for x in lines if x.split(": ")[1] == path]
    return line


def test_the_archive_states_its_policy_beside_the_manifest_not_in_it(tmp_path):
    from vivnes.pipeline import tolerance

    with tarfile.open(_archive(_tree(tmp_path))) as tar:
        policy = json.loads(tar.extractfile("TOLERANCE.json").read())
        manifest = tar.extractfile("MANIFEST.sha256").read().decode()
    assert policy == json.loads(tolerance.policy_text())
    assert policy["default"] == "bytes" and "TOLERANCE.json" not in manifest
    assert tolerance.rule_for(TABLE, policy)["rtol"] == tolerance.RTOL == 1e-9
    assert tolerance.rule_for(CSV, policy)["atol"] == tolerance.ATOL == 1e-12
    assert tolerance.rule_for(PDF, policy) is None and tolerance.rule_for("results/claims.md", policy) is None


def test_a_table_moved_by_1e15_relative_passes_listed_as_within_tolerance(tmp_path, capsys):
    root = _tree(tmp_path)
    tgz = _archive(root)
    _tables(root, a=1.0 * (1 + 1e-15), meta=2.5 * (1 + 1e-15))
    status, lines = _verify(capsys, tgz, root)
    assert status == 0
    line = _line(lines, TABLE)
    assert line.startswith(f"within tolerance: {TABLE}: bytes differ, numbers within rtol=1e-09, atol=1e-12 "
                           "(max relative difference 1.")
    assert line.endswith("e-15 in column 'A')")
    assert lines[-1] == "ok: 3 files match, 1 within tolerance (bytes differ), 0 differ, 0 missing, 0 extra"


def test_a_table_moved_by_1e3_relative_fails_naming_the_file_and_the_column(tmp_path, capsys):
    root = _tree(tmp_path)
    tgz = _archive(root)
    _tables(root, a=1.001)
    status, lines = _verify(capsys, tgz, root)
    assert status == 1
    assert _line(lines, TABLE) == (f"differs: {TABLE}: bytes differ, numbers not within tolerance: "
                                   "column 'A': 1 of 3 values outside rtol=1e-09, atol=1e-12 "
                                   "(max relative difference 0.001)")
    assert lines[-1].startswith("FAILED: 3 files match, 0 within tolerance")


def test_a_changed_string_or_metadata_fails_whatever_the_numbers(tmp_path, capsys):
    root = _tree(tmp_path)
    tgz = _archive(root)
    _tables(root, regime="chaotic")
    status, lines = _verify(capsys, tgz, root)
    assert status == 1 and "column 'regime': other values (compared exactly)" in _line(lines, TABLE)
    _tables(root, meta=2.5 * (1 + 1e-3))
    status, lines = _verify(capsys, tgz, root)
    assert status == 1 and "column 'metadata.S'" in _line(lines, TABLE)


def test_a_flipped_byte_of_a_figure_fails_by_bytes_beside_a_table_within_tolerance(tmp_path, capsys):
    root = _tree(tmp_path)
    tgz = _archive(root)
    _tables(root, a=1.0 * (1 + 1e-15))
    data = bytearray((root / PDF).read_bytes())
    data[-1] ^= 1
    (root / PDF).write_bytes(bytes(data))
    status, lines = _verify(capsys, tgz, root)
    assert status == 1
    assert f"differs: {PDF}" in lines and _line(lines, TABLE).startswith("within tolerance:")
    assert lines[-1] == ("FAILED: 2 files match, 1 within tolerance (bytes differ), 1 differ, "
                         "0 missing, 0 extra")


def test_a_csv_column_printed_to_6_digits_may_differ_by_one_unit_in_its_last(tmp_path, capsys):
    root = _tree(tmp_path)
    tgz = _archive(root)
    _tables(root, csv_value=1.0000051)  # printed 1.00001 where the archive has 1
    status, lines = _verify(capsys, tgz, root)
    assert status == 0 and _line(lines, CSV).startswith(f"within tolerance: {CSV}: bytes differ, numbers "
                                                        "within rtol=1e-09, atol=1e-12 (max relative "
                                                        "difference 1e-05 in column 'S'); printed to at "
                                                        "most 6 significant digits, so compared to one unit "
                                                        "in the last (rtol=1e-05): 'm_r', 'S'")
    _tables(root, csv_value=1.00002)  # two units: outside
    status, lines = _verify(capsys, tgz, root)
    assert status == 1 and "column 'S': 1 of 2 values outside rtol=1e-05" in _line(lines, CSV)


def test_a_csv_count_and_a_full_precision_csv_number_are_held_tighter(tmp_path, capsys):
    root = _tree(tmp_path)
    tgz = _archive(root)
    _tables(root, count=8)
    status, lines = _verify(capsys, tgz, root)
    assert status == 1 and "column 'n': other values (compared exactly)" in _line(lines, CSV)
    _tables(root, full_value=0.1 * (1 + 1e-6))
    status, lines = _verify(capsys, tgz, root)
    assert status == 1 and "column 'S': 1 of 2 values outside rtol=1e-09" in _line(lines, FULL)
    _tables(root, full_value=0.1 * (1 + 1e-15))
    assert _verify(capsys, tgz, root)[0] == 0


def test_a_manifest_alone_compares_bytes_and_says_so(tmp_path, capsys):
    root = _tree(tmp_path)
    with tarfile.open(_archive(root)) as tar:
        (tmp_path / "MANIFEST.sha256").write_bytes(tar.extractfile("MANIFEST.sha256").read())
    _tables(root, a=1.0 * (1 + 1e-15))
    status, lines = _verify(capsys, tmp_path / "MANIFEST.sha256", root)
    assert status == 1
    assert _line(lines, TABLE) == (f"differs: {TABLE}: compared by bytes only: a MANIFEST.sha256 holds no "
                                   "data to compare its numbers with (verify against the archive for that)")


def test_bytes_flag_and_an_archive_without_a_policy_compare_bytes_only(tmp_path, capsys):
    root = _tree(tmp_path)
    tgz = _archive(root)
    _tables(root, a=1.0 * (1 + 1e-15))
    status, lines = _verify(capsys, tgz, root, "--bytes")
    assert status == 1 and f"differs: {TABLE}" in lines
    old = root / "results" / "archive" / "old.tar.gz"
    _tables(root)
    archive.write_archive(old, root, archive.result_files(root), {}, policy=None)
    _tables(root, a=1.0 * (1 + 1e-15))
    status, lines = _verify(capsys, old, root)
    assert status == 1 and f"differs: {TABLE}" in lines


def test_a_corrupted_digit_within_the_tolerance_still_fails_on_its_own_digest(tmp_path, capsys):
    root = _tree(tmp_path)
    _tables(root, csv_value=1.00001)
    tgz = _archive(root)
    p = root / CSV
    p.write_bytes(p.read_bytes().replace(b"1.00001", b"1.00000"))  # one bit of one digit
    status, lines = _verify(capsys, tgz, root)
    assert status == 1
    assert _line(lines, CSV).startswith(f"differs: {CSV}: bytes differ, and this copy fails its own digest")


def test_a_pass_by_tolerance_against_another_cpu_says_where_the_archive_was_made(tmp_path, capsys):
    here = archive.cpu_info()
    other = dict(here, model="Another CPU", avx512f=not here["avx512f"])
    root = _tree(tmp_path)
    out = root / "results" / "archive" / "a.tar.gz"
    archive.write_archive(out, root, archive.result_files(root),
                          {"provenance.json": archive.provenance_text("0", "abc", other)})
    _tables(root, a=1.0 * (1 + 1e-15))
    status, lines = _verify(capsys, out, root)
    assert status == 0 and lines[0].startswith("within tolerance:") and "Another CPU" in lines[-1]


def test_the_tolerance_is_relative_for_large_values_and_absolute_near_zero():
    from vivnes.pipeline import tolerance

    def problem(here, archived):
        out = tolerance.Numbers()
        tolerance.close("x", [here], [archived], tolerance.RTOL, tolerance.ATOL, out)
        return out.problem

    assert problem(1000.0 * (1 + 5e-10), 1000.0) is None  # 5e-7 apart: within rtol 1e-9 of 1000
    assert problem(1000.0 * (1 + 5e-9), 1000.0) is not None  # 5e-6: outside
    assert problem(5e-13, 0.0) is None and problem(5e-12, 0.0) is not None  # atol 1e-12 at zero
