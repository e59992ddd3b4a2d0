"""Command line: ``python -m vivnes simulate ...`` and ``python -m vivnes plot ...``.

``simulate`` integrates one design and its locked baseline, writes the full
time series of the design (or of the baseline, with ``--baseline``), with the
baseline's eta as ``eta_LO``, to one Parquet table (``--out``, required: no file
is written where none was named) and prints one JSON object with the results
and every parameter used, derived ones included, and their units (``units``:
key -> unit, "-" for dimensionless; the same object is the file's metadata).
Bad input exits with status 2 and one line on stderr, before any work and
without touching ``--out``.  ``plot`` draws a ``simulate`` output as Figs 2-6
are drawn (PDF and PNG, :func:`vivnes.present.design_plot.plot_run`).

``--out`` must be a new path or an existing regular file (never a symlink, a
directory, a device or a fifo).  The run's memory is estimated before anything
is allocated and refused above ``--max-memory-gib`` (default 4).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import re
import stat
import sys
from pathlib import Path

from vivnes.present.design_plot import RunFileError, plot_run, units
from vivnes.model.params import FIELDS, ChoiceSpec, ParameterError, Parameters, check_fields
from vivnes.config.limits import GIB, job_bytes, recorded_steps, size_text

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


class _Given(argparse.Action):
    """Store the value and remember that the flag was typed (``given``: a default is not).
    A flag typed twice is refused: argparse would keep the last value without a word."""

    def __call__(self, parser, namespace, values, option_string=None):
        if self.dest in getattr(namespace, "given", ()):
            parser.error(f"{option_string} given twice; give it once")
        setattr(namespace, self.dest, values)
        namespace.given = {*getattr(namespace, "given", ()), self.dest}


def _check_used(args: argparse.Namespace) -> None:
    """Refuse a flag of another absorber's only (``--absorber tmd --r-r 0.3``), which the
    run would silently ignore."""
    from vivnes.model.params import ABSORBER_ONLY

    own = set(ABSORBER_ONLY.get(args.absorber, ()))
    foreign = {f for fields in ABSORBER_ONLY.values() for f in fields} - own
    unused = sorted(set(getattr(args, "given", ())) & foreign)
    if unused:
        its_own = ", ".join(_flag(f) for f in ABSORBER_ONLY[args.absorber])
        raise ParameterError(", ".join(_flag(f) for f in unused) + f" not used with --absorber = "
                             f"{args.absorber!r} (its own: {its_own})")


#: The integrator's trusted range of a state (``simulate``'s default ``blowup_bound``, which
#: ``simulate`` here runs with): an initial state at or past it blows up at the first step.
STATE_BOUND = 1e6


def _check_initial(p: Parameters) -> None:
    """Refuse an initial state the integrator would count as a blow-up at once."""
    names = ("eta0", "eta_dot0", "theta0", "theta_dot0") if p.absorber == "rotational" else (
        "eta0", "eta_dot0", "xi0", "xi_dot0")
    for name, value in zip((*names, "q0", "q_dot0"), p.initial_state):
        if not abs(value) < STATE_BOUND:
            raise ParameterError(f"{_flag(name)} = {value!r} is out of range; allowed: |{_flag(name)}| < "
                                 f"{STATE_BOUND:g} (the integrator's trusted range: past it the run "
                                 "counts as diverged at its first step)")


def plain(text: str) -> str:
    """reST as plain text, for ``--help``: ``literal`` and :role:`target` lose their markup."""
    text = re.sub(r":\w+:`~?([^`]+)`", r"\1", text)
    return re.sub(r"``([^`]+)``", r"\1", text)


def build_parser() -> argparse.ArgumentParser:
    from vivnes import __version__  # the package's one version (importlib.metadata, looked up here)

    parser = _Parser(prog="python -m vivnes", description=plain(__doc__.split("\n\n")[1]))
    from vivnes.io.logs import PACKAGE  # which library this is: an editable install may point elsewhere

    parser.add_argument("--version", action="version", version=f"vivnes {__version__} (library: {PACKAGE})")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sim = sub.add_parser("simulate", help="integrate one design and its locked baseline",
                         description="Integrate one design (and its locked baseline) with RK4.")
    defaults = Parameters()
    for f in dataclasses.fields(Parameters):
        spec = FIELDS[f.name]
        choice = isinstance(spec, ChoiceSpec)  # --absorber: a name, checked by Parameters
        unset = not choice and spec.unset_ok  # an absorber's own parameter: no default
        sim.add_argument(_flag(f.name), dest=f.name, type=str if choice else _number, action=_Given,
                         default=getattr(defaults, f.name),
                         metavar="NAME" if choice else spec.unit if spec.unit != "-" else "X",
                         help=f"{spec.help}; unit {spec.unit}; allowed {spec.range_text()} "
                              + ("(required by the absorbers that use it)" if unset
                                 else "(default %(default)s)"))
    sim.add_argument("--U-r", dest="U_r", type=_number, default=None, action=_Given, metavar="X",
                     help="reduced velocity U / (f0 D), f0 = omega0 / (2 pi): sets --U from --omega0 "
                          "and --D (give one of --U, --U-r); the result reports U_r either way")
    sim.add_argument("--every", type=int, default=1, metavar="N",
                     help="write every N-th sample of the time series, the last one included (the "
                          "results are of the whole run; default %(default)s)")
    sim.add_argument("--baseline", action="store_true",
                     help="write the locked-NES baseline (theta frozen) instead of the NES run")
    sim.add_argument("--out", required=True,
                     help="Parquet file for the time series: a new path or a regular file (replaced)")
    sim.add_argument("--max-memory-gib", dest="max_memory_gib", type=_number, default=MAX_MEMORY_GIB,
                     metavar="GiB", help="refuse a run whose estimated memory exceeds this "
                                         "(default %(default)s)")
    sim.add_argument("--dt-override", dest="dt_override", action="store_true",
                     help="run a --dt past the RK4 accuracy bound of the design (docs/model.md §7.5); "
                          "the JSON and the file's metadata then say so")
    sim.add_argument("--check", action="store_true",
                     help="run the design again at dt/2 and state the difference (check_* in the JSON)")
    plot = sub.add_parser("plot", help="draw a simulate output as Figs 2-6 (PDF and PNG)",
                          description="Draw the regime figure (eta over its locked baseline, "
                                      "theta', NES energy share) of a `simulate` output.")
    plot.add_argument("run", help="Parquet file written by `simulate`")
    plot.add_argument("-o", "--out", dest="figure", default=None,
                      help="PDF to write, its PNG beside it (default: RUN's name with .pdf and .png, "
                           "in the current directory)")
    ver = sub.add_parser("verify", help="compare a built tree with a results archive or its manifest",
                         description="List every result file that differs from, is missing from or "
                                     "is not in the archive's MANIFEST.sha256; exit 1 if one differs "
                                     "or is missing (one not in the archive is listed, not "
                                     "compared).  A "
                                     "Parquet or CSV table whose bytes differ has its numbers compared "
                                     "with the archive's copy to the tolerance its TOLERANCE.json "
                                     "states: within it, the table is listed as within tolerance and "
                                     "passes (docs/model.md §18.3).")
    ver.add_argument("source", help="results archive (.tar.gz) or a MANIFEST.sha256")
    ver.add_argument("--root", default=".", help="the workflow directory holding results/ (default: .)")
    ver.add_argument("--bytes", dest="bytes_only", action="store_true",
                     help="compare every file by its bytes only (no tolerance): a table within "
                          "tolerance then fails")
    return parser


def verify_command(args: argparse.Namespace) -> int:
    """``python -m vivnes verify SOURCE``: compare a results tree with an archive's manifest.

    Parameters
    ----------
    args : argparse.Namespace
        ``source`` (str): a results archive (``.tar.gz``) or its ``MANIFEST.sha256``;
        ``root`` (str): the workflow directory holding ``results/``;
        ``bytes_only`` (bool): no comparison of numbers, whatever the archive's policy.

    Returns
    -------
    int
        0 if every file matches the manifest or (a table the archive compares by numbers)
        is within its tolerance, each of those listed; 1 if a file differs or is missing
        (with a note when the archive was made on another CPU); 2 if the archive cannot be
        read or its own files do not match its manifest, or ``root`` holds no ``results/``.
        A result file the archive does not hold is listed as extra, not compared.
    """
    from vivnes.pipeline.archive import ArchiveError, archive_cpu, cpu_info, cpu_note, verify

    try:
        comparison = verify(args.source, args.root, bytes_only=args.bytes_only)
        exact = comparison.ok and not comparison.within
        note = "" if exact else cpu_note(archive_cpu(args.source), cpu_info())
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


def _translational_names(result: dict, nes) -> None:
    """A TMD's or cubic NES's result under its own names: ``absorber_share`` [%] and
    ``E_absorber`` for the rotational NES's ``nes_share`` and ``E_NES``, and its ``stroke``,
    max |xi| = max |y_a - y| / D over the permanent regime, for ``revolutions`` (a
    translational absorber does not turn)."""
    result["absorber_share"] = result.pop("nes_share")
    result["E_absorber"] = result.pop("E_NES")
    result.pop("revolutions")
    stroke = max(abs(float(nes.theta_min[0])), abs(float(nes.theta_max[0])))  # xi's range
    result["stroke"] = stroke if math.isfinite(stroke) else None


def _check_step(p: Parameters, override: bool) -> dict:
    """``--dt`` against the design's RK4 bound (:func:`vivnes.model.stepbound.dt_bound`): refused
    past it unless ``--dt-override``; the record's ``dt_bound`` (and ``dt_override``)."""
    from vivnes.model.stepbound import DEFAULT_REL_TOL, dt_bound

    bound, why = dt_bound(p, DEFAULT_REL_TOL)
    if p.dt > bound and not override:
        raise ParameterError(f"--dt = {p.dt:g} is past the RK4 accuracy bound dtau <= {bound:.3g} of this "
                             f"design, set by {why} (accuracy {DEFAULT_REL_TOL:g}; docs/model.md §7.5); "
                             f"allowed: --dt <= {bound:.3g}, or --dt-override to run with it anyway")
    return {"dt_bound": bound, **({"dt_override": True} if p.dt > bound else {})}


def _half_step_check(p: Parameters, result: dict, baseline: bool) -> dict:
    """``--check``: the design again at dt/2 (its summary only): ``check_dt``, ``check_A``,
    ``check_regime``, ``check_dA`` (|A(dt/2) - A(dt)| / A(dt/2)), and a sentence; of the
    baseline's A_LO with ``baseline``."""
    from vivnes.study.cases import run_with_baseline, summary_record

    half = summary_record(run_with_baseline([p.replace(dt=p.dt / 2)]))
    if baseline:
        half["A"], half["regime"] = half["A_LO"], "locked"
    A, A2 = result["A"], half["A"]
    dA = abs(A2 - A) / abs(A2) if A is not None and A2 not in (None, 0.0) else None
    said = (f"at dt/2 = {p.dt / 2:g}: A {A2 if A2 is None else f'{A2:.4g}'} vs "
            f"{A if A is None else f'{A:.4g}'} at dt = {p.dt:g} (relative difference "
            f"{'n/a' if dA is None else f'{dA:.2g}'}), regime {half['regime']} vs {result['regime']}")
    return {"check_dt": p.dt / 2, "check_A": A2, "check_regime": half["regime"], "check_dA": dA,
            "check": said}


def simulate_command(args: argparse.Namespace) -> dict:
    """``python -m vivnes simulate``: one design, with its locked baseline, to a Parquet file.

    Parameters
    ----------
    args : argparse.Namespace
        The flags of :func:`build_parser`: one per field of
        :class:`~vivnes.model.params.Parameters` (SI units: ``m`` [kg/m], ``D`` [m], ``U``
        [m/s], ``m_r`` [kg/m], ``r_r`` [m], ...), or ``U_r`` [-] for ``U``; ``out`` (str),
        the Parquet file; ``every`` (int >= 1), the thinning of the time series written;
        ``baseline`` (bool), write the locked cylinder's run instead; ``check`` (bool),
        rerun at dt/2; ``dt_override`` (bool), run past the RK4 bound;
        ``max_memory_gib`` (float), the memory allowed.

    Returns
    -------
    dict
        The run's summary (``A`` [m], ``A_LO`` [m], ``S`` [-], ``regime``, the energies,
        ``U_r``, the step check, ``units``), also stored in the file's metadata.

    Raises
    ------
    vivnes.model.params.ParameterError
        A value out of range, alternatives given together, a step past the RK4 bound,
        too much memory, or an ``--out`` that cannot be written; before any integration.
    """
    from vivnes.pipeline.preflight import environment_problems

    problems = environment_problems()  # NUMBA_DISABLE_JIT, NUMBA_NUM_THREADS: before numba loads
    if problems:
        raise ParameterError(problems[0])
    import numpy as np

    from vivnes.io import write_parquet
    from vivnes.study.cases import run_with_baseline, states_frame, summary_record  # numba: not for `plot`
    from vivnes.study.metrics import springs

    values = {f.name: getattr(args, f.name) for f in dataclasses.fields(Parameters)}
    if args.U_r is not None:
        if "U" in getattr(args, "given", ()):
            raise ParameterError("--U and --U-r are alternatives; give one of them")
        if not (math.isfinite(args.U_r) and args.U_r > 0):
            raise ParameterError(f"--U-r = {args.U_r!r} is out of range; allowed: > 0")
        values["U"] = args.U_r * float(values["omega0"]) * float(values["D"]) / (2.0 * math.pi)
    p = Parameters(**check_fields(values, label=_flag))  # messages name the flags
    _check_used(args)
    if not args.every >= 1:
        raise ParameterError(f"--every = {args.every!r} is out of range; allowed: an integer >= 1")
    _check_memory(p, args.max_memory_gib)
    _check_initial(p)
    step = _check_step(p, args.dt_override)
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
    if args.every > 1:  # thinned for the file only, its last sample kept
        keep = np.unique(np.r_[np.arange(0, len(df), args.every), len(df) - 1])
        df = df.iloc[keep].reset_index(drop=True)
    result["every"] = int(args.every)
    if p.absorber != "rotational" and not args.baseline:
        _translational_names(result, cr.nes)
    result["U_r"] = p.U * 2.0 * math.pi / (p.omega0 * p.D)  # U / (f0 D)
    result["baseline"] = bool(args.baseline)
    result.update(step)
    if args.check:
        result.update(_half_step_check(p, result, args.baseline))
    result["units"] = units(result)
    write_parquet(df, args.out, metadata=result)
    return result


def plot_command(args: argparse.Namespace) -> None:
    """``python -m vivnes plot RUN``: the figure of one ``simulate`` run.

    Parameters
    ----------
    args : argparse.Namespace
        ``run`` (str): the run's Parquet file; ``figure`` (str or None): the figure's path
        (default: the run's name with ``.pdf``, in the current directory).

    Raises
    ------
    vivnes.present.design_plot.RunFileError
        The file is not a ``simulate`` run.
    """
    # by default into the current directory, not beside the run (which may be a results tree)
    figure = args.figure or Path(args.run).with_suffix(".pdf").name
    for path in plot_run(args.run, figure):
        print(path)


def main(argv: list[str] | None = None) -> int:
    """The ``vivnes`` command (``python -m vivnes``): ``simulate``, ``plot`` or ``verify``.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0 on success, 1 when ``verify`` finds a difference, 2 on a refused
        input (the message, naming the flag and its allowed range, on stderr).
    """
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
    # indented for a reader at a terminal; one line for a pipe or a file
    print(json.dumps(result, sort_keys=True, indent=2 if sys.stdout.isatty() else None))
    return 0
