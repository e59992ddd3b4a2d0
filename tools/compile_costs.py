"""What each kernel costs to compile, in CPU seconds, from an empty numba cache.

    python tools/compile_costs.py [--pairs 3] [--base REV] [--top 12]

Runs, in a fresh process with an empty ``NUMBA_CACHE_DIR`` (so numba compiles every
kernel rather than loading it), the calls the workflow's compile jobs make, one group at a
time, and times each with ``time.process_time``:

- ``rk4``: the RK4 kernel of the paper's models, rotational NES and locked baseline, in
  every mode (the ``compile_kernels`` job);
- ``rk4 translational``: the RK4 kernel of the TMD and the cubic NES (``compile_absorber_kernels``);
- ``dop853``, ``tangent (dop853)``, ``tangent (rk4)``: the reference kernels
  (``compile_reference``).

The groups run in that order in one process, so a small function two groups share (an
energy, a peak test) is charged to the first; in the workflow the absorbers' compile job
likewise loads the paper's from the cache.  A listener on numba's compile events also
charges every compiled function (by module and name) its own (exclusive) CPU seconds:
typing, lowering and its share of LLVM's work, without the functions it compiles on the
way.

Prints the medians of ``--pairs`` runs; with ``--base``, the same for another commit,
checked out into a temporary git worktree and run alternately with this checkout (base
first, A B A B), and the median of the paired ratios.  The calls are the compile jobs'
own, written here with the package's public entry points only (not imported from the job
scripts), so that the tool measures older commits too, back to the translational
absorbers' arrival (2026-12-15).
"""
import argparse
import contextlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_pair import base_checkout  # tools/, the script's own folder

ROOT = Path(__file__).resolve().parent.parent
GROUPS = ("rk4", "rk4 translational", "dop853", "tangent (dop853)", "tangent (rk4)")


def _calls():
    """{group: the call that compiles it}, as the compile jobs make them."""
    from vivnes.study.cases import run_with_baseline
    from vivnes.numerics.dop853 import simulate_dop853
    from vivnes.numerics.integrate import simulate
    from vivnes.numerics.lyapunov import tangent_lyapunov
    from vivnes.model.params import Parameters

    p = Parameters(tau_end=2.0, tau_permanent=1.0)

    def rk4():
        run_with_baseline([p], record=True)
        run_with_baseline([p])
        run_with_baseline([p], lyapunov=False)

    return {"rk4": rk4,
            "rk4 translational": lambda: simulate([p.replace(absorber="tmd", f=1.0, zeta_a=0.1),
                                                   p.replace(absorber="cubic", zeta_a=0.1, kappa=1.0)]),
            "dop853": lambda: simulate_dop853(p),
            "tangent (dop853)": lambda: tangent_lyapunov(p),
            "tangent (rk4)": lambda: tangent_lyapunov(p, trajectory="rk4")}


def exclusive(events: list[tuple]) -> dict:
    """{function: exclusive seconds} from (kind, name, time) events, kind "s" (a compile
    starts) or "e" (it ends), properly nested: each function is charged its own time, not
    that of the functions compiled while it compiles."""
    stack, out = [], {}
    for kind, name, t in events:
        if kind == "s":
            if stack:
                stack[-1][2] += t - stack[-1][1]
            stack.append([name, t, 0.0])
        else:
            n, t0, own = stack.pop()
            out[n] = out.get(n, 0.0) + own + t - t0
            if stack:
                stack[-1][1] = t
    if stack:
        raise ValueError(f"compile events not nested: {[s[0] for s in stack]} never ended")
    return out


def _name(ev) -> str:
    """The compiled function's module (without the package) and qualified name."""
    fn = ev.data["dispatcher"].py_func
    return f"{(fn.__module__ or '?').removeprefix('vivnes.')}.{fn.__qualname__}"


def measure() -> dict:
    """This process's compile costs: {"import": s, "groups": {group: s}, "functions": {name: s}}
    (CPU seconds).  Run it with an empty numba cache."""
    from numba.core import event

    events = []

    class Listener(event.Listener):
        def on_start(self, ev):
            events.append(("s", _name(ev), time.process_time()))

        def on_end(self, ev):
            events.append(("e", _name(ev), time.process_time()))

    event.register("numba:compile", Listener())
    c0 = time.process_time()
    calls = _calls()
    out = {"import": time.process_time() - c0, "groups": {}}
    for group in GROUPS:
        c0 = time.process_time()
        calls[group]()
        out["groups"][group] = time.process_time() - c0
    out["functions"] = exclusive(events)
    return out


def run(src: Path) -> dict:
    """:func:`measure` in a child process on the package under ``src``, with an empty cache."""
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "PYTHONPATH": str(src), "NUMBA_CACHE_DIR": cache}
        out = subprocess.run([sys.executable, __file__, "--child"], env=env, capture_output=True,
                             text=True)
    if out.returncode != 0:
        raise RuntimeError(f"compiling the package under {src} failed:\n{out.stderr[-3000:]}")
    return json.loads(out.stdout.splitlines()[-1])


def _median(runs: list[dict], key: str) -> dict:
    names = set().union(*(r[key] for r in runs))
    return {n: statistics.median(r[key].get(n, 0.0) for r in runs) for n in names}


def report(head: list[dict], base: list[dict] | None, top: int) -> str:
    """The tables: per group (and, with ``base``, the paired ratio), then the ``top``
    functions of this checkout."""
    lines = [f"compile from an empty cache, CPU seconds, medians of {len(head)} runs"]
    g = _median(head, "groups")
    if base:
        gb = _median(base, "groups")
        lines += ["| kernel | base | this | this / base |", "|---|---|---|---|"]
        for k in GROUPS:
            ratio = statistics.median(h["groups"][k] / b["groups"][k] for h, b in zip(head, base))
            lines.append(f"| {k} | {gb[k]:.2f} | {g[k]:.2f} | {ratio:.2f} |")
        total = [sum(r["groups"].values()) for r in head], [sum(r["groups"].values()) for r in base]
        lines.append(f"| all | {statistics.median(total[1]):.2f} | {statistics.median(total[0]):.2f} | "
                     f"{statistics.median(h / b for h, b in zip(*total)):.2f} |")
    else:
        lines += ["| kernel | CPU s |", "|---|---|"] + [f"| {k} | {g[k]:.2f} |" for k in GROUPS]
        lines.append(f"| all | {statistics.median(sum(r['groups'].values()) for r in head):.2f} |")
    lines.append(f"(imports before compiling: {statistics.median(r['import'] for r in head):.2f} s)")
    f = _median(head, "functions")
    lines += ["", f"the {top} costliest compiled functions of this checkout (exclusive CPU s)",
              "| function | CPU s |", "|---|---|"]
    lines += [f"| {n} | {s:.2f} |" for n, s in sorted(f.items(), key=lambda x: -x[1])[:top]]
    return "\n".join(lines)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--pairs", type=int, default=3, help="runs per side (default 3)")
    ap.add_argument("--base", help="a commit to pair against")
    ap.add_argument("--top", type=int, default=12, help="functions listed (default 12)")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(measure()))
        return
    if args.pairs < 1 or args.top < 0:
        ap.error("--pairs must be >= 1 and --top >= 0")
    head, base = [], []
    with base_checkout(args.base) if args.base else contextlib.nullcontext() as base_src:
        for i in range(args.pairs):
            if args.base:
                base.append(run(base_src))
            head.append(run(ROOT / "src"))
            print(f"run {i + 1} of {args.pairs} done", file=sys.stderr, flush=True)
    print(report(head, base or None, args.top))


if __name__ == "__main__":
    main()
