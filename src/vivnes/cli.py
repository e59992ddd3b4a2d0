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
import math
import os
import sys
from pathlib import Path

import pandas as pd

from .cases import run_with_baseline
from .io import write_parquet
from .metrics import energy_series
from .params import FIELDS, STATE_NAMES, ParameterError, Parameters

_COLUMNS = ("tau",) + STATE_NAMES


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


def _finite(x):
    return x if isinstance(x, float) and math.isfinite(x) else (None if isinstance(x, float) else x)


def simulate_command(args: argparse.Namespace) -> dict:
    values = {f.name: getattr(args, f.name) for f in dataclasses.fields(Parameters)}
    p = Parameters(**values)
    _check_out(args.out)
    cr = run_with_baseline([p], record=True)
    run = cr.lo if args.baseline else cr.nes
    states = run.states[0]
    df = pd.DataFrame(states, columns=STATE_NAMES)
    df.insert(0, "tau", run.tau)
    for k, v in energy_series(states, 0.0 if args.baseline else p.a, p.r_r).items():
        df[k] = v
    row = cr.table().iloc[0]
    A_LO = float(cr.A_LO[0])
    if args.baseline:
        A, S, regime = A_LO, 0.0, "locked"
        means = {k: float(getattr(cr.lo, k)[0]) for k in ("E_LO", "E_NES", "E", "nes_share")}
    else:
        A, S, regime = float(row.A), float(row.S), str(row.regime)
        means = {k: float(row[k]) for k in ("E_LO", "E_NES", "E", "nes_share")}
    result = {"A": A, "A_LO": A_LO, "S": S, "regime": regime, **means,
              "lyapunov": float(row.lyapunov), "revolutions": float(row.revolutions),
              "blew_up": bool(run.blew_up[0]), "tau_blowup": float(run.tau_blowup[0]),
              "baseline": bool(args.baseline), **p.asdict(), **p.derived()}
    result = {k: _finite(v) for k, v in result.items()}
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
