"""sin and cos of one angle with one shared range reduction, inlined where it is called.

The integrator needs sin(theta) and cos(theta) four times per RK4 step; as two
separate libm calls they were over half of its run time.  This is the
FreeBSD/musl (fdlibm) algorithm: Cody-Waite reduction by pi/2 in two rounds
(good to ~118 bits, ample for |x| <= REDUCE_MAX = 2^20 pi/2 ~ 1.6e6 rad), then the
fdlibm minimax kernels on [-pi/4, pi/4], with the quadrant chosen without
branches.  Its error is below 1 ulp, as libm's; ``tests/test_trig.py`` holds
it against :func:`math.sin` / :func:`math.cos`.  It is not valid beyond
REDUCE_MAX: the integrator treats |theta| > REDUCE_MAX as a blow-up.
"""
from __future__ import annotations

import math

import numpy as np

from vivnes.jit.target import njit

_INVPIO2 = 6.36619772367581382433e-01
_PIO2_1 = 1.57079632673412561417e+00   # first 33 bits of pi/2
_PIO2_2 = 6.07710050630396597660e-11   # second 33 bits
_PIO2_2T = 2.02226624879595063154e-21  # pi/2 - (_PIO2_1 + _PIO2_2)
REDUCE_MAX = 1647099.3291652855  # 2^20 * pi/2

_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


@njit(cache=True, inline="always", error_model="numpy")
def sincos(x):
    """(sin x, cos x) for a float |x| <= REDUCE_MAX [rad], each within 1 ulp."""
    fn = math.floor(x * _INVPIO2 + 0.5)
    t = x - fn * _PIO2_1
    w = fn * _PIO2_2
    r = t - w
    w = fn * _PIO2_2T - ((t - r) - w)
    y0 = r - w
    y1 = (r - y0) - w
    # kernels on [-pi/4, pi/4], y1 the tail of the reduced argument
    z = y0 * y0
    v = z * y0
    rs = _S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))
    ks = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * _S1)
    zz = z * z
    rc = z * (_C1 + z * (_C2 + z * _C3)) + zz * zz * (_C4 + z * (_C5 + z * _C6))
    hz = 0.5 * z
    wc = 1.0 - hz
    kc = wc + (((1.0 - wc) - hz) + (z * rc - y0 * y1))
    # quadrant n: (sin, cos) = (ks, kc), (kc, -ks), (-ks, -kc), (-kc, ks); branch-free
    n = np.int64(fn) & 3
    odd = (n & 1) == 1
    sign_s = 1.0 - 2.0 * ((n >> 1) & 1)
    sign_c = 1.0 - 2.0 * (((n + 1) >> 1) & 1)
    return sign_s * (kc if odd else ks), sign_c * (ks if odd else kc)
