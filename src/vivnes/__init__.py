"""vivnes: cylinder VIV with a rotational nonlinear energy sink (wake-oscillator model)."""
from importlib.metadata import PackageNotFoundError as _PackageNotFoundError, version as _version

try:
    __version__ = _version("vivnes")
except _PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

from .params import FIELDS, ParameterError, Parameters, STATE_NAMES, U_at_Omega
from .integrate import BatchResult, simulate

__all__ = ["FIELDS", "ParameterError", "Parameters", "STATE_NAMES", "U_at_Omega",
           "BatchResult", "simulate"]
