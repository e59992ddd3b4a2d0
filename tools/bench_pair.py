"""The kernel benchmark of this checkout paired against another commit, in one run.

    python tools/bench_pair.py [--base HEAD~1] [--pairs 3] [--n 1000]

Checks the base commit out into a temporary git worktree and runs ``python -m
vivnes.bench --n-ref 0 --n N`` there and here alternately, base first (A B A B ...), each
against its own package and numba cache, so that a drift of the machine's speed hits both
alike.  Prints, per kernel and mode, the median rate of each side [million RK4 steps per
second per thread] and the median of the paired ratios (this checkout / base), and the
same for the bench's batched / plain-numba peer ratio.  The first pair also compiles each
side's kernels where their cache is empty (the bench times first calls apart: the rates
exclude them).  The worktree is removed at the end.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MODES = ("summary", "lyapunov", "record")
_ROW = re.compile(r"^\s+(rotational|locked|tmd|cubic)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s")
_PEER = re.compile(r"batched / peer: ([\d.]+)x")


def parse(text: str) -> dict:
    """{(kernel, mode): million steps/s per thread, "peer": batched / peer} from the output
    of ``python -m vivnes.bench``."""
    out = {}
    for line in text.splitlines():
        m = _ROW.match(line)
        if m:
            for mode, value in zip(MODES, m.groups()[1:]):
                out[m.group(1), mode] = float(value)
        m = _PEER.search(line)
        if m:
            out["peer"] = float(m.group(1))
    if "peer" not in out or not any(isinstance(k, tuple) for k in out):
        raise ValueError("not the output of python -m vivnes.bench:\n" + text[-2000:])
    return out


def paired(base: list[dict], head: list[dict]) -> list[tuple]:
    """(key, median base, median head, median of head/base ratios) for every key both have."""
    rows = []
    for key in base[0]:
        if all(key in r for r in base + head):
            a, b = [r[key] for r in base], [r[key] for r in head]
            rows.append((key, statistics.median(a), statistics.median(b),
                         statistics.median(y / x for x, y in zip(a, b))))
    return rows


def bench(src: Path, n: int) -> dict:
    """:func:`parse` of one ``python -m vivnes.bench`` run on the package under ``src``."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    out = subprocess.run([sys.executable, "-m", "vivnes.bench", "--n-ref", "0", "--n", str(n)],
                         env=env, capture_output=True, text=True, check=True)
    return parse(out.stdout)


@contextmanager
def base_checkout(rev: str):
    """The package source (``src``) of commit ``rev``, checked out into a temporary git
    worktree for the block and removed after it (also used by ``tools/compile_costs.py``)."""
    with tempfile.TemporaryDirectory() as tmp:
        wt = Path(tmp) / "base"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(wt), rev],
                       check=True)
        try:
            yield wt / "src"
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(wt)], check=True)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--base", default="HEAD~1", help="the commit to pair against (default HEAD~1)")
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--n", type=int, default=1000, help="designs per bench run")
    args = ap.parse_args(argv)
    if args.pairs < 1 or args.n < 1:
        ap.error("--pairs and --n must be >= 1")
    base, head = [], []
    with base_checkout(args.base) as base_src:
        for i in range(args.pairs):
            base.append(bench(base_src, args.n))
            head.append(bench(ROOT / "src", args.n))
            print(f"pair {i + 1} of {args.pairs} done", file=sys.stderr, flush=True)
    print(f"base {args.base} against this checkout, {args.pairs} pairs A B A B (medians; "
          f"million RK4 steps per second per thread)")
    print(f"| {'kernel, mode':<22} | base | this | this / base |")
    print("|---|---|---|---|")
    for key, a, b, r in paired(base, head):
        name = "batched / peer [x]" if key == "peer" else f"{key[0]}, {key[1]}"
        print(f"| {name:<22} | {a:.1f} | {b:.1f} | {r:.2f} |")


if __name__ == "__main__":
    main()
