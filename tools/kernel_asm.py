"""What the paper's RK4 kernel compiles to: its largest basic blocks, counted, and what
LLVM's machine-code analyser makes of them.

    python tools/kernel_asm.py [--top 3] [--mca llvm-mca-14] [--keep DIR]

Compiles the RK4 kernel of the rotational NES and the locked baseline from an empty numba
cache (a temporary ``NUMBA_CACHE_DIR``: a cached kernel keeps no code to inspect), takes
its assembly with numba's ``inspect_asm`` inside :func:`vivnes.jit.target.rk4_compile_options`
(the options it compiled under), and splits it into basic blocks.  For the ``--top``
largest (the lane loops: one RK4 step of 8 lanes on AVX2, 16 on AVX-512, is one block) it
prints the instructions, the vector additions and subtractions, multiplications and
divisions (``vivnes.bench.LOOP_OPS`` is counted this way), and the moves to and from the
stack (spills and reloads).

With ``--mca`` (a program name or path, e.g. ``llvm-mca-14`` from Debian's ``llvm-14``), it
also runs LLVM's machine-code analyser on each block for this machine's CPU
(``-mcpu``, numba's host name), once for one iteration and once for 100, and prints the
cycles of each and the block's resource bound (``Block RThroughput``): the cycles one
iteration needs when its dependency chains are its limit, the cycles an iteration adds when
many run back to back, and the cycles the CPU's execution ports alone would need.
``--keep DIR`` writes each block as ``block<i>.s`` there.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

_VECTOR = re.compile(r"%[yz]mm\d+")
COUNTED = {"add/sub": ("vaddpd", "vsubpd"), "mul": ("vmulpd",), "div": ("vdivpd",)}


def blocks(asm: str) -> list[list[str]]:
    """The basic blocks of ``asm`` (AT&T syntax, as numba prints it), each its
    instructions without comments, labels and assembler directives, largest first."""
    out, cur = [], []
    for line in asm.splitlines():
        s = line.split("#")[0].strip()
        if s.endswith(":"):  # a label (instructions never end so)
            out.append(cur)
            cur = []
        elif s and not s.startswith("."):
            cur.append(s)
    out.append(cur)
    return sorted((b for b in out if b), key=len, reverse=True)


def counts(block: list[str]) -> dict[str, int]:
    """The block's instructions, vector arithmetic by kind (:data:`COUNTED`, ``ymm`` or
    ``zmm`` operands) and moves to or from the stack (``(%rsp)``)."""
    mnemonic = Counter(ins.split()[0] for ins in block if _VECTOR.search(ins))
    out = {"instructions": len(block)}
    for kind, names in COUNTED.items():
        out[kind] = sum(mnemonic[n] for n in names)
    out["stack moves"] = sum(1 for ins in block if ins.split()[0].startswith("vmov") and "(%rsp)" in ins)
    return out


def mca(block: list[str], program: str, cpu: str, iterations: int) -> dict[str, float]:
    """``Total Cycles`` and ``Block RThroughput`` of ``program`` (llvm-mca) on the block,
    branches left out (the block is the loop body), for ``iterations`` iterations."""
    text = "\n".join(ins for ins in block if not ins.startswith("j")) + "\n"
    run = subprocess.run([program, f"-mcpu={cpu}", f"-iterations={iterations}"], input=text,
                         capture_output=True, text=True, check=True)
    found = dict(re.findall(r"^(Total Cycles|Block RThroughput):\s+([\d.]+)", run.stdout, re.M))
    return {k: float(v) for k, v in found.items()}


def kernel_asm() -> str:
    """The assembly of the paper's RK4 kernel, compiled now (the cache must be empty)."""
    from vivnes.jit.target import rk4_compile_options
    from vivnes.model.params import Parameters
    from vivnes.numerics.integrate import _integrate_blocks, simulate

    simulate([Parameters(tau_end=2.0, tau_permanent=1.0)])
    with rk4_compile_options():
        return "".join(_integrate_blocks.inspect_asm().values())


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--top", type=int, default=3, help="how many of the largest blocks")
    ap.add_argument("--mca", help="llvm-mca to run on each block (e.g. llvm-mca-14)")
    ap.add_argument("--keep", type=Path, help="write each block as block<i>.s here")
    args = ap.parse_args(argv)
    if args.top < 1:
        ap.error(f"--top must be at least 1, got {args.top}")
    with tempfile.TemporaryDirectory() as cache:
        os.environ["NUMBA_CACHE_DIR"] = cache  # before numba is imported: compile, not load
        top = blocks(kernel_asm())[:args.top]
        import llvmlite.binding as llvm

        cpu = llvm.get_host_cpu_name()
    print(f"CPU {cpu}; the RK4 kernel's {len(top)} largest basic blocks")
    for i, block in enumerate(top):
        c = counts(block)
        print(f"block {i}: " + ", ".join(f"{v} {k}" for k, v in c.items()))
        if args.keep:
            args.keep.mkdir(parents=True, exist_ok=True)
            (args.keep / f"block{i}.s").write_text("\n".join(block) + "\n")
        if args.mca:
            one, many = (mca(block, args.mca, cpu, n) for n in (1, 100))
            print(f"  llvm-mca: one iteration {one['Total Cycles']:.0f} cycles, 100 iterations "
                  f"{many['Total Cycles'] / 100:.0f} cycles each, resource bound "
                  f"{many['Block RThroughput']:.0f} cycles")


if __name__ == "__main__":
    sys.exit(main())
