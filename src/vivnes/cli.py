"""Command line: ``python -m vivnes simulate ...`` and ``python -m vivnes plot ...``.

``simulate`` integrates one design and its locked baseline, writes the full
time series of the design (or of the baseline, with ``--baseline``), with the
baseline's eta as ``eta_LO``, to one Parquet table (``--out``, required: no file
is written where none was named) and prints one JSON object with the results
and every parameter used, derived ones included, and their units (``units``:
key -> unit, "-" for dimensionless; the same object is the file's metadata).
Bad input exits with status 2 and one line on stderr, before any work and
without touching ``--out``.  ``plot`` draws a ``simulate`` output as Figs 2-6
are drawn (PDF and PNG, :func:`vivnes.design.plot_run`).

``--out`` must be a new path or an existing regular file (never a symlink, a
directory, a device or a fifo).  The run's memory is estimated before anything
is allocated and refused above ``--max-memory-gib`` (default 4).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import stat
import sys
from pathlib import Path

from .design import RunFileError, plot_run, units
from .params import FIELDS, ChoiceSpec, ParameterError, Parameters, check_fields
from .limits import GIB, job_bytes, recorded_steps, size_text

#: Default of ``--max-memory-gib``: the estimated memory a run may take.
MAX_MEMORY_GIB = 4.0


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        self.exit(2, f"vivnes: error: {message}\n")


def _number(text: str) -> float:
    """A flag's number: what ``float`` reads, but for digit-group underscores (``1_3`` is
    not 13)."""
    if "_" in text:
        raise argparse.ArgumentTypeError(f"invalid number: {text!r}")
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid number: {text!r}") from None


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def build_parser() -> argparse.ArgumentParser:
    from . import __version__  # the package's one version (importlib.metadata, looked up here)

    parser = _Parser(prog="python -m vivnes", description=__doc__.split("\n\n")[1])
    parser.add_argument("--version", action="version", version=f"vivnes {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sim = sub.add_parser("simulate", help="integrate one design and its locked baseline",
                         description="Integrate one design (and its locked baseline) with RK4.")
    defaults = Parameters()
    for f in dataclasses.fields(Parameters):
        spec = FIELDS[f.name]
        choice = isinstance(spec, ChoiceSpec)  # --absorber: a name, checked by Parameters
        unset = not choice and spec.unset_ok  # an absorber's own parameter: no default
        sim.add_argument(_flag(f.name), dest=f.name, type=str if choice else _number,
                         default=getattr(defaults, f.name),
                         metavar="NAME" if choice else spec.unit if spec.unit != "-" else "X",
                         help=f"{spec.help}; unit {spec.unit}; allowed {spec.range_text()} "
                              + ("(required by the absorbers that use it)" if unset
                                 else "(default %(default)s)"))
    sim.add_argument("--baseline", action="store_true",
                     help="write the locked-NES baseline (theta frozen) instead of the NES run")
    sim.add_argument("--out", required=True,
                     help="Parquet file for the time series: a new path or a regular file (replaced)")
    sim.add_argument("--max-memory-gib", dest="max_memory_gib", type=_number, default=MAX_MEMORY_GIB,
                     metavar="GiB", help="refuse a run whose estimated memory exceeds this "
                                         "(default %(default)s)")
    plot = sub.add_parser("plot", help="draw a simulate output as Figs 2-6 (PDF and PNG)",
                          description="Draw the regime figure (eta over its locked baseline, "
                                      "theta', NES energy share) of a `simulate` output.")
    plot.add_argument("run", help="Parquet file written by `simulate`")
    plot.add_argument("-o", "--out", dest="figure", default=None,
                      help="PDF to write, its PNG beside it (default: RUN with .pdf and .png)")
    ver = sub.add_parser("verify", help="compare a built tree with a results archive or its manifest",
                         description="List every result file that differs from, is missing from or "
                                     "is not in the archive's MANIFEST.sha256; exit 1 on any.")
    ver.add_argument("source", help="results archive (.tar.gz) or a MANIFEST.sha256")
    ver.add_argument("--root", default=".", help="the workflow directory holding results/ (default: .)")
    return parser


def verify_command(args) -> int:
    """``verify``: 0 if the tree matches the manifest, 1 if a file differs, is missing or extra."""
    from .archive import ArchiveError, archive_cpu, cpu_info, cpu_note, verify

    try:
        comparison = verify(args.source, args.root)
        note = "" if comparison.ok else cpu_note(archive_cpu(args.source), cpu_info())
    except (ArchiveError, OSError) as exc:
        print(f"vivnes: error: {exc}", file=sys.stderr)
        return 2
    print(comparison.report() + (f"\n{note}" if note else ""))
    return 0 if comparison.ok else 1


_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a fifo"), (stat.S_ISSOCK, "a socket"))


def _check_out(out: str) -> None:
    """``--out`` is a new path or a regular file, in a writable directory."""
    if not out:
        raise ParameterError("--out is empty; give a file name")
    if os.path.basename(out) in ("", ".", ".."):  # newname/ names a directory, not a file
        raise ParameterError(f"--out {out}: names a directory; give a file name")
    path = Path(out)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise ParameterError(f"--out {out}: {exc.strerror}")
    if st is not None:
        if stat.S_ISLNK(st.st_mode):
            raise ParameterError(f"--out {out}: is a symbolic link; give a regular file or a new path")
        for test, what in _KINDS:
            if test(st.st_mode):
                raise ParameterError(f"--out {out}: is {what}; give a regular file or a new path")
        if not stat.S_ISREG(st.st_mode):
            raise ParameterError(f"--out {out}: is not a regular file; give a regular file or a new path")
    parent = path.absolute().parent
    if not parent.is_dir() or not os.access(parent, os.W_OK):
        raise ParameterError(f"--out {out}: directory {parent} does not exist or is not writable")


def _check_memory(p: Parameters, limit_gib: float) -> None:
    if not limit_gib > 0:
        raise ParameterError(f"--max-memory-gib = {limit_gib!r} is out of range; allowed: > 0")
    steps = recorded_steps(p.tau_end, p.dt)
    need = job_bytes(1, 512, steps)
    if need > limit_gib * GIB:
        raise ParameterError(f"--tau-end / --dt = {p.tau_end:g} / {p.dt:g}: a time series of {steps:,} "
                             f"steps would need about {size_text(need)}, over --max-memory-gib = "
                             f"{limit_gib:g}; lower --tau-end or raise --dt")


def simulate_command(args: argparse.Namespace) -> dict:
    from .cases import run_with_baseline, states_frame, summary_record  # numba: not for `plot`
    from .io import write_parquet
    from .metrics import springs

    values = {f.name: getattr(args, f.name) for f in dataclasses.fields(Parameters)}
    p = Parameters(**check_fields(values, label=_flag))  # messages name the flags
    _check_memory(p, args.max_memory_gib)
    _check_out(args.out)
    cr = run_with_baseline([p], record=True)
    result = summary_record(cr)
    if args.baseline:
        lo = cr.lo
        df = states_frame(lo.tau, lo.states[0], 0.0, p.r_r)
        result.update(A=result["A_LO"], S=0.0, regime="locked", lyapunov=None, revolutions=0.0,
                      blew_up=bool(lo.blew_up[0]),
                      tau_blowup=float(lo.tau_blowup[0]) if lo.blew_up[0] else None,
                      **{k: float(getattr(lo, k)[0]) for k in ("E_LO", "E_NES", "E", "nes_share")})
    else:
        df = states_frame(cr.nes.tau, cr.nes.states[0], p.a, p.r_r, springs(p))
    df["eta_LO"] = cr.lo.states[0][:, 0]
    result["baseline"] = bool(args.baseline)
    result["units"] = units(result)
    write_parquet(df, args.out, metadata=result)
    return result


def plot_command(args: argparse.Namespace) -> None:
    figure = args.figure or str(Path(args.run).with_suffix(".pdf"))
    for path in plot_run(args.run, figure):
        print(path)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if args.command == "verify":
        return verify_command(args)
    try:
        if args.command == "plot":
            plot_command(args)
            return 0
        result = simulate_command(args)
    except (ParameterError, RunFileError, OSError) as exc:
        print(f"vivnes: error: {exc}", file=sys.stderr)
        return 2
    except MemoryError:
        print("vivnes: error: out of memory; lower --tau-end or raise --dt", file=sys.stderr)
        return 2
    print(json.dumps(result, sort_keys=True))
    return 0
