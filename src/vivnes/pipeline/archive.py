"""The results archive and its check: a deterministic ``.tar.gz`` of every result file with
a ``MANIFEST.sha256``, and :func:`verify`, which compares a built tree with it.

The archive (:func:`write_archive`) holds, under ``results/``, the files it is given (the
workflow's: the outputs of the jobs its targets need, :func:`vivnes.pipeline.jobplan.made_for`),
and beside them

- ``MANIFEST.sha256``: one ``<sha256>  <path>`` line per result file, sorted by path, in
  the format of ``sha256sum`` (so ``sha256sum -c MANIFEST.sha256`` checks it too);
- ``config.yaml``: the configuration as the workflow read it, in its canonical form;
- ``environment.txt``: the installed packages' versions (``name==version``, sorted);
- ``provenance.json``: vivnes' version, the commit, the CPU's model, its vector extensions
  and the width the RK4 kernels were compiled with;
- ``TOLERANCE.json``: which result files, when their bytes differ, have their numbers
  compared to a stated tolerance (:data:`vivnes.pipeline.tolerance.POLICY`: the Parquet and
  CSV tables); not in the manifest, which lists result files only.

It is byte-deterministic: members sorted by name, every mtime 0, owner and group 0 with
no names, modes 0644, and a gzip header with no time and no file name.  The same results,
config, environment, commit and CPU give the same bytes.

:func:`verify` reads the manifest (from an archive or a ``MANIFEST.sha256``; an archive's own
result files are first checked against it) and lists every file of the tree whose bytes
differ, every listed file that is missing and every result file the manifest does not list
(:func:`result_files`: listed as extra, not compared, no failure); a differing or missing
file is a failure, except a table the archive's ``TOLERANCE.json`` compares by numbers whose
numbers are within its tolerance (:func:`vivnes.pipeline.tolerance.compare_tables`, against the
archive's copy): that one passes, listed as "within tolerance" with its largest relative
difference.  A ``MANIFEST.sha256`` alone holds no data: every file is compared by bytes.
"""
from __future__ import annotations

import gzip
import hashlib
import io
import json
import os
import re
import tarfile
import zlib
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from vivnes.pipeline import tolerance

#: Directories under results/ that hold no result: run records (logs, benchmarks, which
#: carry times), the archive itself, and the article (built from the results by `paper`).
NOT_RESULTS = ("archive", "logs", "benchmarks", "paper")
MANIFEST = "MANIFEST.sha256"
_LINE = re.compile(r"^([0-9a-f]{64})  (.+)$")


class ArchiveError(ValueError):
    """An archive or manifest that cannot be read."""


def is_result(path: str) -> bool:
    """Whether the path (relative to the workflow directory, under ``results/``) is a
    result file: not hidden, not under a directory of :data:`NOT_RESULTS` (at any depth, so
    a variant's logs are not results either)."""
    parts = Path(path).parts
    return (len(parts) > 1 and parts[0] == "results" and not any(p.startswith(".") for p in parts)
            and not any(p in NOT_RESULTS for p in parts[1:-1]))


def result_files(root: str | os.PathLike) -> list[str]:
    """Every result file under ``root``/results, as sorted paths relative to ``root``."""
    root = Path(root)
    found = [p.relative_to(root).as_posix() for p in (root / "results").rglob("*") if p.is_file()]
    return sorted(f for f in found if is_result(f))


def sha256(path: str | os.PathLike) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def manifest_text(root: str | os.PathLike, files) -> str:
    """The ``sha256sum`` lines of ``files`` (paths relative to ``root``), sorted by path."""
    return "".join(f"{sha256(Path(root) / f)}  {f}\n" for f in sorted(set(files)))


def parse_manifest(text: str) -> dict[str, str]:
    """path -> sha256 of a manifest's lines (an :class:`ArchiveError` naming a bad line)."""
    out = {}
    for k, line in enumerate(text.splitlines(), 1):
        m = _LINE.match(line)
        if not m:
            raise ArchiveError(f"{MANIFEST} line {k} is not '<sha256>  <path>': {line[:80]!r}")
        out[m.group(2)] = m.group(1)
    return out


def environment_text() -> str:
    """The installed distributions, ``name==version`` one a line, sorted (case-insensitively)."""
    from importlib.metadata import distributions

    seen = {}
    for d in distributions():
        name = d.metadata["Name"]
        if name:
            seen.setdefault(name.lower(), f"{name}=={d.version}")
    return "".join(seen[k] + "\n" for k in sorted(seen))


def cpu_info() -> dict:
    """The CPU's model, its vector extensions (from /proc/cpuinfo; empty where there is none)
    and the width [doubles] the RK4 kernels are compiled with here (:mod:`vivnes.jit.target`)."""
    model, flags = "", set()
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        text = ""
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key.strip() == "model name" and not model:
            model = value.strip()
        elif key.strip() == "flags" and not flags:
            flags = set(value.split())
    from vivnes.jit.target import FORCED_WIDTH

    return {"model": model, "avx2": "avx2" in flags, "avx512f": "avx512f" in flags,
            "rk4_vector_width_doubles": FORCED_WIDTH}


def commit_of(directory: str | os.PathLike) -> str:
    """The git commit of ``directory`` (``+dirty`` if its tracked files differ), or ``unknown``."""
    import subprocess

    def git(*args):
        return subprocess.run(["git", "-C", str(directory), *args], capture_output=True, text=True)

    r = git("rev-parse", "HEAD")
    if r.returncode != 0:
        return "unknown"
    dirty = git("status", "--porcelain", "--untracked-files=no").stdout.strip()
    return r.stdout.strip() + ("+dirty" if dirty else "")


def _member(name: str, size: int) -> tarfile.TarInfo:
    info = tarfile.TarInfo(name)
    info.size, info.mtime, info.mode = size, 0, 0o644
    info.uid = info.gid = 0
    info.uname = info.gname = ""
    return info


def write_archive(path: str | os.PathLike, root: str | os.PathLike, files, extra: dict[str, str],
                  policy: dict | None = tolerance.POLICY) -> None:
    """The archive of ``files`` (paths relative to ``root``) with its manifest, its
    comparison ``policy`` (``TOLERANCE.json``; None: none, every file by its bytes) and the
    texts ``extra`` (member name -> text: the config, the environment, the provenance),
    written atomically, byte-deterministic."""
    from vivnes.io import atomic_path

    root = Path(root)
    files = sorted(set(files))
    bad = [f for f in files if not is_result(f)]
    if bad:
        raise ArchiveError(f"not a result file (under results/, no logs or benchmarks): {bad[0]}")
    members = {MANIFEST: manifest_text(root, files).encode(), **{k: v.encode() for k, v in extra.items()}}
    if policy is not None:
        members[tolerance.MEMBER] = tolerance.policy_text(policy).encode()
    with atomic_path(path) as tmp, open(tmp, "wb") as raw:
        with gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0, compresslevel=9) as gz:
            with tarfile.open(fileobj=gz, mode="w", format=tarfile.PAX_FORMAT) as tar:
                for name in sorted(members):
                    tar.addfile(_member(name, len(members[name])), io.BytesIO(members[name]))
                for f in files:
                    data = (root / f).read_bytes()
                    tar.addfile(_member(f, len(data)), io.BytesIO(data))


def _member_bytes(tar: tarfile.TarFile, name: str) -> bytes | None:
    try:
        member = tar.extractfile(name)
    except KeyError:
        return None
    return member.read() if member is not None else None


#: File names of an archive: a file so named that is no tar archive is refused, not read as
#: a manifest.
ARCHIVE_SUFFIXES = (".tar.gz", ".tgz", ".tar")


@contextmanager
def _readable(path):
    """A damaged archive (truncated, or not gzip) raised by tarfile, gzip or zlib, as one
    :class:`ArchiveError` naming the file."""
    try:
        yield
    except (EOFError, tarfile.TarError, zlib.error, gzip.BadGzipFile) as exc:
        raise ArchiveError(f"{path}: not a readable results archive ({type(exc).__name__}: {exc})") from None


def read_manifest(path: str | os.PathLike) -> dict[str, str]:
    """The manifest of an archive (its ``MANIFEST.sha256`` member) or of a manifest file."""
    path = Path(path)
    if not path.is_file():
        raise ArchiveError(f"{path}: no such file")
    if path.name.endswith(ARCHIVE_SUFFIXES) and not tarfile.is_tarfile(path):
        raise ArchiveError(f"{path}: not a results archive (no tar archive, though named as one)")
    if tarfile.is_tarfile(path):
        with tarfile.open(path, "r:*") as tar:
            data = _member_bytes(tar, MANIFEST)
        if data is None:
            raise ArchiveError(f"{path}: the archive has no {MANIFEST}")
        return parse_manifest(data.decode())
    return parse_manifest(path.read_text(encoding="utf-8", errors="replace"))


def read_policy(path: str | os.PathLike) -> dict | None:
    """The comparison policy of an archive (its ``TOLERANCE.json``), or None: a manifest
    file, or an archive without one (every file by its bytes)."""
    if not tarfile.is_tarfile(path):
        return None
    with tarfile.open(path, "r:*") as tar:
        data = _member_bytes(tar, tolerance.MEMBER)
    if data is None:
        return None
    try:
        return json.loads(data)
    except ValueError as exc:
        raise ArchiveError(f"{path}: {tolerance.MEMBER} is not JSON ({exc})") from None


@dataclass
class Comparison:
    """The files of a tree that match a manifest, are within its tolerance (their bytes
    differ, their numbers agree), differ, are missing, or are extra; ``why`` says, for a
    file within tolerance or differing after a comparison of numbers, what was found."""
    matching: list[str] = field(default_factory=list)
    within: list[str] = field(default_factory=list)
    differing: list[str] = field(default_factory=list)
    missing: list[str] = field(default_factory=list)
    extra: list[str] = field(default_factory=list)
    why: dict[str, str] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        """No file differs or is missing.  An extra file (under results/, not in the archive:
        a curve an older config made, a file saved there by hand) is listed, not compared:
        the archive holds what its configuration makes, and those files are all here."""
        return not (self.differing or self.missing)

    def _line(self, word: str, f: str) -> str:
        return f"{word}: {f}" + (f": {self.why[f]}" if f in self.why else "")

    def report(self) -> str:
        lines = [self._line("within tolerance", f) for f in self.within]
        lines += [self._line("differs", f) for f in self.differing] + [f"missing: {f}" for f in self.missing]
        lines += [f"extra (not in the archive, not compared): {f}" for f in self.extra]
        summary = (f"{len(self.matching)} files match, {len(self.within)} within tolerance (bytes differ), "
                   f"{len(self.differing)} differ, {len(self.missing)} missing, {len(self.extra)} extra")
        return "\n".join([*lines, ("ok: " if self.ok else "FAILED: ") + summary])


class _Source:
    """A manifest's source: the digests, the policy and (an archive) the result files' bytes."""

    def __init__(self, path: str | os.PathLike, bytes_only: bool):
        self.path, self.bytes_only = Path(path), bytes_only
        self.expected = read_manifest(path)
        self.policy = None if bytes_only else read_policy(path)
        self.tar = tarfile.open(path, "r:*") if tarfile.is_tarfile(path) else None

    def close(self) -> None:
        if self.tar is not None:
            self.tar.close()

    def check_members(self) -> None:
        """Every result file the archive holds matches its manifest line, and every line has
        its file (nothing to check for a manifest file)."""
        if self.tar is None:
            return
        for f in sorted(self.expected):
            self.archived(f)

    def archived(self, f: str) -> bytes:
        """The archive's copy of the result file ``f``, once it matches its manifest line."""
        data = _member_bytes(self.tar, f)
        if data is None or hashlib.sha256(data).hexdigest() != self.expected[f]:
            raise ArchiveError(f"{self.path}: its copy of {f} is missing or does not match its {MANIFEST}")
        return data


def _differing(src: _Source, f: str, here: Path, out: Comparison) -> None:
    """File ``f`` whose bytes differ: by bytes, or by numbers as the policy says."""
    if src.tar is None and not src.bytes_only and tolerance.rule_for(f, tolerance.POLICY):
        out.why[f] = ("compared by bytes only: a MANIFEST.sha256 holds no data to compare its numbers "
                      "with (verify against the archive for that)")
    rule = tolerance.rule_for(f, src.policy)
    if rule is None or src.tar is None:
        out.differing.append(f)
        return
    from vivnes.io import CorruptFileError

    try:
        data = tolerance.checked_bytes(here)
    except CorruptFileError as exc:
        out.differing.append(f)
        out.why[f] = f"bytes differ, and this copy fails its own digest ({exc.reason}): numbers not compared"
        return
    found = tolerance.compare_tables(f, data, src.archived(f), rule)
    if found.problem is not None:
        out.differing.append(f)
        out.why[f] = f"bytes differ, numbers not within tolerance: {found.problem}"
        return
    out.within.append(f)
    out.why[f] = (f"bytes differ, numbers within {tolerance.tolerance_words(rule)} "
                  f"(max relative difference {found.max_rel:.3g} in column {found.column!r})")
    if found.loosened:
        out.why[f] += (f"; printed to at most {rule['csv_digits']} significant digits, so compared to one "
                       f"unit in the last (rtol={rule['csv_printed_rtol']:g}): "
                       + ", ".join(map(repr, found.loosened)))


def verify(manifest_or_archive: str | os.PathLike, root: str | os.PathLike = ".",
           bytes_only: bool = False) -> Comparison:
    """Compare the tree ``root`` with the manifest of ``manifest_or_archive``: by bytes, and
    for a differing file that the archive's policy compares by numbers (not with
    ``bytes_only``), by its numbers against the archive's copy."""
    root = Path(root)
    with _readable(manifest_or_archive):
        src = _Source(manifest_or_archive, bytes_only)
        if not (root / "results").is_dir():
            src.close()
            raise ArchiveError(f"{root}: no results/ here; --root is the workflow directory that holds "
                               "results/")
        out = _compare(src, root)
    out.extra = [f for f in result_files(root) if f not in src.expected]
    return out


def _compare(src: _Source, root: Path) -> Comparison:
    """The tree's files against the source's manifest (the archive's members first checked
    against it: a damaged deposit is refused, not compared)."""
    out = Comparison()
    try:
        src.check_members()
        for f, digest in sorted(src.expected.items()):
            p = root / f
            if not p.is_file():
                out.missing.append(f)
            elif sha256(p) != digest:
                _differing(src, f, p, out)
            else:
                out.matching.append(f)
    finally:
        src.close()
    return out


#: What the manifest's digests prove across CPUs (docs/model.md §18.3), carried in the
#: archive's provenance.json: every file is compared by its bytes; the tables' numbers are
#: the fallback of TOLERANCE.json (vivnes.pipeline.tolerance).
CROSS_CPU = {
    "byte_identical_across_kernel_instruction_sets": "every result file: the kernels compiled for the "
    "generic x86-64 CPU and for the host give the same bytes (tested on an AVX2 host, "
    "tests/test_archive.py)",
    "not_established": "CPUs whose C library or numpy take other code paths (AVX-512 variants of "
    "log, exp, the FFT, reductions): there a file may differ in its last bits, chaotic results "
    "entirely",
    "what_verify_does": "a Parquet or CSV table whose bytes differ has its numbers compared with the "
    f"archive's copy (TOLERANCE.json: rtol {tolerance.RTOL:g}, atol {tolerance.ATOL:g}; one unit in the "
    f"last digit of a CSV column printed to {tolerance.CSV_DIGITS} significant digits; everything but "
    "floats exactly): within tolerance it "
    "passes and is listed as within tolerance, else it fails; a figure, Markdown or any other file "
    "that differs fails; a chaotic result that changed shows as outside the tolerance",
    "see": "docs/model.md section 18.3",
}


def provenance_text(version: str, commit: str, cpu: dict) -> str:
    return json.dumps({"vivnes": version, "commit": commit, "cpu": cpu, "cross_cpu": CROSS_CPU},
                      indent=2, sort_keys=True) + "\n"


def archive_cpu(path: str | os.PathLike) -> dict | None:
    """The CPU an archive was made on (its provenance.json), or None (a manifest file)."""
    if not tarfile.is_tarfile(path):
        return None
    with tarfile.open(path, "r:*") as tar:
        try:
            member = tar.extractfile("provenance.json")
        except KeyError:
            return None
        return json.loads(member.read()).get("cpu") if member else None


def cpu_note(made_on: dict | None, here: dict) -> str:
    """A line saying that the archive comes from another kind of CPU, if it does (empty if
    not, or unknown): the reader of a failed verify knows where to look (§18.3)."""
    keys = ("model", "avx2", "avx512f")
    if not made_on or all(made_on.get(k) == here.get(k) for k in keys):
        return ""

    def show(c):
        return f"{c.get('model') or 'unknown'} (AVX2 {c.get('avx2')}, AVX-512 {c.get('avx512f')})"
    return (f"note: the archive was made on {show(made_on)}, this machine is {show(here)}: "
            "see docs/model.md section 18.3 for what may differ across CPUs")
