"""Command line: ``python -m vivnes simulate ...``.

``simulate`` integrates one design and its locked baseline, writes the full
time series of the design (or of the baseline, with ``--baseline``) to one
Parquet table and prints one JSON object with the results and every
parameter used, derived ones included.  Bad input exits with status 2 and one
line on stderr, before any work and without touching ``--out``.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
from pathlib import Path

from .cases import run_with_baseline, states_frame, summary_record
from .io import write_parquet
from .params import FIELDS, ParameterError, Parameters

class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        self.exit(2, f"vivnes: error: {message}\n")


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m vivnes", description=__doc__.split("\n\n")[1])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sim = sub.add_parser("simulate", help="integrate one design and its locked baseline",
                         description="Integrate one design (and its locked baseline) with RK4.")
    defaults = Parameters()
    for f in dataclasses.fields(Parameters):
        spec = FIELDS[f.name]
        sim.add_argument(_flag(f.name), dest=f.name, type=float, default=getattr(defaults, f.name),
                         metavar=spec.unit if spec.unit != "-" else "X",
                         help=f"{spec.help}; unit {spec.unit}; allowed {spec.range_text()} "
                              f"(default %(default)s)")
    sim.add_argument("--baseline", action="store_true",
                     help="write the locked-NES baseline (theta frozen) instead of the NES run")
    sim.add_argument("--out", required=True, help="Parquet file for the time series")
    return parser


def _check_out(out: str) -> None:
    parent = Path(out).resolve().parent
    if Path(out).is_dir():
        raise ParameterError(f"--out {out}: is a directory")
    if not parent.is_dir() or not os.access(parent, os.W_OK):
        raise ParameterError(f"--out {out}: directory {parent} does not exist or is not writable")


def simulate_command(args: argparse.Namespace) -> dict:
    values = {f.name: getattr(args, f.name) for f in dataclasses.fields(Parameters)}
    p = Parameters(**values)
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
        df = states_frame(cr.nes.tau, cr.nes.states[0], p.a, p.r_r)
    result["baseline"] = bool(args.baseline)
    write_parquet(df, args.out, metadata=result)
    return result


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        result = simulate_command(args)
    except (ParameterError, OSError) as exc:
        print(f"vivnes: error: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(result, sort_keys=True))
    return 0
