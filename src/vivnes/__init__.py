"""vivnes: cylinder VIV with a rotational nonlinear energy sink (wake-oscillator model)."""
from vivnes.model.params import FIELDS, STATE_NAMES, ParameterError, Parameters, U_at_Omega

#: names imported on first use: numba is not imported with the package
_LAZY = {"BatchResult": "numerics.integrate", "simulate": "numerics.integrate"}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    if name == "__version__":  # looked up on first use: importlib.metadata costs every job ~0.06 s
        from importlib.metadata import PackageNotFoundError, version

        try:
            return version("vivnes")
        except PackageNotFoundError:  # running from a source tree that was never installed
            return "0+unknown"
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["FIELDS", "ParameterError", "Parameters", "STATE_NAMES", "U_at_Omega",
           "BatchResult", "simulate"]
