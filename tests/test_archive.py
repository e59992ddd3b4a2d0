"""The results archive: deterministic bytes, its manifest, and `python -m vivnes verify`,
which passes on the same results and names every file that differs, is missing or extra."""
import gzip
import io
import os
import tarfile
from pathlib import Path

import pytest

from vivnes.pipeline import archive
from vivnes.cli import main as cli

EXTRA = {"config.yaml": "physics: {D: 0.03}\n", "provenance.json": "{}\n"}


def _tree(root: Path) -> Path:
    (root / "results" / "data" / "pso").mkdir(parents=True)
    (root / "results" / "logs").mkdir()
    (root / "results" / "tables").mkdir()
    (root / "results" / "data" / "pso" / "S.parquet").write_bytes(bytes(range(256)) * 4)
    (root / "results" / "tables" / "claims.csv").write_text("claim,verdict\nx,reproduced\n")
    (root / "results" / "fig07.pdf").write_bytes(b"%PDF-1.4 figure")
    (root / "results" / "logs" / "job.log").write_text("a time that changes\n")
    (root / "results" / ".tmp-fig07.pdf").write_text("a temporary file")
    return root


def _write(root: Path, name="a.tar.gz") -> Path:
    out = root / "results" / "archive" / name
    archive.write_archive(out, root, archive.result_files(root), EXTRA)
    return out


def test_result_files_leave_out_logs_archives_and_hidden_files(tmp_path):
    assert archive.result_files(_tree(tmp_path)) == [
        "results/data/pso/S.parquet", "results/fig07.pdf", "results/tables/claims.csv"]
    assert not archive.is_result("results/variants/D_0.02/logs/x.log")
    assert not archive.is_result("results/paper/article.log")


def test_the_same_results_give_the_same_bytes_whatever_their_mtimes(tmp_path):
    root = _tree(tmp_path)
    first = _write(root, "1.tar.gz").read_bytes()
    os.utime(root / "results" / "fig07.pdf", (1e9, 1e9))
    (root / "results" / "logs" / "job.log").write_text("another time\n")
    assert _write(root, "2.tar.gz").read_bytes() == first
    assert first[4:8] == b"\0\0\0\0"  # the gzip header's mtime
    assert first[3] & 0x08 == 0  # no file name in the gzip header
    with tarfile.open(root / "results" / "archive" / "1.tar.gz") as tar:
        members = tar.getmembers()
    names = [m.name for m in members]
    assert names[:4] == ["MANIFEST.sha256", "TOLERANCE.json", "config.yaml", "provenance.json"]
    assert names[4:] == sorted(names[4:])
    assert {(m.mtime, m.uid, m.gid, m.uname, m.gname, m.mode) for m in members} == {(0, 0, 0, "", "", 0o644)}


def test_the_manifest_is_sha256sum_format(tmp_path):
    root = _tree(tmp_path)
    with tarfile.open(_write(root)) as tar:
        text = tar.extractfile("MANIFEST.sha256").read().decode()
    line = text.splitlines()[0]
    assert line == f"{archive.sha256(root / 'results/data/pso/S.parquet')}  results/data/pso/S.parquet"


def test_verify_passes_on_the_same_tree_and_names_a_flipped_byte(tmp_path, capsys):
    root = _tree(tmp_path)
    tgz = _write(root)
    assert cli(["verify", str(tgz), "--root", str(root)]) == 0
    assert capsys.readouterr().out.strip() == ("ok: 3 files match, 0 within tolerance (bytes differ), "
                                                 "0 differ, 0 missing, 0 extra")
    p = root / "results" / "tables" / "claims.csv"
    data = bytearray(p.read_bytes())
    data[7] ^= 1
    p.write_bytes(bytes(data))
    assert cli(["verify", str(tgz), "--root", str(root)]) == 1
    out = capsys.readouterr().out
    assert "differs: results/tables/claims.csv" in out and "1 differ" in out


def test_verify_lists_missing_and_extra_files_from_a_manifest_file(tmp_path, capsys):
    root = _tree(tmp_path)
    with tarfile.open(_write(root)) as tar:
        (tmp_path / "MANIFEST.sha256").write_bytes(tar.extractfile("MANIFEST.sha256").read())
    (root / "results" / "fig07.pdf").unlink()
    (root / "results" / "fig08.pdf").write_bytes(b"new")
    assert cli(["verify", str(tmp_path / "MANIFEST.sha256"), "--root", str(root)]) == 1
    out = capsys.readouterr().out.splitlines()
    assert "missing: results/fig07.pdf" in out
    assert "extra (not in the archive, not compared): results/fig08.pdf" in out


def test_an_extra_file_is_listed_and_does_not_fail(tmp_path, capsys):
    """The archive holds what its configuration makes; a file saved under results/ by hand,
    or made by an older config, is no part of it (it once failed the tree's own archive)."""
    root = _tree(tmp_path)
    tgz = _write(root)
    (root / "results" / "tmd.parquet").write_bytes(b"a CLI run")
    assert cli(["verify", str(tgz), "--root", str(root)]) == 0
    out = capsys.readouterr().out
    assert "extra (not in the archive, not compared): results/tmd.parquet" in out
    assert out.strip().endswith("ok: 3 files match, 0 within tolerance (bytes differ), 0 differ, "
                                "0 missing, 1 extra") and out.startswith("extra")


def test_a_damaged_or_false_archive_is_refused_in_one_line(tmp_path, capsys):
    """Exit 2, one line, for an archive that cannot be read (truncated, no tar though named
    one), whose own files do not match its manifest, or a --root without results/; a
    failed reproduction alone exits 1."""
    root = _tree(tmp_path)
    tgz = _write(root)
    cut = tmp_path / "cut.tar.gz"
    cut.write_bytes(tgz.read_bytes()[:200])
    fake = tmp_path / "fake.tar.gz"
    fake.write_text("hello\n")
    for source, words in ((cut, "not a readable results archive"), (fake, "not a results archive")):
        assert cli(["verify", str(source), "--root", str(root)]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and words in err, err
    assert cli(["verify", str(tgz), "--root", str(tmp_path / "nowhere")]) == 2
    assert "no results/ here" in capsys.readouterr().err
    # a member altered, its manifest line not: the deposit is damaged
    with tarfile.open(tgz) as tar:
        members = {m.name: tar.extractfile(m).read() for m in tar.getmembers()}
    members["results/fig07.pdf"] = b"%PDF-1.4 another figure"
    bad = tmp_path / "bad.tar.gz"
    with tarfile.open(bad, "w:gz") as tar:
        for name, data in members.items():
            info = tarfile.TarInfo(name)
            info.size = len(data)
            tar.addfile(info, io.BytesIO(data))
    assert cli(["verify", str(bad), "--root", str(root)]) == 2
    assert "its copy of results/fig07.pdf is missing or does not match" in capsys.readouterr().err


def test_verify_refuses_an_unreadable_manifest_in_one_line(tmp_path, capsys):
    bad = tmp_path / "MANIFEST.sha256"
    bad.write_text("not a digest line\n")
    assert cli(["verify", str(bad), "--root", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "line 1" in err
    assert cli(["verify", str(tmp_path / "none.tar.gz")]) == 2


def test_an_archive_of_a_non_result_is_refused(tmp_path):
    root = _tree(tmp_path)
    with pytest.raises(archive.ArchiveError, match="logs"):
        archive.write_archive(tmp_path / "x.tar.gz", root, ["results/logs/job.log"], {})


def test_gzip_layer_reads_back(tmp_path):
    data = gzip.decompress(_write(_tree(tmp_path)).read_bytes())
    assert data[257:262] == b"ustar"


# --- the workflow's archive on the tiny config ---------------------------------------------

@pytest.mark.slow
def test_archive_of_the_tiny_build_verifies_on_a_fresh_rebuild(tiny_absorbers, tiny_elsewhere, tmp_path):
    from wfhelp import copy_run, smk

    d = copy_run(tiny_absorbers, tmp_path / "a")
    (d / "results" / "my_plot.pdf").write_bytes(b"%PDF-1.4 a figure saved under results/ by hand")
    r = smk(d, "archive")
    assert r.returncode == 0, r.stdout + r.stderr
    (tgz,) = (d / "results" / "archive").glob("vivnes-*-results.tar.gz")
    first = tgz.read_bytes()
    # the archive holds every file the configuration makes, and nothing else under results/
    with tarfile.open(tgz) as tar:
        members = {m.name for m in tar.getmembers() if m.name.startswith("results/")}
    assert members == set(archive.result_files(d)) - {"results/my_plot.pdf"} and len(members) > 100
    assert archive.verify(tgz, d).ok  # the stray file listed as extra, not failed
    r = smk(d, "archive", "--forcerun", "archive_results")  # the same results: the same bytes
    assert r.returncode == 0, r.stdout + r.stderr
    assert tgz.read_bytes() == first
    # a clean rebuild of the same config elsewhere passes: the session's rebuild by another
    # project, its kernels compiled there (wfhelp.start_elsewhere), copied to be spoiled below
    project, r = tiny_elsewhere
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    fresh = copy_run(project, tmp_path / "fresh")
    assert cli(["verify", str(tgz), "--root", str(fresh)]) == 0
    # one byte of one result flipped: verify fails, naming that file
    victim = fresh / "results" / "tables" / "pso_optima.csv"
    data = bytearray(victim.read_bytes())
    data[0] ^= 1
    victim.write_bytes(bytes(data))
    comparison = archive.verify(tgz, fresh)
    assert comparison.differing == ["results/tables/pso_optima.csv"] and not comparison.ok


def test_zenodo_metadata_names_the_deposition():
    import json

    meta = json.loads((Path(__file__).resolve().parents[1] / ".zenodo.json").read_text())
    assert meta["upload_type"] == "dataset" and meta["license"] == "MIT" and meta["creators"]
    assert "Rotational Nonlinear Energy Sink" in meta["title"]
    assert any(r["relation"] == "isSupplementTo" for r in meta["related_identifiers"])


@pytest.mark.slow
def test_kernels_compiled_for_the_generic_cpu_give_the_same_bytes(tiny_absorbers, tiny_elsewhere):
    """Every result family (regimes, sweeps, optima, maps, basins, hysteresis, frequencies,
    Lyapunov, accuracy, absorbers, figures) with numba compiling for the generic x86-64 CPU
    (SSE2, no AVX, LLVM's own vector width) equals the native build (AVX2 8 lanes wide here,
    or AVX-512 16 wide) byte for byte (docs/model.md §18.3).  The generic build is the
    session's rebuild elsewhere (wfhelp.start_elsewhere: no kernel cache, NUMBA_CPU_NAME=generic)."""
    from wfhelp import outputs

    d, r = tiny_elsewhere
    assert r.returncode == 0, r.stdout + r.stderr
    native, generic = outputs(tiny_absorbers), outputs(d)
    assert set(generic) <= set(native) and len(generic) > 100
    assert [f for f in generic if generic[f] != native[f]] == []


def test_a_failed_verify_says_when_the_archive_comes_from_another_cpu(tmp_path, capsys):
    here = archive.cpu_info()
    other = dict(here, model="Another CPU", avx512f=not here["avx512f"])
    root = _tree(tmp_path)
    out = root / "results" / "archive" / "a.tar.gz"
    archive.write_archive(out, root, archive.result_files(root),
                          {"provenance.json": archive.provenance_text("0", "abc", other)})
    assert cli(["verify", str(out), "--root", str(root)]) == 0
    assert "note:" not in capsys.readouterr().out  # a match needs no note
    (root / "results" / "fig07.pdf").write_bytes(b"other bytes")
    assert cli(["verify", str(out), "--root", str(root)]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert lines[0] == "differs: results/fig07.pdf" and "Another CPU" in lines[-1] and "18.3" in lines[-1]
    assert archive.cpu_note(here, here) == "" and archive.cpu_note(None, here) == ""
