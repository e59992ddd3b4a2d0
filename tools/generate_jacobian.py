"""Write ``src/vivnes/numerics/jacobian.py``: Eq. (2)'s right-hand side and its Jacobian,
derived by sympy (``vivnes.numerics.symbolic.equations``) and printed as a numba kernel.

    python tools/generate_jacobian.py

Run it after an edit of ``equations``; ``tests/test_lyapunov.py`` fails until the file is
what sympy generates.
"""
import importlib.util
from pathlib import Path

from vivnes.numerics.symbolic import JACOBIAN_MODULE, jacobian_source

if __name__ == "__main__":
    path = Path(importlib.util.find_spec(JACOBIAN_MODULE).origin)
    path.write_text(jacobian_source())
    print(f"wrote {path}")
