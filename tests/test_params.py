import math

import numpy as np
import pytest

from vivnes import ParameterError, Parameters, U_at_Omega


@pytest.mark.parametrize("kw, field", [
    (dict(r_r=0.0), "r_r"), (dict(r_r=-0.1), "r_r"), (dict(m_r=-0.01), "m_r"),
    (dict(dt=0.0), "dt"), (dict(dt=-0.1), "dt"), (dict(U=math.nan), "U"),
    (dict(D=math.inf), "D"), (dict(tau_end=500.0), "tau_end"), (dict(zeta="0.1"), "zeta"),
])
def test_invalid_values_name_the_field(kw, field):
    with pytest.raises(ParameterError, match=field):
        Parameters(**kw)


def test_derived_quantities():
    p = Parameters(m_r=0.3, U=1.2)
    assert p.a == pytest.approx(0.3 / 1.3)
    assert p.omega == pytest.approx(62.8 / math.sqrt(1.3))
    assert p.Omega == pytest.approx(2 * math.pi * 0.2 * 1.2 / 0.03 / p.omega)
    assert p.c_d == pytest.approx(1.225 * 0.03 * 1.2 * 1.2 / (2 * 0.044 * 1.3 * p.omega))
    assert p.c_l == pytest.approx(1.225 * 0.3 * 1.2 ** 2 / (4 * 0.044 * 1.3 * p.omega ** 2))
    assert p.replace(U=U_at_Omega(1.0, p)).Omega == pytest.approx(1.0)


def test_replace_checks_as_construction_does():
    """replace() checks only what changed (and the rules between fields), yet gives the
    object and the errors a fresh construction gives."""
    import dataclasses

    p = Parameters(m_r=0.2, U=1.4)
    for changes in ({"m_r": 0.3}, {"U": np.float64(1.25), "r_r": np.int64(1)}, {"dt": 0.05, "tau_end": 3000}):
        q, ref = p.replace(**changes), Parameters(**{**p.asdict(), **changes})
        assert q == ref and hash(q) == hash(ref) and q.__dict__ == ref.__dict__
        assert all(type(v) is float for k, v in q.__dict__.items() if k != "absorber")
        assert q == dataclasses.replace(p, **changes)
    for bad in ({"m_r": -0.1}, {"U": float("nan")}, {"tau_permanent": 5000.0}, {"dt": True},
                {"D": 1e-320}, {"zeta_theta": -1.0, "m_r": -1.0}):
        with pytest.raises(ParameterError) as fresh:
            Parameters(**{**p.asdict(), **bad})
        with pytest.raises(ParameterError) as replaced:
            p.replace(**bad)
        assert str(replaced.value) == str(fresh.value)
    with pytest.raises(TypeError, match="unknown fields"):
        p.replace(diameter=0.03)
