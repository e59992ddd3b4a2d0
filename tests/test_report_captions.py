"""Every report caption (workflow/report/*.rst) renders without a docutils system message
(Snakemake's report shows them in a "Docutils System Messages" box)."""
import copy
import io
from pathlib import Path

import jinja2
import pytest
import yaml
from docutils.core import publish_doctree

ROOT = Path(__file__).resolve().parents[1]
CAPTIONS = sorted((ROOT / "workflow" / "report").glob("*.rst"))


class Anything(jinja2.ChainableUndefined):
    """A rule's params and wildcards, which only a job knows: prints as 1, iterates as
    nothing, so that the caption's own reST is what is checked."""

    def __str__(self):
        return "1"

    def __float__(self):
        return 1.0

    def __int__(self):
        return 1

    def __call__(self, *args, **kwargs):
        return []

    def __iter__(self):
        return iter(())


class Snakemake:
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    params = Anything(name="params")
    wildcards = Anything(name="wildcards")


def messages(rst: str) -> str:
    """docutils' system messages of every level (info and up) for ``rst``."""
    stream = io.StringIO()
    publish_doctree(rst, settings_overrides={"warning_stream": stream, "report_level": 1,
                                             "halt_level": 5})
    return stream.getvalue()


def test_the_check_sees_a_bare_substitution():
    assert "Undefined substitution" in messages("integrator-dependent: |S_dop853 - S| above")


@pytest.mark.parametrize("path", CAPTIONS, ids=[p.name for p in CAPTIONS])
def test_caption_has_no_docutils_message(path):
    assert messages(_render(path, Snakemake)) == "", path.name


def _render(path: Path, snakemake) -> str:
    return jinja2.Environment(undefined=Anything).from_string(path.read_text()).render(
        snakemake=snakemake, categories=Anything(), files=Anything())


def test_the_swarm_captions_name_the_settings_a_criterion_overrides():
    class Overridden(Snakemake):
        config = copy.deepcopy(Snakemake.config)

    Overridden.config["pso"]["per_criterion"] = {"S": {"n_particles": 40}}
    for name in ("pso_convergence.rst", "pso_landscape.rst"):
        path = ROOT / "workflow" / "report" / name
        text = _render(path, Overridden)
        assert "``pso.per_criterion``): {'S': {'n_particles': 40}}." in text, text
        assert messages(text) == "", name
        assert "per_criterion" not in _render(path, Snakemake)  # the default config overrides nothing


def _report_calls():
    """Every report(...) marker of workflow/rules/*.smk: (file, its text)."""
    import re
    out = []
    for smk in sorted((ROOT / "workflow" / "rules").glob("*.smk")):
        text = smk.read_text()
        for m in re.finditer(r"report\(", text):
            depth, i = 1, m.end()
            while depth:
                depth += {"(": 1, ")": -1}.get(text[i], 0)
                i += 1
            out.append((smk.name, text[m.start():i]))
    return out


def test_every_figure_of_the_paper_carries_its_place_in_the_paper_order():
    from vivnes.pipeline.report_order import figure_labels

    figures = [call for _, call in _report_calls() if 'category="Figures"' in call]
    assert len(figures) == 5 and all("labels=" in call for call in figures)
    names = ["fig_phase", "fig10", "fig02", "fig09", "fig07", "fig06", "fig03"]
    order = sorted(names, key=lambda n: figure_labels(n, "")["figure"])
    assert order == ["fig02", "fig03", "fig06", "fig07", "fig09", "fig10", "fig_phase"]
    with pytest.raises(ValueError, match="fig_basins"):
        figure_labels("fig_basins", "")


def test_the_absorber_review_has_an_html_page_like_the_other_reviews():
    reviews = [call for _, call in _report_calls() if 'category="Reviews"' in call]
    assert any('"results/report/absorbers.html"' in call for call in reviews)
    for name in ("claims", "accuracy", "lyapunov", "robustness"):
        assert any(f'"results/report/{name}.html"' in call for call in reviews)
