"""Integrity of intermediates: every Parquet file carries a digest of its bytes, every read
checks it, and the workflow refuses a corrupt file before any job starts (so the
consumer's earlier outputs stay), naming the file and how to rebuild it."""
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
from wfhelp import REPO, copy_run, smk

from vivnes.io import (
    DIGEST_KEY,
    CorruptFileError,
    check_parquet,
    corrupt_parquet_files,
    read_metadata,
    read_parquet,
    write_parquet,
)


def curve_table(n=120):
    """A table like a sweep curve's: float columns and a text column."""
    rng = np.random.default_rng(7)
    U = np.linspace(0.9, 2.0, n)
    return pd.DataFrame({"U": U, "A": rng.uniform(0.1, 0.5, n), "A_LO": rng.uniform(0.1, 0.5, n),
                         "S": rng.uniform(-0.2, 0.6, n), "lyapunov": rng.normal(0, 0.05, n),
                         "regime": rng.choice(["locked", "chaotic", "SMR"], n)})


def overwrite(path, offset, data):
    with open(path, "r+b") as f:
        f.seek(offset)
        f.write(data)


@pytest.fixture
def table_file(tmp_path):
    p = tmp_path / "data" / "r_r=0.05.parquet"
    write_parquet(curve_table(), p, metadata={"design": {"r_r": 0.05}})
    return p


def test_round_trip_keeps_table_and_metadata_and_bytes_are_deterministic(table_file, tmp_path):
    df = curve_table()
    pd.testing.assert_frame_equal(read_parquet(table_file), df)
    pd.testing.assert_frame_equal(read_parquet(table_file, columns=["U", "S"]), df[["U", "S"]])
    assert read_metadata(table_file) == {"design": {"r_r": 0.05}}
    again = tmp_path / "again.parquet"
    write_parquet(df, again, metadata={"design": {"r_r": 0.05}})
    assert again.read_bytes() == table_file.read_bytes()
    digest = pq.read_metadata(table_file).metadata[DIGEST_KEY.encode()]  # in the footer
    assert re.fullmatch(rb"[0-9a-f]{64}", digest)
    pd.testing.assert_frame_equal(pd.read_parquet(table_file), df)  # still plain Parquet


@pytest.mark.parametrize("offset, size", [(704, 8), (200, 16)])
def test_the_reported_overwrites_are_refused_naming_the_file(table_file, offset, size):
    overwrite(table_file, offset, b"\xa5" * size)
    for read in (read_parquet, read_metadata):
        with pytest.raises(CorruptFileError, match=re.escape(str(table_file))):
            read(table_file)


def test_truncated_file_is_refused_naming_the_file(table_file):
    data = table_file.read_bytes()
    table_file.write_bytes(data[:len(data) // 2])
    with pytest.raises(CorruptFileError, match=re.escape(str(table_file)) + ".*cut short"):
        read_parquet(table_file)


def test_no_random_16_byte_overwrite_reads_back_as_data(table_file):
    """400 random 16-byte overwrites: each one that changes the file is refused (page
    checksums alone let most of them through as other numbers)."""
    good = table_file.read_bytes()
    rng = np.random.default_rng(2024)
    changed = 0
    for _ in range(400):
        at = int(rng.integers(0, len(good) - 16))
        junk = rng.integers(0, 256, 16, dtype=np.uint8).tobytes()
        bad = good[:at] + junk + good[at + 16:]
        if bad == good:
            continue
        changed += 1
        table_file.write_bytes(bad)
        with pytest.raises(CorruptFileError):
            read_parquet(table_file)
        assert check_parquet(table_file).startswith(f"{table_file}: ")
    assert changed > 390


def test_a_file_without_digest_is_refused(tmp_path):
    p = tmp_path / "plain.parquet"
    curve_table().to_parquet(p, index=False)
    with pytest.raises(CorruptFileError, match="no vivnes digest"):
        read_parquet(p)


def test_corrupt_files_under_a_folder_one_line_each(tmp_path):
    for name in ("a", "b", "c"):
        write_parquet(curve_table(), tmp_path / "results" / "data" / f"{name}.parquet")
    (tmp_path / "results" / "data" / ".a.parquet.host.1.0123abcd.tmp").write_bytes(b"half")
    overwrite(tmp_path / "results" / "data" / "b.parquet", 704, b"\0" * 8)
    assert corrupt_parquet_files(tmp_path / "results") == [
        f"{tmp_path / 'results' / 'data' / 'b.parquet'}: content does not match its digest "
        "(the file is corrupt)"]
    assert corrupt_parquet_files(tmp_path / "nowhere") == []


@pytest.mark.slow  # seconds on its own (README: the quick loop)
def test_a_job_reading_a_corrupt_file_fails_with_one_line(table_file, tmp_path):
    overwrite(table_file, 704, b"\xff" * 8)
    log = tmp_path / "job.log"
    code = ("from vivnes.io.logs import job_logger; from vivnes.io import read_parquet; "
            f"job_logger({str(log)!r}); read_parquet({str(table_file)!r})")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 1
    assert r.stderr.count("\n") == 1 and "Traceback" not in r.stderr and str(table_file) in r.stderr
    assert "job failed" in log.read_text() and str(table_file) in log.read_text()


def test_every_parquet_read_and_write_goes_through_vivnes_io():
    direct = re.compile(r"\bpd\.read_parquet\(|\.to_parquet\(|\bpq\."
                        r"|pyarrow\.parquet|from pyarrow import parquet")
    own = REPO / "src" / "vivnes" / "io" / "parquet.py"
    sources = [*(REPO / "src" / "vivnes").rglob("*.py"), *(REPO / "workflow" / "scripts").glob("*.py")]
    found = [f"{p.relative_to(REPO)}:{n}: {line.strip()}" for p in sources if p != own
             for n, line in enumerate(p.read_text().splitlines(), 1) if direct.search(line)]
    assert not found, found


def test_a_read_and_a_write_start_no_thread_of_arrows_and_read_as_pandas_does(tmp_path):
    """:func:`vivnes.io.read_parquet` gives the frame ``pandas.read_parquet`` gives, every
    column or some, and a process that reads and writes Parquet starts no thread of Arrow's
    pools, whose threads can abort a finished job as it exits (vivnes.io.parquet.decoded)."""
    path = tmp_path / "t.parquet"
    write_parquet(curve_table(), path, metadata={"k": 1})
    for columns in (None, ["regime", "U"]):
        pd.testing.assert_frame_equal(read_parquet(path, columns=columns),
                                      pd.read_parquet(path, columns=columns), check_exact=True)
    code = ("import os, pandas\n"
            "from vivnes.io import read_parquet, write_parquet\n"
            "threads = lambda: len(os.listdir('/proc/self/task'))\n"
            "before = threads()\n"
            f"d = read_parquet({str(path)!r})\n"
            f"write_parquet(d[d.regime.str.startswith('c')], {str(tmp_path / 'u.parquet')!r})\n"
            "after = threads()\n"
            f"pandas.read_parquet({str(path)!r})\n"
            "print(before, after, threads())")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    before, after, pandas_read = map(int, r.stdout.split())
    assert after == before, r.stdout
    assert pandas_read > after  # the check sees the pool threads that pandas' own read starts


# ---- the workflow: a corrupt intermediate stops it before any job ----------------------

REGIME = "results/data/regimes/fig04.parquet"
CURVE = "results/data/sweeps/fig07/r_r=0.05.parquet"


@pytest.fixture(scope="module")
def built(tmp_path_factory, tiny_build):
    """The tiny config built (a copy of the session's build: these tests corrupt its files);
    they use Fig 4 (its time series and its plot) and one Fig 7 curve."""
    return copy_run(tiny_build, tmp_path_factory.mktemp("integrity") / "work")


def stat_of(p: Path):
    return p.read_bytes(), p.stat().st_mtime_ns


CORRUPTIONS = {
    "8 bytes at 704": lambda p: overwrite(p, 704, b"\xff" * 8),
    "16 bytes at 200": lambda p: overwrite(p, 200, bytes(range(16))),
    "cut to half": lambda p: p.write_bytes(p.read_bytes()[:p.stat().st_size // 2]),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", [REGIME, CURVE])
@pytest.mark.parametrize("how", list(CORRUPTIONS))
def test_corrupt_intermediate_stops_the_run_and_keeps_earlier_outputs(built, name, how):
    target = built / name
    good = target.read_bytes()
    kept = {p: stat_of(built / p) for p in ("results/fig04.pdf", "results/fig04.png", REGIME, CURVE)
            if p != name}
    try:
        CORRUPTIONS[how](target)
        os.utime(target)  # newer than its consumers: Snakemake would rerun them
        r = smk(built, "results/fig04.pdf")
        text = r.stdout + r.stderr
        assert r.returncode != 0
        lines = [ln for ln in text.splitlines() if name in ln]
        assert len(lines) == 1 and "delete it" in lines[0], text[-3000:]
        assert "Traceback" not in text and "thrift" not in text and "magic bytes" not in text
        assert {p: stat_of(built / p) for p in kept} == kept  # nothing ran, nothing was deleted
    finally:
        target.write_bytes(good)


@pytest.mark.slow
def test_deleting_the_corrupt_file_as_told_rebuilds_it(built):
    target = built / REGIME
    pdf = (built / "results/fig04.pdf").read_bytes()
    good = target.read_bytes()
    overwrite(target, 704, b"\xff" * 8)
    assert smk(built, "results/fig04.pdf").returncode != 0
    target.unlink()
    r = smk(built, "-n", "all")
    assert r.returncode == 0 and f"output: {REGIME}" in r.stdout, r.stdout + r.stderr
    r = smk(built, REGIME, "results/fig04.pdf")
    assert r.returncode == 0, r.stdout + r.stderr
    assert target.read_bytes() == good and check_parquet(target) is None
    assert (built / "results/fig04.pdf").read_bytes() == pdf


def test_an_older_file_passes_the_start_check_but_not_a_read(tmp_path):
    """A file an older vivnes wrote (intact footer, no digest): its writer has changed, so
    the workflow rewrites it before anything reads it; only a damaged one is refused."""
    old, damaged = tmp_path / "old.parquet", tmp_path / "damaged.parquet"
    curve_table().to_parquet(old, index=False)
    write_parquet(curve_table(), damaged)
    data = damaged.read_bytes()
    at = data.rindex(DIGEST_KEY.encode())
    damaged.write_bytes(data[:at - 40] + b"\xff" * 60 + data[at + 20:])  # the footer, and the key
    assert corrupt_parquet_files(tmp_path, undigested_ok=True) == [
        f"{damaged}: carries no vivnes digest (its footer is damaged, or vivnes did not write it)"]
    assert len(corrupt_parquet_files(tmp_path)) == 2
    with pytest.raises(CorruptFileError):
        read_parquet(old)


def test_read_curves_keys_each_file_by_its_first_row(tmp_path):
    import pandas as pd

    from vivnes.io import read_curves

    paths = []
    for system, direction in (("lo", "up"), ("lo", "down"), ("S", "up")):
        p = tmp_path / f"{system}_{direction}.parquet"
        table = pd.DataFrame({"system": [system] * 2, "direction": [direction] * 2, "A": [0.1, 0.2]})
        write_parquet(table, p)
        paths.append(p)
    by_both = read_curves(paths, "system", "direction")
    assert list(by_both) == [("lo", "up"), ("lo", "down"), ("S", "up")]
    assert by_both["lo", "down"].A.tolist() == [0.1, 0.2]
    assert list(read_curves(paths[1:], "system")) == ["lo", "S"]
