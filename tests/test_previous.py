"""A job that fails leaves the outputs it was replacing in results/.previous/ until a
run rebuilds them (vivnes.pipeline.previous)."""
import os

import pandas as pd
import pytest

from vivnes.io import corrupt_csv_files, corrupt_parquet_files, write_csv, write_parquet
from vivnes.pipeline.previous import PREVIOUS, drop_previous, keep_previous, kept_note, previous_note

from wfhelp import copy_run, smk


def test_existing_outputs_are_linked_and_missing_ones_skipped(tmp_path):
    (tmp_path / "results" / "data").mkdir(parents=True)
    (tmp_path / "results" / "data" / "a.parquet").write_bytes(b"old")
    assert keep_previous(["results/data/a.parquet", "results/b.pdf", "/etc/passwd"], tmp_path) == 1
    kept = tmp_path / PREVIOUS / "results" / "data" / "a.parquet"
    assert kept.read_bytes() == b"old"
    (tmp_path / "results" / "data" / "a.parquet").unlink()  # as Snakemake does at a job's start
    assert kept.read_bytes() == b"old"
    assert "the 1 output files the run was replacing are kept in results/.previous/" in (
        previous_note(tmp_path))
    assert drop_previous(["results/data/a.parquet"], tmp_path) == 0
    assert not (tmp_path / PREVIOUS).exists() and previous_note(tmp_path) is None


def test_a_successful_run_drops_only_the_copies_of_what_it_rebuilt(tmp_path):
    """A run that rebuilds one figure once dropped every kept copy, an earlier failed job's
    too: now those stay until their own job succeeds."""
    (tmp_path / "results" / "data").mkdir(parents=True)
    for f in ("results/fig09.pdf", "results/fig09.png", "results/data/a.parquet"):
        (tmp_path / f).write_bytes(b"old " + f.encode())
    keep_previous(["results/fig09.pdf", "results/fig09.png"], tmp_path)  # a run whose plot failed
    keep_previous(["results/data/a.parquet"], tmp_path)  # the next run, which succeeds
    assert drop_previous(["results/data/a.parquet"], tmp_path) == 2
    assert not (tmp_path / PREVIOUS / "results" / "data").exists()  # emptied folders go too
    assert (tmp_path / PREVIOUS / "results" / "fig09.png").read_bytes() == b"old results/fig09.png"
    assert "2 output files an earlier run failed to rebuild are still kept" in kept_note(2)
    assert kept_note(0) is None
    assert drop_previous(["results/fig09.pdf", "results/fig09.png", "/etc/passwd"], tmp_path) == 0
    assert not (tmp_path / PREVIOUS).exists()


def test_kept_outputs_are_not_checked_as_results(tmp_path, monkeypatch):
    """A Parquet file records the path it was written as: under results/.previous/ it would
    read as swapped, and the start-up check would refuse every run after a failure."""
    monkeypatch.chdir(tmp_path)
    df = pd.DataFrame({"x": [1.0, 2.0]})
    write_parquet(df, "results/data/a.parquet")
    write_csv(df, "results/tables/a.csv")
    assert keep_previous(["results/data/a.parquet", "results/tables/a.csv"]) == 2
    os.remove("results/data/a.parquet")
    assert corrupt_parquet_files("results") == [] and corrupt_csv_files("results") == []


@pytest.mark.slow
def test_a_failing_job_keeps_the_output_it_replaced(tiny_build, tmp_path):
    work = copy_run(tiny_build, tmp_path / "work")
    fig = work / "results" / "fig09.pdf"
    good = fig.read_bytes()
    script = work / "workflow" / "scripts" / "plot_fig09.py"
    text = script.read_text()
    script.write_text('raise SystemExit("made to fail")\n' + text)
    r = smk(work, "results/fig09.pdf")
    out = r.stdout + r.stderr
    assert r.returncode != 0 and "made to fail" in out, out[-2000:]
    assert not fig.exists()  # Snakemake deleted it when the job started
    assert (work / PREVIOUS / "results" / "fig09.pdf").read_bytes() == good
    assert "output files the run was replacing are kept in results/.previous/" in out, out[-2000:]
    # another target rebuilt, successfully: the failed job's kept copy stays
    r = smk(work, "results/fig02.pdf", "--forcerun", "plot_regime")
    assert r.returncode == 0, (r.stdout + r.stderr)[-2000:]
    assert (work / PREVIOUS / "results" / "fig09.pdf").read_bytes() == good
    assert "still kept in results/.previous/" in r.stdout + r.stderr
    script.write_text(text)
    r = smk(work, "results/fig09.pdf")
    assert r.returncode == 0, (r.stdout + r.stderr)[-2000:]
    assert fig.read_bytes() == good and not (work / PREVIOUS).exists()
