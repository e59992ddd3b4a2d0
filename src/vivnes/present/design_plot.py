"""One design outside the workflow: the units of its results, and its regime figure.

``python -m vivnes simulate`` writes one design's time series with its locked baseline's
eta (``eta_LO``) and the results in the file's metadata; :func:`plot_run` draws from such a
file the figure of Figs 2-6 (:func:`vivnes.present.plotting.regime_figure`), with no integration.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

from vivnes.model.params import ABSORBER_FIELDS, FIELDS

#: Units of the results of :func:`vivnes.study.cases.summary_record` and of the derived groups of
#: :meth:`vivnes.model.params.Parameters.derived` ("-": dimensionless; A by D, energies by k D^2).
RESULT_UNITS = {
    "A": "-", "A_LO": "-", "S": "-", "E_LO": "-", "E_NES": "-", "E": "-", "nes_share": "%",
    "lyapunov": "1/tau", "revolutions": "turns", "tau_blowup": "-", "U_r": "-",
    "absorber_share": "%", "E_absorber": "-", "stroke": "-", "every": "samples",
    "a": "-", "omega": "rad/s", "k": "N/m per m", "omega_f": "rad/s", "Omega": "-", "mu": "-",
    "c_d": "-", "c_l": "-",
    # the RK4 step bound (vivnes.model.stepbound) and the --check rerun at dt/2
    "dt_bound": "-", "check_dt": "-", "check_A": "-", "check_dA": "-",
}

#: What :func:`plot_run` needs from the file's metadata (what ``regime_figure`` reads).
FIGURE_KEYS = ("m_r", "r_r", "zeta_theta", "U", "Omega", "regime", "A", "A_LO", "S", "tau_permanent")


class RunFileError(ValueError):
    """A file :func:`plot_run` cannot draw; the message is one line naming the file."""


def units(record: dict) -> dict[str, str]:
    """The unit of every number in ``record`` (a ``simulate`` result): the parameters'
    from :data:`vivnes.model.params.FIELDS`, the results' and derived groups' from
    :data:`RESULT_UNITS`.  Raises KeyError for a number whose unit is not known."""
    known = {name: spec.unit for name, spec in FIELDS.items()} | RESULT_UNITS
    return {k: known[k] for k, v in record.items()
            if k in known or (isinstance(v, (int, float)) and not isinstance(v, bool))}


def _figure_inputs(path: str | os.PathLike):
    from vivnes.io import CorruptFileError, read_metadata, read_parquet
    from vivnes.present.plotting import TIMESERIES_COLUMNS

    try:
        ts, info = read_parquet(path), read_metadata(path)
    except CorruptFileError as exc:  # a text file, say: not a complete Parquet file
        raise RunFileError(f"{path}: {exc.reason}") from None
    except OSError as exc:
        raise RunFileError(f"{path}: {exc.strerror or exc}") from None
    absorber = info.get("absorber") or "rotational"  # the figure names each absorber's own fields
    own = ABSORBER_FIELDS.get(absorber, ABSORBER_FIELDS["rotational"])
    keys = [k for k in FIGURE_KEYS if k not in ABSORBER_FIELDS["rotational"]] + list(own)
    missing = [c for c in TIMESERIES_COLUMNS if c not in ts.columns]
    missing += [f"metadata {k}" for k in keys if k not in info]
    if missing:
        raise RunFileError(f"{path}: not a `vivnes simulate` output (no {', '.join(missing)}); "
                           "write one with `python -m vivnes simulate --out FILE`")
    return ts[list(TIMESERIES_COLUMNS)], info


def plot_run(path: str | os.PathLike, pdf: str | os.PathLike, **style) -> tuple[str, str]:
    """Draw the regime figure of the ``simulate`` output ``path`` into ``pdf`` and the PNG
    beside it (the same name, ``.png``); ``style``: ``regime_figure``'s ``width_in``,
    ``height_in`` [in], ``fontsize`` [pt].  Returns the two paths written.

    A design has no name from the paper, so the figure's title gives the classifier's
    regime only.  Raises :class:`RunFileError` for a file without what the figure needs."""
    if Path(pdf).suffix.lower() != ".pdf":
        raise RunFileError(f"-o {pdf}: give a name ending in .pdf (its .png is written beside it)")
    png = str(Path(pdf).with_suffix(".png"))
    if os.path.abspath(path) in (os.path.abspath(pdf), os.path.abspath(png)):
        raise RunFileError(f"-o {pdf}: would overwrite the run file {path}")
    ts, info = _figure_inputs(path)
    from vivnes.present.plotting import regime_figure, save_figure

    info = {**info, "expected": info["regime"]}
    for k in ("A", "A_LO", "S"):  # JSON null (a blow-up): NaN, which the figure formats
        info[k] = math.nan if info[k] is None else info[k]
    save_figure(regime_figure(ts, info, **style), pdf, png)
    return str(pdf), png
