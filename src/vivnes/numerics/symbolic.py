"""Eq. (2) derived symbolically (sympy), and the compiled module printed from it.

:func:`equations` solves the two coupled lines of Eq. (2) as written for the
accelerations, independently of :func:`vivnes.model.equations.eom_nes`, and gives the
first-order system and its Jacobian; :func:`jacobian_source` prints both as the numba
kernel of :mod:`vivnes.numerics.jacobian` (``tools/generate_jacobian.py`` writes it), which
the tangent-linear method of :mod:`vivnes.numerics.lyapunov` calls.  sympy is imported only
here, and only when these are called: never by a job.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

#: Coefficients of Eq. (2), in the order the compiled functions take them.
COEFFICIENTS = ("a", "r_r", "zeta", "c_d", "c_l", "zeta_theta", "lam", "Omega", "A0")


@lru_cache(maxsize=1)
def equations():
    """Eq. (2) as a first-order system, symbolically: ``(x, c, f, J)``.

    ``x``: the six state symbols (eta, eta', theta, theta', q, q'); ``c``: the
    coefficient symbols of :data:`COEFFICIENTS`; ``f``: the 6x1 right-hand side
    dx/dtau; ``J``: its 6x6 Jacobian df/dx.  The accelerations are obtained by
    solving the two coupled lines of Eq. (2) for eta'' and theta'' with sympy::

        eta'' + (2 zeta + c_d) eta' + eta - c_l q = a r_r (theta'' sin(theta) + theta'^2 cos(theta))
        theta'' + 2 zeta_theta theta'           = (1 / r_r) eta'' sin(theta)
        q'' + lam Omega (q^2 - 1) q' + Omega^2 q = A0 eta''
    """
    import sympy as sp

    x = sp.symbols("eta eta_d theta theta_d q q_d")
    c = sp.symbols(" ".join(COEFFICIENTS))
    eta, eta_d, th, th_d, q, q_d = x
    a, r_r, zeta, c_d, c_l, zt, lam, Om, A0 = c
    edd, tdd = sp.symbols("eta_dd theta_dd")
    line1 = sp.Eq(edd + (2 * zeta + c_d) * eta_d + eta - c_l * q,
                  a * r_r * (tdd * sp.sin(th) + th_d ** 2 * sp.cos(th)))
    line2 = sp.Eq(tdd + 2 * zt * th_d, edd * sp.sin(th) / r_r)
    sol = sp.solve([line1, line2], [edd, tdd], dict=True)[0]
    qdd = -lam * Om * (q ** 2 - 1) * q_d - Om ** 2 * q + A0 * sol[edd]
    f = sp.Matrix([eta_d, sol[edd], th_d, sol[tdd], q_d, qdd])
    return x, c, f, f.jacobian(sp.Matrix(x))


JACOBIAN_FILE = Path(__file__).with_name("jacobian.py")  # the generated module of fj, beside this one
_JACOBIAN_HEADER = '''"""``fj``: the right-hand side of Eq. (2) and its Jacobian, one compiled function.

Generated from :func:`vivnes.numerics.symbolic.equations` (sympy) by
``python tools/generate_jacobian.py``; do not edit (``tests/test_lyapunov.py`` checks that
it is what sympy generates now).  ``fj(x0..x5, c0..c8)`` takes the state (eta, eta',
theta, theta', q, q') and the values of ``vivnes.numerics.symbolic.COEFFICIENTS`` and
returns 42 floats: dx/dtau (6) and J = df/dx row by row (36).
"""
from math import cos, sin

from vivnes.jit.target import njit


@njit(cache=True, error_model="numpy")
'''


def jacobian_source() -> str:
    """The source of :data:`JACOBIAN_FILE` (:mod:`vivnes.numerics.jacobian`): the
    right-hand side and Jacobian of :func:`equations`, common subexpressions eliminated and
    printed by sympy's ``lambdify`` (Python's ``math``; constant entries as floats, so that
    ``fj`` returns 42 floats), as a numba kernel cached on disk like the others.  Committed,
    so that no job imports sympy or compiles it at run time."""
    import inspect

    import sympy as sp

    x, c, f, J = equations()
    exprs = tuple(sp.Float(e) if e.is_Number else e for e in (*f, *J))
    fn = sp.lambdify(list(x) + list(c), exprs, modules="math", cse=True)
    body = inspect.getsource(fn).replace("def _lambdifygenerated(", "def fj(", 1)
    return _JACOBIAN_HEADER + body
