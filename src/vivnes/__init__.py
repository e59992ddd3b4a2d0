"""vivnes: cylinder VIV with a rotational nonlinear energy sink (wake-oscillator model)."""
from importlib.metadata import PackageNotFoundError as _PackageNotFoundError
from importlib.metadata import version as _version

from .params import FIELDS, STATE_NAMES, ParameterError, Parameters, U_at_Omega

try:
    __version__ = _version("vivnes")
except _PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

_LAZY = {"BatchResult": "integrate", "simulate": "integrate"}  # numba is imported on first use


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["FIELDS", "ParameterError", "Parameters", "STATE_NAMES", "U_at_Omega",
           "BatchResult", "simulate"]
