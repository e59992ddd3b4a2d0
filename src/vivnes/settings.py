"""Build library objects from plain settings (the sections of ``config.yaml``).

Knows the layout of the configuration's ``physics``, ``run`` and
``classifier`` sections, nothing of Snakemake.
"""
from __future__ import annotations

import numpy as np

from .params import Parameters
from .regimes import RegimeThresholds

_SIM_KEYS = ("max_peaks", "blowup_bound", "lyap_d0", "lyap_renorm")


def parameters(physics: dict, run: dict, **design: float) -> Parameters:
    """Parameters from the ``physics`` and ``run`` sections plus the design
    fields (m_r, r_r, zeta_theta, U, ...)."""
    fields = dict(physics)
    fields.update({k: run[k] for k in ("tau_end", "dt", "tau_permanent")})
    fields.update(run.get("initial", {}))
    fields.update(design)
    return Parameters(**{k: float(v) for k, v in fields.items()})


def simulate_options(run: dict) -> dict:
    """Keyword arguments of :func:`vivnes.integrate.simulate` from the ``run`` section."""
    return {k: run[k] for k in _SIM_KEYS if k in run}


def thresholds(classifier: dict) -> RegimeThresholds:
    return RegimeThresholds(**{k: float(v) for k, v in classifier.items()})


def grid(spec: dict) -> np.ndarray:
    """An evenly spaced grid {start, stop, n}, both ends included."""
    if not spec["stop"] > spec["start"]:
        raise ValueError(f"grid: stop ({spec['stop']}) must be greater than start ({spec['start']})")
    return np.linspace(float(spec["start"]), float(spec["stop"]), int(spec["n"]))
