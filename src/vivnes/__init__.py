"""vivnes: cylinder VIV with a rotational nonlinear energy sink (wake-oscillator model)."""
from .params import FIELDS, ParameterError, Parameters, STATE_NAMES, U_at_Omega
from .integrate import BatchResult, simulate

__all__ = ["FIELDS", "ParameterError", "Parameters", "STATE_NAMES", "U_at_Omega",
           "BatchResult", "simulate"]
