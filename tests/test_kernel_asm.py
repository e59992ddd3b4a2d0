"""tools/kernel_asm.py: basic blocks and their counts read from numba's assembly, and
llvm-mca's report read back."""
import sys
from pathlib import Path

import numpy as np
from numba import njit

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
from kernel_asm import blocks, counts, mca  # noqa: E402


def _loop(x, y, out):
    for i in range(x.shape[0]):
        out[i] = (x[i] * y[i] + 1.0) / (x[i] - y[i])


def test_the_vector_loop_is_the_largest_block_and_its_arithmetic_is_counted():
    """A loop compiled here (not cached): its vectorised body does one multiplication,
    one addition, one subtraction and one division per element, so the block with the
    most vector divisions holds as many multiplications and twice as many additions and
    subtractions; stack moves and scalar remainders are not counted as vector arithmetic."""
    fn = njit(error_model="numpy")(_loop)
    x = np.linspace(1.0, 2.0, 64)
    fn(x, x[::-1].copy(), np.empty_like(x))
    found = blocks("".join(fn.inspect_asm().values()))
    assert all(len(a) >= len(b) for a, b in zip(found, found[1:]))
    assert not any(ins.endswith(":") or ins.startswith(".") for b in found for ins in b)
    body = max(found, key=lambda b: counts(b)["div"])
    c = counts(body)
    assert c["div"] >= 1 and c["mul"] == c["div"] and c["add/sub"] == 2 * c["div"]
    assert c["instructions"] == len(body)


def test_counts_of_a_written_block():
    block = ["vmulpd %ymm1, %ymm2, %ymm3", "vaddpd %ymm1, %ymm2, %ymm3", "vsubpd %zmm1, %zmm2, %zmm3",
             "vmulsd %xmm1, %xmm2, %xmm3", "vmovupd %ymm0, 1200(%rsp)", "vmovupd 32(%rsp), %ymm4",
             "vmovupd (%r15,%rax,8), %ymm5", "vdivpd %ymm1, %ymm2, %ymm3"]
    assert counts(block) == {"instructions": 8, "add/sub": 2, "mul": 1, "div": 1, "stack moves": 2}


def test_llvm_mca_gets_the_block_without_its_branch_and_its_report_is_read(tmp_path):
    fake = tmp_path / "fake-mca"
    fake.write_text(f"#!{sys.executable}\nimport sys\nlines = sys.stdin.read().splitlines()\n"
                    "assert not any(l.startswith('j') for l in lines), lines\n"
                    "n = int(sys.argv[2].split('=')[1])\n"
                    "print('Iterations:        %d' % n)\nprint('Total Cycles:      %d' % (n * len(lines)))\n"
                    "print('Block RThroughput: 1.5')\n")
    fake.chmod(0o755)
    got = mca(["vaddpd %ymm1, %ymm2, %ymm3", "vmulpd %ymm1, %ymm2, %ymm3", "jne .LBB0_1"], str(fake),
              "znver3", 100)
    assert got == {"Total Cycles": 200.0, "Block RThroughput": 1.5}
