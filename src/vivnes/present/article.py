"""The reproduction article's generated parts: numbers, tables and the title's mark.

The article's hand-written LaTeX (``paper/``) holds no result number; every number it
prints is a macro of ``results/paper/numbers.tex``, written by :func:`numbers_tex` from
the run's tables and Parquet metadata, and every table of results is written here from
its CSV (:func:`claims_tex`, :func:`verdicts_tex`, :func:`robustness_tex`,
:func:`design_chart_tex`).

The title's mark follows the ReScience C convention, "[Re]" for a successful
reproduction and "[¬Re]" for a failed one, by the rule of :func:`reproduction_mark`.
"""
from __future__ import annotations

import math
import re

import pandas as pd

from vivnes.analysis.absorber_verdicts import FAILS, HOLDS, UNDETERMINED
from vivnes.analysis.absorber_verdicts import PARTLY as ABS_PARTLY
from vivnes.analysis.claims import NOT, PARTLY, REPRODUCED

#: The title's rule: "[Re]" when the claims judged "reproduced" are a strict majority of
#: all the rows of the claims table; "[¬Re]" otherwise ("partly" does not count for it).
MARK_RULE = ("the title reads [Re] when the claims judged reproduced are more than half of "
             "all the claims in the table (partly reproduced ones do not count), else [¬Re]")

_WORDS = ("Zero", "One", "Two", "Three", "Four", "Five", "Six", "Seven", "Eight", "Nine", "Ten")
#: The criteria and flow readings as they appear in macro names (TeX names are letters only).
CRITERION_NAMES = {"total_energy": "TotalEnergy", "S": "S", "nes_share": "NesShare"}
FLOW_NAMES = {"band": "band", "omega1": "omegaOne"}
#: Macros holding one claim's verdict, for sentences that state it (the claim's text as in
#: :func:`vivnes.analysis.claims.claims_table`; "n/a" when the run has no such row).
VERDICT_MACROS = {"verdictOptimaSHolds": "the band optima's S holds under a converged integrator"}
#: Significant figures of a configured value in the text (results get :func:`number`'s 3).
CONFIG_DIGITS = 6


class ArticleError(ValueError):
    """A generated part of the article cannot be written (a bad macro name, a missing column)."""


def reproduction_mark(verdicts) -> str:
    """"[Re]" or "[¬Re]" (as LaTeX) for the claims' ``verdicts`` by :data:`MARK_RULE`."""
    v = list(verdicts)
    return r"[Re]" if v and 2 * sum(x == REPRODUCED for x in v) > len(v) else r"[$\neg$Re]"


def figure_word(stem: str) -> str:
    """``fig07`` -> ``figSeven`` (a macro name's part: letters only)."""
    m = re.fullmatch(r"fig(\d+)", stem)
    if not m or int(m.group(1)) >= len(_WORDS):
        raise ArticleError(f"no macro name for the figure {stem!r}")
    return "fig" + _WORDS[int(m.group(1))]


def number(x, sig: int = 3) -> str:
    """``x`` to ``sig`` significant figures as LaTeX text: plain decimals from 10^-3 to
    10^5, a power of ten beyond (``$1.2\\times 10^{-8}$``); integers as they are; NaN as
    ``n/a``."""
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return f"{x:,}".replace(",", "{,}") if abs(x) >= 10_000 else str(x)
    x = float(x)
    if not math.isfinite(x):
        return "n/a"
    if x == 0:
        return "0"
    e = math.floor(math.log10(abs(x)))
    if -3 <= e < 5:
        text = f"{x:.{max(sig - 1 - e, 0)}f}"
        return text.rstrip("0").rstrip(".") if "." in text else text
    mant = f"{x / 10 ** e:.{sig - 1}f}".rstrip("0").rstrip(".")
    times = "" if mant == "1" else mant + r"\times "
    return rf"\ensuremath{{{times}10^{{{e}}}}}"


#: The paper's symbols as they appear in the tables' text, and their LaTeX.
SYMBOLS = {"zeta_theta": r"$\zeta_\theta$", "m_r": "$m_r$", "r_r": "$r_r$", "A_LO": "$A_{LO}$",
           "S_DOP853": "$S_{DOP853}$", "S_RK4": "$S_{RK4}$", "S_wide": "$S_{wide}$",
           "Omega": r"$\Omega$", "tau": r"$\tau$", "dtau": r"$\Delta\tau$", "zeta_a": r"$\zeta_a$",
           "kappa": r"$\kappa$", "eta": r"$\eta$", "theta": r"$\theta$"}
_SYMBOL = re.compile(r"(?<![A-Za-z_])(" + "|".join(map(re.escape, sorted(SYMBOLS, key=len, reverse=True)))
                     + r")(?![A-Za-z_])")


def _escape(s: str) -> str:
    s = (s.replace("\\", "\0").replace("{", r"\{").replace("}", r"\}").replace("&", r"\&")
         .replace("%", r"\%").replace("#", r"\#").replace("$", r"\$").replace("_", r"\_")
         .replace("~", r"\textasciitilde{}").replace("^", r"\textasciicircum{}"))
    return s.replace("\0", r"\textbackslash{}").replace("|", r"\textbar{}").replace(" - ", " -- ")


def latex_text(s) -> str:
    """A table cell as LaTeX: special characters escaped, the paper's symbols in math."""
    s = "" if s is None or (isinstance(s, float) and math.isnan(s)) else str(s)
    parts = _SYMBOL.split(s)  # odd items: the symbols
    return "".join(SYMBOLS[p] if k % 2 else _escape(p) for k, p in enumerate(parts))


def macro(name: str, value) -> str:
    r"""One ``\newcommand`` line; ``value`` a number (:func:`number`) or LaTeX text."""
    if not re.fullmatch(r"[A-Za-z]+", name):
        raise ArticleError(f"macro name {name!r}: TeX control words are letters only")
    text = value if isinstance(value, str) else number(value)
    return rf"\newcommand{{\{name}}}{{{text}}}"


def claim_counts(claims: pd.DataFrame) -> dict[str, int]:
    """The claims' totals by verdict: reproduced, partly, not and undetermined add up to the
    total (any other verdict is refused)."""
    v = claims.verdict
    out = {"claimsTotal": len(v), "claimsReproduced": int((v == REPRODUCED).sum()),
           "claimsPartly": int((v == PARTLY).sum()), "claimsNotReproduced": int((v == NOT).sum()),
           "claimsUndetermined": int((v == UNDETERMINED).sum())}
    other = sorted(set(v) - {REPRODUCED, PARTLY, NOT, UNDETERMINED})
    if other:
        raise ArticleError(f"claims: verdicts {other} are none of {REPRODUCED!r}, {PARTLY!r}, {NOT!r}, "
                           f"{UNDETERMINED!r}")
    return out


def verdict_macros(claims: pd.DataFrame) -> dict[str, str]:
    """The verdicts of the claims of :data:`VERDICT_MACROS` ("n/a" where the run has none)."""
    out = {}
    for name, claim in VERDICT_MACROS.items():
        rows = claims[claims.claim == claim]
        out[name] = latex_text(rows.verdict.iloc[0]) if len(rows) else "n/a"
    return out


def _claim_list(claims: pd.DataFrame, verdict: str) -> str:
    rows = claims[claims.verdict == verdict]
    return "; ".join(f"``{latex_text(c)}''" for c in rows.claim) or "none"


def optima_numbers(optima: pd.DataFrame) -> dict:
    """Every optimum's design and results: ``\\bandSoptimumS``, ``\\omegaOneNesShareoptimumMr``, ...
    for the two flow readings the article discusses (:data:`FLOW_NAMES`); the optima of any
    other flow a configuration adds (``pso.flows``) are in the optima table, not the text."""
    out = {}
    for o in optima.itertuples():
        if o.flow not in FLOW_NAMES:
            continue
        head = f"{FLOW_NAMES[o.flow]}{CRITERION_NAMES[o.criterion]}optimum"
        for q, col in (("Mr", "m_r"), ("Rr", "r_r"), ("S", "S"), ("A", "A"), ("ALO", "A_LO"), ("U", "U"),
                       ("Share", "nes_share"), ("Dissipated", "dissipated_share")):
            out[head + q] = float(getattr(o, col))
        out[head + "Regime"] = latex_text(o.regime)
    return out


def regime_numbers(regimes: dict[str, dict]) -> dict:
    """The regime examples' metadata: ``\\figFourU``, ``\\figFourOmega``, ``\\figFourRegime``, ..."""
    out = {}
    for stem, r in regimes.items():
        w = figure_word(stem)
        for q, key in (("U", "U"), ("Omega", "Omega"), ("A", "A"), ("ALO", "A_LO"), ("S", "S"),
                       ("Lyapunov", "lyapunov"), ("Mr", "m_r"), ("Rr", "r_r"), ("ZetaTheta", "zeta_theta")):
            out[w + q] = float(r[key])
        out[w + "Regime"] = latex_text(r["regime"])
        out[w + "Expected"] = latex_text(r["expected"])
        out[w + "Found"] = int(r.get("scan_regimes", {}).get(r["expected"], 0))
        out[w + "Scanned"] = int(r.get("n_scan", 0))
    return out


def accuracy_numbers(accuracy: pd.DataFrame, accuracy_optima: pd.DataFrame) -> dict:
    """The accuracy review's totals and the band optima's S under each integrator."""
    dep = accuracy.integrator_dependent.astype(str).str.lower() == "true"
    out = {"accuracyPoints": len(accuracy), "accuracyDependent": int(dep.sum())}
    for o in accuracy_optima[accuracy_optima.flow == "band"].itertuples():
        c = CRITERION_NAMES[o.criterion]
        out[f"band{c}optimumSRKfour"] = float(o.S_rk4)
        out[f"band{c}optimumSDOPeight"] = float(o.S_dop853)
    return out


def lyapunov_numbers(lyap: pd.DataFrame, case: str, threshold: float, chaos_from: float) -> dict:
    """The transient chaos of the chaotic example: its windows from ``chaos_from`` on and
    how many of them, and of its nearby starts in the last window, are chaotic."""
    win = lyap[(lyap.kind == "window") & (lyap.method == "kernel") & (lyap.case == case)
               & (lyap.tau_start >= chaos_from)].sort_values("tau_start")
    ens = lyap[(lyap.kind == "ensemble") & (lyap.method == "kernel") & lyap.case.str.startswith(case + "~")]
    last = ens[ens.tau_start == ens.tau_start.max()] if len(ens) else ens
    out = {"chaosWindows": len(win), "chaosWindowsChaotic": int((win.lyapunov > threshold).sum()),
           "chaosEnsemble": len(last), "chaosEnsembleChaotic": int((last.lyapunov > threshold).sum())}
    out["chaosFirstLyapunov"] = float(win.lyapunov.iloc[0]) if len(win) else float("nan")
    out["chaosLastLyapunov"] = float(win.lyapunov.iloc[-1]) if len(win) else float("nan")
    out["chaosLastWindowStart"] = float(win.tau_start.iloc[-1]) if len(win) else float("nan")
    out["chaosLastWindowEnd"] = float(win.tau_end.iloc[-1]) if len(win) else float("nan")
    return out


def verdict_counts(verdicts: pd.DataFrame, prefix: str) -> dict:
    """A study's verdict totals (the absorber study's, the design chart's): ``\\absorberVerdictsTotal``,
    ``...Hold``, ``...Partly``, ``...Fail``, ``...Undetermined`` (their words:
    :mod:`vivnes.analysis.absorber_verdicts`)."""
    v = verdicts.verdict
    return {prefix + "Total": len(v), prefix + "Hold": int((v == HOLDS).sum()),
            prefix + "Partly": int((v == ABS_PARTLY).sum()), prefix + "Fail": int((v == FAILS).sum()),
            prefix + "Undetermined": int((v == UNDETERMINED).sum())}


def config_numbers(config: dict) -> dict:
    """The configuration values the Methods quote (the decisions where the paper is silent)."""
    ph, run, pso, rev = config["physics"], config["run"], config["pso"], config["review"]
    band, scan = pso["flows"]["band"], config["regimes"]["scan_U"]
    acc = rev["accuracy"]
    out = {"physD": ph["D"], "physM": ph["m"], "physOmegaZero": ph["omega0"], "physZeta": ph["zeta"],
           "physRho": ph["rho"], "physCD": ph["C_D"], "physCLZero": ph["C_L0"], "physSt": ph["St"],
           "physLambda": ph["lam"], "physAZero": ph["A0"],
           "runTauEnd": run["tau_end"], "runDt": run["dt"], "runTauPermanent": run["tau_permanent"],
           "runEtaZero": run["initial"]["eta0"],
           "psoZetaTheta": pso["zeta_theta"], "psoParticles": pso["n_particles"],
           "psoIterations": pso["iterations"], "psoCOne": pso["c1"], "psoCTwo": pso["c2"], "psoW": pso["w"],
           "psoSeed": pso["seed"], "psoMrLo": pso["bounds"]["m_r"][0], "psoMrHi": pso["bounds"]["m_r"][1],
           "psoRrLo": pso["bounds"]["r_r"][0], "psoRrHi": pso["bounds"]["r_r"][1],
           "psoLandscapeMr": pso["landscape"]["n_m_r"], "psoLandscapeRr": pso["landscape"]["n_r_r"],
           "bandOmegaLo": band["Omega_lo"], "bandOmegaHi": band["Omega_hi"], "bandN": band["n"],
           "scanUStart": scan["start"], "scanUStop": scan["stop"], "scanUN": scan["n"],
           "lockinALOMin": rev["lockin_A_LO_min"], "shareLevel": rev["share_level"],
           "accuracyDtFine": acc["dt_fine"], "accuracyRtol": acc["rtol"], "accuracyAtol": acc["atol"],
           "accuracyRelTol": acc["rel_tol"], "accuracySTol": acc["S_tol"],
           "lyapunovMin": config["classifier"]["lyapunov_min"],
           "lockedThetaRangeMax": config["classifier"]["locked_theta_range_max"],
           "rotationCvMax": config["classifier"]["rotation_cv_max"],
           "smrModulationMin": config["classifier"]["smr_modulation_min"]}
    for fig in ("fig07", "fig08"):
        sw = config["sweeps"][fig]
        w = figure_word(fig)
        out[w + "UStart"], out[w + "UStop"], out[w + "UN"] = sw["U"]["start"], sw["U"]["stop"], sw["U"]["n"]
        out[w + "Values"] = ", ".join(number(float(v), CONFIG_DIGITS) for v in sw["values"])
    # a configured value is printed as written (to CONFIG_DIGITS figures), not rounded like a result
    return {k: v if isinstance(v, str) else number(v, CONFIG_DIGITS) for k, v in out.items()}


def numbers_tex(values: dict, header: str = "") -> str:
    """``values`` (macro name -> number or LaTeX text) as one ``\\newcommand`` per line,
    sorted by name (so that the file's bytes do not depend on the order they were read)."""
    lines = [f"% {line}" for line in header.splitlines()] if header else []
    lines += [macro(k, values[k]) for k in sorted(values)]
    return "\n".join(lines) + "\n"


def article_numbers(claims: pd.DataFrame, optima: pd.DataFrame, regimes: dict[str, dict], config: dict, *,
                    accuracy: pd.DataFrame, accuracy_optima: pd.DataFrame, lyapunov: pd.DataFrame,
                    chaos_case: str, absorber_verdicts: pd.DataFrame | None = None,
                    design_chart_claims: pd.DataFrame | None = None, version: str = "") -> dict:
    """Every macro of ``numbers.tex``: the claims' totals and the title's mark, the optima,
    the regime examples, the accuracy review, the transient chaos, the absorber study's
    verdict totals, the design chart's (``paper.design_chart``: ``\\designChartVerdictsTotal``,
    ..., ``\\designChartListHold``), and the configuration values the Methods quote."""
    out = dict(claim_counts(claims))
    out["reproductionMark"] = reproduction_mark(claims.verdict)
    out["markRule"] = latex_text(MARK_RULE).replace("[¬Re]", r"[$\neg$Re]")
    out["claimsListNotReproduced"] = _claim_list(claims, NOT)
    out["claimsListPartly"] = _claim_list(claims, PARTLY)
    out["claimsListReproduced"] = _claim_list(claims, REPRODUCED)
    out["claimsListUndetermined"] = _claim_list(claims, UNDETERMINED)
    out.update(verdict_macros(claims))
    out.update(optima_numbers(optima))
    out.update(regime_numbers(regimes))
    out.update(accuracy_numbers(accuracy, accuracy_optima))
    out.update(lyapunov_numbers(lyapunov, chaos_case, config["classifier"]["lyapunov_min"],
                                config["run"]["tau_end"]))
    out["chaosCase"] = figure_word(chaos_case)
    out["chaosCaseNumber"] = str(int(chaos_case[3:]))
    if absorber_verdicts is not None:
        out.update(verdict_counts(absorber_verdicts, "absorberVerdicts"))
        out["absorberListFail"] = _claim_list(absorber_verdicts, FAILS)
    if design_chart_claims is not None:
        out.update(verdict_counts(design_chart_claims, "designChartVerdicts"))
        out["designChartListHold"] = _claim_list(design_chart_claims, HOLDS)
    out.update(config_numbers(config))
    out["vivnesVersion"] = latex_text(version)
    return out


def _verdict_cell(v) -> str:
    v = latex_text(v)
    return r"\textbf{" + v + "}" if v in (REPRODUCED, HOLDS) else (r"\textit{" + v + "}" if v else "--")


def longtable(df: pd.DataFrame, columns: list[tuple[str, str, str]], caption: str, label: str) -> str:
    """``df`` as a LaTeX ``longtable``; ``columns``: (column, heading, column spec)."""
    for col, _, _ in columns:
        if col not in df.columns:
            raise ArticleError(f"the table for {label} needs the column {col!r}")
    ragged = r">{\raggedright\arraybackslash}"
    spec = "".join(ragged + c[2] if c[2].startswith("p") else c[2] for c in columns)
    head = " & ".join(rf"\textbf{{{h}}}" for _, h, _ in columns) + r" \\"
    lines = [r"\begingroup\footnotesize", rf"\begin{{longtable}}{{{spec}}}",
             rf"\caption{{{caption}}}\label{{{label}}}\\", r"\toprule", head, r"\midrule", r"\endfirsthead",
             r"\toprule", head, r"\midrule", r"\endhead", r"\bottomrule", r"\endfoot"]
    for r in df.to_dict("records"):
        cells = [_verdict_cell(r[c]) if "verdict" in c else latex_text(r[c]) for c, _, _ in columns]
        lines.append(" & ".join(cells) + r" \\")
    lines += [r"\end{longtable}", r"\endgroup"]
    return "\n".join(lines) + "\n"


def claims_tex(claims: pd.DataFrame, caption: str) -> str:
    """The claims table (``results/tables/claims.csv``) as a LaTeX longtable."""
    df = claims.copy()
    df.insert(0, "n", [str(i + 1) for i in range(len(df))])
    return longtable(df, [("n", "", "r"), ("claim", "claim", "p{0.18\\textwidth}"),
                          ("where", "paper", "p{0.1\\textwidth}"),
                          ("evidence", "evidence from this run", "p{0.34\\textwidth}"),
                          ("verdict", "verdict", "p{0.1\\textwidth}"),
                          ("reference_verdict", "DOP853", "p{0.1\\textwidth}")],
                     caption, "tab:claims")


def verdicts_tex(verdicts: pd.DataFrame, caption: str, label: str) -> str:
    """A claims-like verdict table (the absorber study's ``absorbers_verdicts.csv``)."""
    return longtable(verdicts, [("claim", "question", "p{0.24\\textwidth}"),
                                ("evidence", "evidence", "p{0.5\\textwidth}"),
                                ("verdict", "verdict", "p{0.14\\textwidth}")], caption, label)


#: The design chart's figure (``results/fig_design_chart.pdf``) and the words around its verdicts
#: (``paper.design_chart: true``): every number is a macro of ``numbers.tex``.
DESIGN_CHART_FIGURE = "\n".join([
    r"\begin{figure}[htbp]", r"\centering", r"\includegraphics[width=\textwidth]{fig_design_chart}",
    r"\caption{The design chart: the winning absorber row (largest $S$ over the cylinder's own lock-in "
    r"band, nominal structure) at each cylinder $(m^*, \zeta)$ and added-mass budget $m_r$, and each "
    r"row's residual $1 - S$ against the mass-damping $\alpha$.",
    r"\rebuild{fig\_design\_chart}{cylinders, griffin.C\_A, griffin.fluids, griffin.water\_below\_m\_star, "
    r"griffin.lockin\_fraction, absorbers.bounds, absorbers.wide, pso, classifier, review.accuracy, "
    r"review.lockin\_A\_LO\_min, physics, run, plot}}",
    r"\label{fig:design_chart}", r"\end{figure}", ""])
DESIGN_CHART_TEXT = (r"Of the chart's \designChartVerdictsTotal{} rules (Table~\ref{tab:design_chart}, "
                     r"Fig.~\ref{fig:design_chart}), \designChartVerdictsHold{} hold, "
                     r"\designChartVerdictsFail{} do not and \designChartVerdictsUndetermined{} are "
                     r"undetermined; those that hold: \designChartListHold.")
DESIGN_CHART_CAPTION = (r"The design chart's verdicts (generated from "
                        r"\texttt{results/tables/design\_chart\_claims.csv}; "
                        r"\texttt{snakemake -j2 cylinders}).")


def design_chart_tex(claims: pd.DataFrame) -> str:
    """The design chart's part of the article: its figure, a sentence of its verdict totals and
    its verdicts (``results/tables/design_chart_claims.csv``, the claims' form:
    :func:`vivnes.analysis.design_chart.claims_like`) as a table."""
    table = verdicts_tex(claims, DESIGN_CHART_CAPTION, "tab:design_chart")
    return DESIGN_CHART_FIGURE + "\n" + DESIGN_CHART_TEXT + "\n\n" + table


def robustness_tex(table: pd.DataFrame, caption: str) -> str:
    """The robustness table (``results/tables/robustness.csv``): one verdict column per run."""
    runs = [c for c in table.columns if c not in ("claim", "where", "changes", "evidence")]
    width = 0.45 / max(len(runs), 1)
    df = table.rename(columns={c: f"verdict_{c}" for c in runs}).fillna("")
    cols = [("claim", "claim", "p{0.28\\textwidth}")]
    cols += [(f"verdict_{c}", latex_text(c), f"p{{{width:.3f}\\textwidth}}") for c in runs]
    return longtable(df, [*cols, ("changes", "changes", "p{0.15\\textwidth}")], caption, "tab:robustness")


def metadata_tex(meta: dict) -> str:
    """``paper/metadata.yaml`` (the ReScience C fields) as the macros the preamble prints:
    ``\\articleTitle``, ``\\articleAuthors``, ``\\articleReplication``, ``\\articleCode``, ..."""
    def url(entry):
        u = (entry or {}).get("url") or ""
        return rf"\url{{{u}}}" if u else "not yet deposited"

    rep = meta.get("replication") or {}
    values = {"articleTitle": latex_text(meta["title"]),
              "articleAuthors": ", ".join(latex_text(a["name"]) for a in meta.get("authors", [])),
              "articleReplication": latex_text(" ".join(str(rep.get("cite", "")).split()))
              + (rf" \cite{{{rep['bib']}}}" if rep.get("bib") else ""),
              "articleCode": url(meta.get("code")), "articleData": url(meta.get("data")),
              "articleDomain": latex_text(meta.get("domain", "")),
              "articleLanguage": latex_text(meta.get("language", "")),
              "articleKeywords": latex_text(meta.get("keywords", "")),
              "articleType": latex_text(meta.get("type", "Replication"))}
    return numbers_tex(values, "generated from paper/metadata.yaml by vivnes.present.article.metadata_tex")


#: Debian's packages the article is built with (the README's and .ci/run's install line).
TEX_PACKAGES = ("latexmk", "texlive-latex-base", "texlive-latex-recommended", "texlive-fonts-recommended",
                "poppler-utils")
TEX_INSTALL = "apt-get install " + " ".join(TEX_PACKAGES)
#: The programs the build runs (poppler-utils' are the checks' of tests/test_paper.py).
TEX_PROGRAMS = ("latexmk", "pdflatex", "bibtex")
#: The PDF's fixed date: pdfTeX reads it for \today and (with \pdfinfoomitdate=0) the dates.
SOURCE_DATE_EPOCH = "0"


def tex_problem() -> str | None:
    """One line naming the install command if a program of the build is missing, else None."""
    import shutil

    missing = [p for p in TEX_PROGRAMS if shutil.which(p) is None]
    if missing:
        return (f"the article (`snakemake paper`) needs TeX Live ({', '.join(missing)} not found): install "
                f"it with `{TEX_INSTALL}`")
    return None


def build_pdf(main_tex, pdf_path, log_path, search: list, workdir) -> None:
    """``main_tex`` by latexmk and pdflatex in ``workdir``, with ``search`` (directories) on
    TeX's and BibTeX's paths, into ``pdf_path`` (atomically), the LaTeX log into ``log_path``.
    Deterministic: a fixed SOURCE_DATE_EPOCH (FORCE_SOURCE_DATE=1), and the preamble's pdfTeX
    switches omit the dates, the trailer ID and pdfTeX's own info (paper/vivnes-rescience.sty)."""
    import os
    import shutil
    import subprocess
    from pathlib import Path

    from vivnes.io import atomic_path

    workdir, main_tex = Path(workdir), Path(main_tex)
    path = os.pathsep.join(str(Path(d).resolve()) for d in search) + os.pathsep
    env = dict(os.environ, TEXINPUTS=path, BIBINPUTS=path, BSTINPUTS=path, TZ="UTC", LC_ALL="C.UTF-8",
               SOURCE_DATE_EPOCH=SOURCE_DATE_EPOCH, FORCE_SOURCE_DATE="1")
    cmd = ["latexmk", "-pdf", "-interaction=nonstopmode", "-halt-on-error", "-file-line-error",
           f"-outdir={workdir.resolve()}", str(main_tex.resolve())]
    r = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True)
    log = workdir / (main_tex.stem + ".log")
    if log.exists():
        shutil.copyfile(log, log_path)
    if r.returncode != 0:
        raise RuntimeError(f"latexmk failed (exit {r.returncode}); the LaTeX log is {log_path}\n"
                           + r.stdout[-3000:] + r.stderr[-2000:])
    with atomic_path(pdf_path) as tmp:
        shutil.copyfile(workdir / (main_tex.stem + ".pdf"), tmp)


def log_problems(log_text: str, overfull_pt: float = 10.0) -> list[str]:
    """The LaTeX log's undefined references or citations, and overfull boxes wider than
    ``overfull_pt`` [pt], one line each."""
    out = [line.strip() for line in log_text.splitlines()
           if re.search(r"(Reference|Citation) .* undefined|There were undefined", line)]
    for m in re.finditer(r"Overfull \\[hv]box \(([0-9.]+)pt too (wide|high)\)[^\n]*", log_text):
        if float(m.group(1)) > overfull_pt:
            out.append(m.group(0))
    return out
