"""Write ``src/vivnes/numerics/jacobian.py``: Eq. (2)'s right-hand side and its Jacobian,
derived by sympy (``vivnes.numerics.symbolic.equations``) and printed as a numba kernel.

    python tools/generate_jacobian.py

Run it after an edit of ``equations``; ``tests/test_lyapunov.py`` fails until the file is
what sympy generates.
"""
from vivnes.numerics.symbolic import JACOBIAN_FILE, jacobian_source

if __name__ == "__main__":
    JACOBIAN_FILE.write_text(jacobian_source())
    print(f"wrote {JACOBIAN_FILE}")
