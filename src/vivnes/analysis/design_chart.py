"""The design chart's verdicts (issue 35, items 2 and 4; docs/model.md §20.7): the winner of each
cylinder and added-mass budget, without and with a stroke limit, the stated rules read on the
chart, the absorber's stroke, the swarm seeds' spread and the residual-stroke Pareto front.
Pure arithmetic."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from vivnes.analysis import absorber_verdicts
from vivnes.analysis.griffin import mass_ratio

#: Where the chart's claims are judged (the ``where`` column of a claims table).
WHERE = "design chart"

#: The absorber study's rows by family.
TMD_ROWS = ("tmd", "tmd_den_hartog")
NES_ROWS = ("rotational_nes", "rotational_nes_paper", "cubic_nes")
ROTATIONAL_ROWS = ("rotational_nes", "rotational_nes_paper")
#: What a verdict's evidence says where a winner's lead is smaller than the seeds' spread.
WITHIN_SPREAD = "within the swarm's spread"
#: The entry of ``cylinders.m_star`` that is the paper's own cylinder: ``physics``' m and rho, so
#: m* = m / (rho pi D^2 / 4) (50.8 for the paper's 0.044 kg/m in air at D = 0.03 m).
PAPER = "paper"
#: The ``objective`` of the chart's rows: optimised for S over the cell's own lock-in, or (at the
#: paper's cell only) for the paper's band S, as the absorber study.
LOCKIN, BAND = "lockin", "band"


def m_star_value(entry, m: float, rho: float, D: float) -> float:
    """The mass ratio [-] of one ``cylinders.m_star`` entry: a number, or :data:`PAPER` for the
    cylinder of ``m`` [kg/m], ``rho`` [kg/m^3] and ``D`` [m] (``physics``); inf where D^2
    underflows (a D that the configuration checks refuse for its frequency)."""
    if entry != PAPER:
        return float(entry)
    with np.errstate(divide="ignore", over="ignore"):
        return float(mass_ratio(m, rho, D))


def paper_cell_index(m_stars, zetas, zeta: float) -> int | None:
    """The index of the paper's cell among the chart's cells (``m_stars`` then ``zetas``, the
    order of :func:`vivnes.study.design.chart_cells`): the :data:`PAPER` entry of ``m_stars`` at the
    entry of ``zetas`` equal to the paper's ``zeta`` (``physics.zeta``, exactly); None if the grid
    has no such cell."""
    m_stars, zetas = list(m_stars), [float(z) for z in zetas]
    if PAPER not in m_stars or float(zeta) not in zetas:
        return None
    return m_stars.index(PAPER) * len(zetas) + zetas.index(float(zeta))


def stroke_over_D(kind, r_r, x_min, x_max):
    """The stroke [D]: the largest distance of the absorber mass from the centre of its swing,
    relative to the cylinder, from the range ``[x_min, x_max]`` of the absorber's coordinate over
    the permanent regime (arrays, one entry per run; ``kind`` ``Parameters.absorber``).

    * a translational absorber (``tmd``, ``cubic``; x = xi = (y_a - y)/D, its spring's rest at
      xi = 0): ``max(|x_min|, |x_max|)``;
    * the rotational NES (x = theta [rad], the mass at r_r = r_0/D from the cylinder's axis): the
      chord from the middle of the arc swept to its end, ``2 r_r sin(min(x_max - x_min, 2 pi)/4)``;
      for a small swing r_r times its angular amplitude, and 2 r_r (the circle's diameter) once it
      turns a full revolution.

    NaN where the range is (a blown-up run)."""
    kind = np.asarray(kind)
    x_min, x_max = np.asarray(x_min, float), np.asarray(x_max, float)
    with np.errstate(invalid="ignore"):
        span = np.minimum(x_max - x_min, 2.0 * math.pi)
        chord = 2.0 * np.asarray(r_r, float) * np.sin(span / 4.0)
        out = np.where(kind == "rotational", chord, np.maximum(np.abs(x_min), np.abs(x_max)))
    return np.where(np.isnan(x_min) | np.isnan(x_max), np.nan, out)


def max_theta_rate(kind, x_dot_abs_max):
    """The rotational NES's largest rotation rate max |theta'| [rad per unit tau, tau = omega t]
    (NaN for the translational absorbers)."""
    return np.where(np.asarray(kind) == "rotational", np.asarray(x_dot_abs_max, float), np.nan)


def band_max(values, n_flow: int) -> np.ndarray:
    """Per design, the largest of its ``n_flow`` consecutive runs' ``values`` (design-major);
    NaN if any is NaN (a point that blew up)."""
    return np.asarray(values, float).reshape(-1, int(n_flow)).max(axis=1)


def seed_spread(S) -> float:
    """The spread of the best S over swarm seeds: max - min (0 for one seed) [-]."""
    S = np.asarray(S, float)
    return float(S.max() - S.min())


def pareto_front(stroke, residual) -> np.ndarray:
    """Which points are on the front of (stroke, residual), both minimised: no other point has a
    stroke and a residual both no larger, one of them smaller.  NaN points are never on it."""
    x, y = np.asarray(stroke, float), np.asarray(residual, float)
    ok = np.isfinite(x) & np.isfinite(y)
    front = np.zeros(len(x), bool)
    for i in np.flatnonzero(ok):
        worse = ok & (x <= x[i]) & (y <= y[i]) & ((x < x[i]) | (y < y[i]))
        front[i] = not worse.any()
    return front


def _spread(row) -> float:
    """A row's seed spread (NaN: none, as for a row no swarm optimised)."""
    return float(row.get("S_seed_spread", float("nan")))


def _runner_up(win, run, score: str) -> dict:
    """The runner-up columns of :func:`winners` for the winner ``win`` and runner-up ``run``
    (None: no runner-up, NaN columns)."""
    if run is None:
        nan = float("nan")
        return {
            "runner_up": None,
            "runner_up_residual": nan,
            "margin": nan,
            "S_margin": nan,
            "S_seed_spread": _spread(win),
            "within_seed_spread": False,
        }
    lead = float(win[score] - run[score])
    known = [v for v in (_spread(win), _spread(run)) if v == v]
    spread = max(known) if known else float("nan")
    return {
        "runner_up": run.absorber,
        "runner_up_residual": 1.0 - run[score],
        "margin": (1.0 - run[score]) / (1.0 - win[score]),
        "S_margin": lead,
        "S_seed_spread": float(spread),
        "within_seed_spread": bool(lead < spread),
    }


def lockin_rows(table: pd.DataFrame) -> pd.DataFrame:
    """The chart's rows optimised for its score, S over each cell's own lock-in (``objective`` =
    :data:`LOCKIN`; all rows of a table without an ``objective``): the paper's cell's rows optimised
    for the paper's band (:data:`BAND`) check the chart against the absorber study and never win."""
    return table[table.objective == LOCKIN] if "objective" in table else table


def winners(table: pd.DataFrame, score: str = "S_lockin", stroke_limit: float | None = None) -> pd.DataFrame:
    """Per (cell, m_r), on the nominal structure (detune 0), among the :func:`lockin_rows`: the row
    with the largest ``score`` among those that did not blow up (and, with ``stroke_limit`` [D],
    whose ``stroke_over_D`` is at most that: a row without a stroke never wins then), the
    runner-up, their residuals 1 - S and the margin (the runner-up's residual over the winner's);
    the lead in S (``S_margin``), the larger of the two rows' seed spreads (``S_seed_spread``) and
    whether the lead is smaller (``within_seed_spread``); the winner's stroke; and on each
    mistuned structure whether the nominal winner still has the largest score (``robust``: every
    detune, same stroke rule)."""
    rows = []
    ok = lockin_rows(table)
    ok = ok[~ok.blew_up.astype(bool)]
    if stroke_limit is not None:
        ok = ok[ok.stroke_over_D.to_numpy(float) <= float(stroke_limit)]
    for (cell, m_r), part in ok.groupby(["cell", "m_r"], sort=False):
        nom = part[part.detune == 0.0].sort_values(score, ascending=False)
        if nom.empty:
            continue
        win = nom.iloc[0]
        robust, family = [], []
        fam = TMD_ROWS if win.absorber in TMD_ROWS else NES_ROWS
        for d, at in part[part.detune != 0.0].groupby("detune"):
            best = at.sort_values(score, ascending=False).iloc[0]
            robust.append(best.absorber == win.absorber)
            family.append(best.absorber in fam)
        rows.append(
            {
                "cell": cell,
                "m_star": win.m_star,
                "zeta": win.zeta,
                "alpha": win.alpha,
                "m_r": m_r,
                "winner": win.absorber,
                "residual": 1.0 - win[score],
                **_runner_up(win, nom.iloc[1] if len(nom) > 1 else None, score),
                "winner_stroke_over_D": float(win.get("stroke_over_D", float("nan"))),
                "robust_to_mistuning": bool(all(robust)) if robust else None,
                "family_robust_to_mistuning": bool(all(family)) if family else None,
            }
        )
    return pd.DataFrame(rows, columns=WINNER_COLUMNS)


#: The columns of :func:`winners`, in order.
WINNER_COLUMNS = (
    "cell",
    "m_star",
    "zeta",
    "alpha",
    "m_r",
    "winner",
    "residual",
    "runner_up",
    "runner_up_residual",
    "margin",
    "S_margin",
    "S_seed_spread",
    "within_seed_spread",
    "winner_stroke_over_D",
    "robust_to_mistuning",
    "family_robust_to_mistuning",
)
#: The suffix of the columns of the winner under the stroke limit (:func:`chart_winners`).
LIMITED = "_stroke_limited"


def chart_winners(table: pd.DataFrame, stroke_limit: float, score: str = "S_lockin") -> pd.DataFrame:
    """``results/tables/design_chart_winners.csv``: :func:`winners` without a stroke limit, and
    beside it (columns suffixed ``_stroke_limited``; NaN where no row is within the limit) the
    winner among the rows whose stroke is at most ``stroke_limit`` [D]; ``stroke_limit_D``."""
    free = winners(table, score)
    lim = winners(table, score, stroke_limit).drop(columns=["m_star", "zeta", "alpha"])
    lim = lim.rename(columns={c: c + LIMITED for c in lim.columns if c not in ("cell", "m_r")})
    out = free.merge(lim, on=["cell", "m_r"], how="left")
    out["stroke_limit_D"] = float(stroke_limit)
    return out


def limited(w: pd.DataFrame) -> pd.DataFrame:
    """The winners under the stroke limit of :func:`chart_winners`' table, in :func:`winners`' columns
    (a cell and budget where no row is within the limit has no winner: it counts against a rule
    that needs every cell)."""
    cols = {c + LIMITED: c for c in WINNER_COLUMNS if c + LIMITED in w.columns}
    return w[["cell", "m_star", "zeta", "alpha", "m_r", *cols]].rename(columns=cols).reset_index(drop=True)


def _spread_note(w: pd.DataFrame) -> str:
    """The evidence's note on the cells and budgets where the winner's lead in S over the
    runner-up is smaller than the seeds' spread, where the winner could change with the seed
    (empty if none)."""
    close = w.within_seed_spread.astype("boolean").fillna(False).to_numpy(bool)
    if not close.any():
        return ""
    where = "; ".join(f"{c} m_r {m:g}" for c, m in zip(w.cell[close], w.m_r[close]))
    return f"; {WITHIN_SPREAD} at {int(close.sum())} ({where})"


def verdicts(w: pd.DataFrame, stroke_limit: float | None = None) -> pd.DataFrame:
    """The stated rules on the winners ``w`` (:func:`winners`; with ``stroke_limit`` [D] the
    winners under that limit, :func:`limited`, the claims and rules saying so): claim, evidence,
    rule, verdict (``holds``, ``does not hold``, ``undetermined`` with no winner).  The evidence of
    a rule on the winner names the cells and budgets where the winner's lead over the runner-up
    in S is smaller than the swarm seeds' spread ("within the swarm's spread")."""
    n = len(w)
    tag = "" if stroke_limit is None else f" (stroke <= {float(stroke_limit):g} D)"
    among = "" if stroke_limit is None else f" among the rows of stroke_over_D <= {float(stroke_limit):g}"

    def row(claim, hits, rule, want_all, note=False, known=None):
        # known: where the rule can be judged at all (a mistuning rule: where a mistuned row was
        # run); a rule on every cell with one unknown cannot hold, and none known is undetermined
        known = np.ones(n, bool) if known is None else known
        k, u = int(hits.sum()), int(n - known.sum())
        where = "; ".join(f"{c} m_r {m:g}: {a}" for c, m, a in zip(w.cell[hits], w.m_r[hits], w.winner[hits]))
        if want_all:
            fails = int((known & ~hits).sum())
            verdict = "does not hold" if fails else ("undetermined" if u else "holds")
        else:
            verdict = "holds" if k > 0 else ("undetermined" if u else "does not hold")
        verdict = "undetermined" if n == 0 else verdict
        evidence = f"{k} of {n} cells and budgets" + (f" ({where})" if where and not want_all else "")
        if u:
            evidence += f"; {u} without a mistuned row to judge (cylinders.detune)"
        return {
            "claim": claim + tag,
            "evidence": evidence + (_spread_note(w) if note else ""),
            "rule": rule.replace("WIN", "the winner (largest S_lockin" + among + ", nominal structure)"),
            "verdict": verdict,
        }

    rob = w.robust_to_mistuning.astype("boolean")
    fam = w.family_robust_to_mistuning.astype("boolean")
    mistuned = rob.notna().to_numpy(bool)  # a cell and budget with no mistuned row has None
    rob, fam = rob.fillna(False).to_numpy(bool), fam.fillna(False).to_numpy(bool)
    return pd.DataFrame(
        [
            row(
                "the TMD wins at every cylinder",
                w.winner.isin(TMD_ROWS).to_numpy(bool),
                "WIN is a TMD row at every (m*, zeta, m_r)",
                True,
                True,
            ),
            row(
                "a NES wins somewhere",
                w.winner.isin(NES_ROWS).to_numpy(bool),
                "WIN is a rotational or cubic NES row at one (m*, zeta, m_r) at least",
                False,
                True,
            ),
            row(
                "the rotational NES wins somewhere",
                w.winner.isin(ROTATIONAL_ROWS).to_numpy(bool),
                "WIN is a rotational NES row at one (m*, zeta, m_r) at least",
                False,
                True,
            ),
            row(
                "the winner is robust to the mistunings",
                rob,
                "at every (m*, zeta, m_r) WIN still has the largest S_lockin on every "
                "mistuned structure (cylinders.detune)",
                True,
                known=mistuned,
            ),
            row(
                "the winner's family is robust to the mistunings",
                fam,
                "at every (m*, zeta, m_r) a row of WIN's family (TMD: tmd, tmd_den_hartog; "
                "NES: the rotational and cubic rows) still has the largest S_lockin on every mistuned "
                "structure",
                True,
                known=mistuned,
            ),
        ]
    )


def claims_like(rows: pd.DataFrame) -> pd.DataFrame:
    """The chart's verdict rows (:func:`verdicts`) in the columns of a claims table, ``where`` =
    :data:`WHERE` (:func:`vivnes.analysis.absorber_verdicts.claims_like`): the article's table of
    them, ``results/tables/design_chart_claims.csv``."""
    return absorber_verdicts.claims_like(rows, WHERE)


def nearest_cell(cells: pd.DataFrame, m_star: float, zeta: float, rel: float = 0.05) -> tuple[str, bool]:
    """The cell of ``cells`` (columns cell, m_star, zeta) nearest to (``m_star``, ``zeta``) in
    log10 of both, and whether it is that cylinder (both within ``rel`` of it: a grid's m* = 51 is
    the paper's 50.8)."""
    c = cells.drop_duplicates("cell")

    def lg(v):
        return np.log10(np.maximum(np.asarray(v, float), 1e-12))

    d = (lg(c.m_star) - lg(m_star)) ** 2 + (lg(c.zeta) - lg(zeta)) ** 2
    best = c.iloc[int(np.argmin(d))]
    same = abs(best.m_star / m_star - 1.0) <= rel and abs(best.zeta - zeta) <= rel * abs(zeta)
    return str(best.cell), bool(same)


#: What ``reproduces`` says of a row of the paper's cell optimised for the paper's band S
#: (``objective`` = :data:`BAND`) against the absorber study's row of the same absorber, m_r and detune.
SAME = "same"  # the same design fields and the same band S, bit for bit
BETTER = "better"  # another design (a seed the study does not run found it), of larger nominal band S
WORSE = "worse"  # another design, of smaller nominal band S: the chart did not reproduce the study
OTHER_S = "same design, other S"  # the same design judged to another S: the chart is not the study
ABSENT = "not in the absorber study"  # its m_r or detune is not one of absorbers.m_r, absorbers.detune
KEYS = ["absorber", "m_r", "detune"]


def _same_fields(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Row by row, whether two arrays of design fields are equal (NaN, a field the absorber does
    not use, equal to NaN)."""
    return ((x == y) | (np.isnan(x) & np.isnan(y))).all(axis=1)


def reproduction(band_rows: pd.DataFrame, study: pd.DataFrame, fields) -> pd.DataFrame:
    """The paper's cell's rows optimised for the paper's band S (``band_rows``: absorber, m_r,
    detune, the design ``fields``, S_band) against the absorber study's rows (``study``: its
    evaluation, absorber, m_r, detune, ``fields``, S): per row its key, ``S_absorber_study`` (the
    study's band S of that row, NaN if absent) and ``reproduces`` (:data:`SAME`, :data:`BETTER`,
    :data:`WORSE`, :data:`OTHER_S`, :data:`ABSENT`).  A design that differs is judged by its nominal
    structure: a better optimum's mistuned rows are "better" too."""
    ours = band_rows[[*KEYS, *fields, "S_band"]].reset_index(drop=True)
    theirs = study[[*KEYS, *fields, "S"]].drop_duplicates(KEYS)
    joined = ours.merge(theirs, on=KEYS, how="left", suffixes=("", "_study"), indicator=True)
    found = (joined._merge == "both").to_numpy()
    same = _same_fields(joined[list(fields)].to_numpy(float),
                        joined[[f"{f}_study" for f in fields]].to_numpy(float))
    S, S_study = joined.S_band.to_numpy(float), joined.S.to_numpy(float)
    equal_S = (S == S_study) | (np.isnan(S) & np.isnan(S_study))
    nominal = joined[joined.detune == 0.0].set_index(["absorber", "m_r"])
    lead = {k: (r.S_band, r.S) for k, r in nominal.iterrows()}
    out = []
    for i, r in joined.iterrows():
        if not found[i]:
            out.append(ABSENT)
        elif same[i]:
            out.append(SAME if equal_S[i] else OTHER_S)
        else:
            ours_S, study_S = lead.get((r.absorber, r.m_r), (math.nan, math.nan))
            out.append(BETTER if ours_S > study_S else WORSE)
    return pd.DataFrame({**{k: joined[k] for k in KEYS}, "S_absorber_study": S_study, "reproduces": out})


def reproduction_verdict(rep: pd.DataFrame) -> pd.DataFrame:
    """The chart's claim that it is the absorber study at the paper's cylinder, on
    :func:`reproduction`'s rows: holds if every row found in the study is :data:`SAME` or
    :data:`BETTER` (the better ones named in the evidence), undetermined with none (the grid has no
    paper's cell, or none of its budgets is one of the study's)."""
    found = rep[rep.reproduces != ABSENT]
    counts = {k: int((found.reproduces == k).sum()) for k in (SAME, BETTER, WORSE, OTHER_S)}
    named = "; ".join(f"{r.absorber} m_r {r.m_r:g} detune {r.detune:g}: {r.reproduces}"
                      for r in found[found.reproduces != SAME].itertuples())
    evidence = (f"{counts[SAME]} of {len(found)} rows the same, {counts[BETTER]} better (flagged), "
                f"{counts[WORSE]} worse, {counts[OTHER_S]} the same design with another S"
                + (f" ({named})" if named else ""))
    verdict = ("undetermined" if found.empty
               else "holds" if counts[WORSE] + counts[OTHER_S] == 0 else "does not hold")
    return pd.DataFrame([{
        "claim": "the chart reproduces the absorber study at the paper's cylinder",
        "evidence": evidence,
        "rule": ("every row of the paper's cell optimised for the paper's band S (objective = band) has the "
                 "absorber study's design and band S, or a design of larger nominal band S"),
        "verdict": verdict,
    }])


def with_reproduction(
    table: pd.DataFrame, study: pd.DataFrame | None, fields
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """``table`` (the chart's rows) with ``S_absorber_study`` and ``reproduces`` of
    :func:`reproduction` on its :data:`BAND` rows (NaN and empty on the others), and those rows;
    ``study`` None (no paper's cell, so no absorber study read): no band row to hold against it."""
    band = table[table.objective == BAND]
    if study is None or band.empty:
        rep = pd.DataFrame(columns=[*KEYS, "S_absorber_study", "reproduces"])
    else:
        rep = reproduction(band, study, fields)
    out = table.copy()
    out["S_absorber_study"], out["reproduces"] = math.nan, ""
    out.loc[band.index, "S_absorber_study"] = rep.S_absorber_study.to_numpy(float)
    out.loc[band.index, "reproduces"] = rep.reproduces.to_numpy(object)
    return out, rep
