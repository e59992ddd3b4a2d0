"""The reproduction article: no result number typed in its sources, the generated numbers
and tables, the title's rule, and (slow) the article built on the tiny config with the
checks of a finished PDF: fonts, references, boxes, a number of numbers.tex in its text,
and the same bytes from two builds."""
import os
import re
import shutil
import subprocess
from pathlib import Path

import pandas as pd
import pytest

from vivnes.present import article

REPO = Path(__file__).resolve().parents[1]
PAPER = REPO / "paper"

# The allow-list of number literals in the hand-written sources: each pattern is removed
# before the scan, and nothing else may carry a digit that is not part of a name
# (fig07, RK4, DOP853, facchinetti2004 are names).
ALLOWED = [
    # the original's figure, equation and section numbers: "Fig.~7", "Figs~2--6", "Eq.~(2)", "Sec.~4.1"
    r"\b(?:Figs?|Eqs?|Secs?)\.?(?:~|\s)+\(?\d+(?:\.\d+)?\)?(?:(?:--|,~?|~and~|\s+and~?)\d+)*",
    # layout: lengths with their unit, fractions of the text width, font sizes of the class
    r"-?\d+(?:\.\d+)?\s*(?:pt|cm|mm|in|em|ex|bp)\b|\d*\.\d+\\(?:text|line)width|\[\d+pt\]",
    # pdfTeX's switches of the byte-identical PDF (\pdfinfoomitdate=1, \pdfsuppressptexinfo=-1)
    r"\\pdf[a-z]+=-?\d+",
    # colour definitions (rgb components)
    r"\\definecolor\{[a-z]+\}\{rgb\}\{[0-9.,]+\}",
    # a macro's parameters: \newcommand{\rebuild}[2] and its #1, #2
    r"\\newcommand\{\\[A-Za-z]+\}\[\d\]|#\d",
    # the years in citations, if one is written out: "(2004)"
    r"\((?:19|20)\d\d\)",
]
MATH = re.compile(r"\$[^$]*\$|\\\[.*?\\\]|\\begin\{(align|equation)\*?\}.*?\\end\{\1\*?\}", re.S)


def number_literals(tex: str) -> list[str]:
    """The number literals of a LaTeX source outside the allow-list: every decimal, and in
    text (not math, where an equation's small integers live) every integer too."""
    tex = "\n".join(line.split("%")[0] if not line.lstrip().startswith("%") else ""
                    for line in tex.replace(r"\%", "").splitlines())  # comments off
    for pattern in ALLOWED:
        tex = re.sub(pattern, " ", tex)
    found = []
    for m in MATH.finditer(tex):
        found += re.findall(r"(?<![\w.])\d+\.\d+", m.group(0))
    text = MATH.sub(" ", tex)
    found += re.findall(r"(?<![\w\\])\d+(?:\.\d+)?(?![\w])", text)
    return found


def hand_written_sources() -> list[Path]:
    return sorted(p for p in PAPER.rglob("*") if p.suffix in (".tex", ".sty"))


def test_the_hand_written_sources_hold_no_result_number():
    sources = hand_written_sources()
    assert len(sources) >= 6  # article.tex, the preamble and the sections
    bad = {str(p.relative_to(REPO)): number_literals(p.read_text()) for p in sources}
    assert not {k: v for k, v in bad.items() if v}, bad


@pytest.mark.parametrize("tex, found", [
    ("the optimum sits at $m_r = 0.19$", ["0.19"]),
    ("with 20 of 22 claims reproduced", ["20", "22"]),
    ("the suppression S is 0.916 here", ["0.916"]),
    (r"$\eta'' + 2\zeta\eta' = 0$ (Eq.~(2), Figs~2--6, Sec.~4.1)", []),
    (r"\includegraphics[width=0.6\textwidth]{fig07} % 0.5 in a comment", []),
    (r"\texttt{snakemake results/fig07.pdf}, RK4, DOP853, \cite{facchinetti2004}", []),
])
def test_the_scan_finds_numbers_and_passes_the_allowed(tex, found):
    assert number_literals(tex) == found


def test_title_mark_by_the_stated_rule():
    R, P, N = article.REPRODUCED, article.PARTLY, article.NOT
    assert article.reproduction_mark([R, R, P]) == "[Re]"
    assert article.reproduction_mark([R, P, N, R]) == r"[$\neg$Re]"  # half is not a majority
    assert article.reproduction_mark([R, P, P]) == r"[$\neg$Re]"  # partly does not count
    assert article.reproduction_mark([]) == r"[$\neg$Re]"


def test_numbers_are_formatted_without_typed_exponents():
    assert article.number(0.916385) == "0.916"
    assert article.number(1.0e-10) == r"\ensuremath{10^{-10}}"
    assert article.number(2.5e-8) == r"\ensuremath{2.5\times 10^{-8}}"
    assert article.number(441) == "441" and article.number(12000) == "12{,}000"
    assert article.number(float("nan")) == "n/a" and article.number(2000.0) == "2000"


def test_macro_names_are_letters_only():
    assert article.macro("bandSoptimumS", 0.9163) == r"\newcommand{\bandSoptimumS}{0.916}"
    with pytest.raises(article.ArticleError, match="letters only"):
        article.macro("fig07U", 1.3)
    assert article.figure_word("fig07") == "figSeven"


def test_numbers_file_is_sorted_and_independent_of_order():
    a = article.numbers_tex({"b": 1, "a": 0.5})
    assert a == article.numbers_tex({"a": 0.5, "b": 1}) == "\\newcommand{\\a}{0.5}\n\\newcommand{\\b}{1}\n"


def test_claims_table_escapes_and_counts():
    claims = pd.DataFrame({"claim": ["smaller r_r mitigates more", "100 % & more"],
                           "where": ["Sec. 4.2", "Sec. 4.3"], "evidence": ["A by r_r: 0.05: 0.1", "x_y"],
                           "rule": ["", ""], "verdict": [article.REPRODUCED, article.NOT],
                           "reference_verdict": [float("nan"), article.NOT]})
    tex = article.claims_tex(claims, "cap")
    assert r"smaller $r_r$ mitigates more" in tex and r"100 \% \& more" in tex and r"x\_y" in tex
    assert article.latex_text("a\\b {c}") == r"a\textbackslash{}b \{c\}"
    assert r"\textbf{reproduced}" in tex and r"\textit{not reproduced}" in tex
    assert article.claim_counts(claims) == {"claimsTotal": 2, "claimsReproduced": 1, "claimsPartly": 0,
                                            "claimsNotReproduced": 1, "claimsUndetermined": 0}


def test_the_counts_of_the_claims_add_up_to_their_total():
    """An undetermined claim is counted (the abstract once printed 7 + 3 + 8 of 20); a
    verdict of no kind is refused."""
    claims = pd.DataFrame({"verdict": [article.REPRODUCED, article.UNDETERMINED, article.PARTLY]})
    counts = article.claim_counts(claims)
    assert counts["claimsUndetermined"] == 1
    assert counts["claimsTotal"] == sum(v for k, v in counts.items() if k != "claimsTotal")
    with pytest.raises(article.ArticleError, match="verdicts \\['maybe'\\]"):
        article.claim_counts(pd.DataFrame({"verdict": [article.REPRODUCED, "maybe"]}))


def test_a_sentence_that_states_a_verdict_reads_it_from_the_claims():
    claim = article.VERDICT_MACROS["verdictOptimaSHolds"]
    claims = pd.DataFrame({"claim": ["other", claim], "verdict": [article.REPRODUCED, article.PARTLY]})
    assert article.verdict_macros(claims) == {"verdictOptimaSHolds": "partly"}
    assert article.verdict_macros(claims.iloc[:1]) == {"verdictOptimaSHolds": "n/a"}


def test_log_problems_name_undefined_references_and_wide_boxes():
    log = ("LaTeX Warning: Reference `fig:x' on page 2 undefined on input line 7.\n"
           "Overfull \\hbox (3.2pt too wide) in paragraph at lines 1--2\n"
           "Overfull \\hbox (12.5pt too wide) in paragraph at lines 3--4\n")
    problems = article.log_problems(log)
    assert len(problems) == 2 and "fig:x" in problems[0] and "12.5pt" in problems[1]


def test_tex_problem_names_the_install_command(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    problem = article.tex_problem()
    assert "\n" not in problem and article.TEX_INSTALL in problem


def test_readme_and_ci_install_the_same_packages():
    line = article.TEX_INSTALL
    assert line in (REPO / "README.md").read_text()
    assert " ".join(article.TEX_PACKAGES) in (REPO / ".ci" / "run").read_text()


def _chart_claims():
    from vivnes.analysis.design_chart import claims_like

    return claims_like(pd.DataFrame({"claim": ["the TMD wins at every cylinder", "a NES wins somewhere",
                                               "the winner is robust to the mistunings"],
                                     "evidence": ["2 of 2 cells and budgets", "0 of 2 cells and budgets",
                                                  "0 of 0 cells and budgets"],
                                     "rule": ["", "", ""],
                                     "verdict": ["holds", "does not hold", "undetermined"]}))


def test_the_design_charts_part_has_its_figure_its_verdicts_and_only_numbers_tex_macros():
    tex = article.design_chart_tex(_chart_claims())
    assert r"\includegraphics[width=\textwidth]{fig_design_chart}" in tex
    assert re.search(r"\\rebuild\{fig\\_design\\_chart\}\{cylinders, [^}]*\}\}", tex)  # the caption's end
    assert r"\label{tab:design_chart}" in tex and "the TMD wins at every cylinder" in tex
    assert r"\textbf{holds}" in tex and r"\textit{undetermined}" in tex
    assert number_literals(tex.split(r"\begin{longtable}")[0]) == []  # the words around the table
    counts = article.verdict_counts(_chart_claims(), "designChartVerdicts")
    assert (counts["designChartVerdictsHold"], counts["designChartVerdictsFail"],
            counts["designChartVerdictsUndetermined"]) == (1, 1, 1)
    used = set(re.findall(r"\\(designChart[A-Za-z]+)", tex))
    assert used <= {*counts, "designChartListHold"}, used


def test_without_the_chart_the_article_says_how_to_build_it(tmp_path):
    import runpy

    script = runpy.run_path(str(REPO / "workflow" / "scripts" / "paper_optional.py"))
    out = {"design_chart": str(tmp_path / "design_chart.tex")}
    script["main"]({"design_chart": []}, out, __import__("logging").getLogger("t"), design_chart=False)
    text = (tmp_path / "design_chart.tex").read_text()
    assert len(text.strip().splitlines()) == 1
    assert r"paper.design\_chart: true" in text and "snakemake -j2 cylinders" in text
    assert number_literals(text) == []


@pytest.mark.parametrize("value", ["yes", 1, None])
def test_the_schema_refuses_a_non_boolean_paper_design_chart_naming_the_key(value):
    from vivnes.config.checks import schema_problems
    from wfhelp import tiny_config

    cfg = tiny_config()
    schema = str(REPO / "workflow" / "schemas" / "config.schema.yaml")
    assert schema_problems(cfg, schema) == [] and cfg["paper"]["design_chart"] is False
    cfg["paper"]["design_chart"] = value
    problems = schema_problems(cfg, schema)
    assert problems and all(p.startswith("paper.design_chart") for p in problems), problems


# --- the article built on the tiny config -------------------------------------------------

HAVE_TEX = article.tex_problem() is None and shutil.which("pdffonts") is not None
IN_CI = bool(os.environ.get("VIVNES_REQUIRE_TEX"))  # .ci/run installs TeX and sets it


def _paper_copy(tiny_absorbers, tmp_path, name):
    from wfhelp import copy_run

    d = copy_run(tiny_absorbers, tmp_path / name)
    shutil.copytree(PAPER, d / "paper")  # the copied workflow's article sources
    return d


def _pdf_text(pdf: Path) -> str:
    return subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True,
                          check=True).stdout


@pytest.mark.slow
@pytest.mark.skipif(not HAVE_TEX and not IN_CI, reason="TeX Live / poppler-utils not installed (README)")
def test_the_article_builds_and_passes_the_checks(tiny_absorbers, tmp_path):
    from wfhelp import smk

    d = _paper_copy(tiny_absorbers, tmp_path, "a")
    r = smk(d, "paper")
    assert r.returncode == 0, r.stdout + r.stderr
    pdf = d / "results" / "paper" / "article.pdf"
    assert article.log_problems((d / "results" / "paper" / "article.log").read_text(errors="replace")) == []
    fonts = subprocess.run(["pdffonts", str(pdf)], capture_output=True, text=True, check=True).stdout
    rows = fonts.splitlines()[2:]
    assert rows and not [f for f in rows if "Type 3" in f], fonts
    assert all(f.split()[-5] == "yes" for f in rows), fonts  # every font embedded
    text = _pdf_text(pdf)
    assert "??" not in text
    numbers = (d / "results" / "paper" / "numbers.tex").read_text()
    shown = re.search(r"\\newcommand\{\\bandSoptimumS\}\{([^}]*)\}", numbers).group(1)
    assert re.search(rf"S = {re.escape(shown)}\b", text), shown
    total = re.search(r"\\newcommand\{\\claimsTotal\}\{(\d+)\}", numbers).group(1)
    assert f"of {total} are reproduced" in " ".join(text.split())
    assert "The design chart is not part of this build" in " ".join(text.split())  # paper.design_chart: false
    # a config edit reruns the jobs of its result, then only the numbers, the tables they
    # feed and the PDF; a layout edit only the figures and the PDF
    from wfhelp import planned, tiny_config, write_config

    for edit, wanted, unwanted in (
            (lambda c: c["sweeps"]["fig07"].update(values=[0.05, 0.2]),
             {"sweep_curve", "claims", "paper_numbers", "paper_claims_table", "paper_pdf"},
             {"paper_absorbers_table", "paper_robustness_table", "paper_design_chart", "absorbers_table"}),
            (lambda c: c["plot"].update(fontsize=8.0), {"plot_bifurcation", "paper_pdf"},
             {"paper_numbers", "paper_claims_table", "paper_absorbers_table", "claims"})):
        cfg = tiny_config()
        edit(cfg)
        write_config(d, cfg)
        jobs = planned(d, target="paper")
        write_config(d, tiny_config())
        assert wanted <= set(jobs) and not unwanted & set(jobs), jobs
    # a second build of the same results gives the same bytes
    first = pdf.read_bytes()
    r = smk(d, "paper", "--forcerun", "paper_pdf")
    assert r.returncode == 0, r.stdout + r.stderr
    assert pdf.read_bytes() == first


@pytest.mark.slow
@pytest.mark.skipif(not HAVE_TEX and not IN_CI, reason="TeX Live / poppler-utils not installed (README)")
def test_with_paper_design_chart_the_article_shows_the_charts_claims(tiny_absorbers, tmp_path):
    from vivnes.io import read_csv
    from wfhelp import planned, smk, tiny_config, write_config

    d = _paper_copy(tiny_absorbers, tmp_path, "chart")
    cfg = tiny_config()
    cfg["paper"]["design_chart"] = True
    write_config(d, cfg)
    jobs = planned(d, target="paper")
    assert {"design_cell", "design_table", "design_figure", "paper_design_chart"} <= set(jobs), jobs
    assert not [j for j in jobs if "variants" in j or j.startswith("robustness")], jobs  # no variant's chart
    r = smk(d, "paper")
    assert r.returncode == 0, r.stdout + r.stderr
    assert article.log_problems((d / "results" / "paper" / "article.log").read_text(errors="replace")) == []
    pdf = d / "results" / "paper" / "article.pdf"
    # the text in reading order (not -layout, which interleaves a table's wrapped cells)
    raw = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    text = " ".join(raw.replace("’", "'").split())
    claims = read_csv(d / "results" / "tables" / "design_chart_claims.csv")
    # five rules, and with the limit, and the paper's cell against the absorber study
    assert len(claims) == 11 and set(claims["where"]) == {"design chart"}
    for c in claims.claim:
        assert c in text, c
    assert "snakemake results/fig_design_chart.pdf" in text and "not part of this build" not in text.split(
        "Robustness to the assumptions")[0]
    numbers = (d / "results" / "paper" / "numbers.tex").read_text()
    total = re.search(r"\\newcommand\{\\designChartVerdictsTotal\}\{(\d+)\}", numbers).group(1)
    assert int(total) == len(claims) and f"Of the chart's {total} rules" in text


@pytest.mark.slow
def test_paper_without_tex_stops_before_any_job_naming_the_install(tmp_path):
    import forkrun
    from wfhelp import copy_workflow, smk_cmd

    d = copy_workflow(tmp_path)
    shutil.copytree(PAPER, d / "paper")
    bindir = tmp_path / "bin"  # the system's programs but TeX's
    bindir.mkdir()
    for p in sorted(Path("/usr/bin").iterdir()):
        if p.name not in article.TEX_PROGRAMS and not (bindir / p.name).exists():
            (bindir / p.name).symlink_to(p)
    env = dict(os.environ, PATH=str(bindir))
    # `paper`, and whatever else plans the article's compile (its rule, its files)
    for target in ("paper", "paper_pdf", "results/paper/article.log"):
        r = forkrun.run(smk_cmd(d, target), env=env)
        assert r.returncode != 0, target
        problem = [line for line in (r.stdout + r.stderr).splitlines() if article.TEX_INSTALL in line]
        assert problem and "latexmk" in problem[0], r.stdout + r.stderr
        assert not (d / "results").exists()  # no job ran
    # a target that compiles no article is not refused
    assert forkrun.run(smk_cmd(d, "-n", "results/fig02.pdf"), env=env).returncode == 0


def test_saved_figures_embed_truetype_not_type3_fonts(tmp_path):
    """The article's PDF may hold no Type 3 font: the figures it includes are TrueType."""
    from vivnes.present.figstyle import plt, save_figure

    fig, ax = plt.subplots(figsize=(2, 1.5))
    ax.plot([0, 1], [0, 1])
    ax.set_xlabel(r"$\tau = \omega t$ [-]")
    save_figure(fig, tmp_path / "f.pdf")
    data = (tmp_path / "f.pdf").read_bytes()
    assert b"/Type3" not in data and b"/FontFile2" in data


def test_an_optimum_of_a_flow_the_article_does_not_discuss_gets_no_macro():
    """``pso.flows`` may add a reading (here ``fixedU``): the article's numbers job once failed
    on it with a bare KeyError, after `all` had run."""
    row = {"criterion": "S", "m_r": 0.2, "r_r": 0.1, "S": 0.5, "A": 0.1, "A_LO": 0.3, "U": 1.3,
           "nes_share": 40.0, "dissipated_share": 30.0, "regime": "SMR"}
    optima = pd.DataFrame([{**row, "flow": "band"}, {**row, "flow": "fixedU"}])
    numbers = article.optima_numbers(optima)
    assert numbers["bandSoptimumMr"] == 0.2 and numbers["bandSoptimumRegime"] == "SMR"
    assert not [k for k in numbers if "fixed" in k.lower()]
