"""`pih report --latex`: each report.md table as booktabs LaTeX, checked without compiling: the expected columns
and rows, the paper's column beside the simulated one, escaped labels, and the files the command writes."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pih.cli import app
from pih.report.latex import MATH, TEXT, escape, latex_table, latex_text, slug
from pih.report.markdown import summary_block
from pih.report.summary import summarise
from pih.report.table import Table
from pih.report.view import RunView
from pih.store import RunDirectory
from tests.report.papers.test_layered import P_REFERENCE, P_ROWS, manifest

LABELS = ["μ 0.3", "GA-SVM", "spiral, 0.09 mm pitch"]


def view() -> RunView:
    rows = [{"trial": t, "strategy": label, "status": "ok", "success": t < 1 + k, "time_s": 2.0 + t,
             "reason": "" if t < 1 + k else "time budget of 10 s spent"}
            for k, label in enumerate(LABELS) for t in range(4)]  # fmt: skip
    reference = {"source": "paper_000 & co", "strategies": {"GA-SVM": {"success_rate": 0.5, "mean_time_s": 9.55}}}
    campaign = {"name": "escapes", "seed": 1, "trials": 4, "scenario": {"name": "x"},
                "strategies": [{"label": label} for label in LABELS], "reference": reference}  # fmt: skip
    arms = [{"label": label, "strategy": "spiral"} for label in LABELS]
    return RunView({"campaign": campaign, "arms": arms, "status": "complete"}, rows)


def body(tex: str) -> list[list[str]]:
    """The tabular's lines between \\toprule and \\bottomrule, split into cells (\\midrule kept as a line)."""
    inner = tex.split("\\toprule\n", 1)[1].split("\\bottomrule", 1)[0]
    return [[c.strip() for c in line.strip().removesuffix("\\\\").split(" & ")] for line in inner.strip().splitlines()]


@pytest.mark.parametrize(
    ("text", "latex"),
    [("μ 0.3", r"$\mu$ 0.3"), ("GA-SVM", "GA-SVM"), ("spiral, 0.09 mm pitch", "spiral, 0.09 mm pitch"),
     ("50 %", r"50\,\%"), ("80.5 % [73.1 %, 86.3 %]", r"80.5\,\% [73.1\,\%, 86.3\,\%]"), ("–", "--"),
     ("Δθ ≥ 10°", r"$\Delta\theta$ $\geq$ 10$^{\circ}$"), ("a_b & c#1 {x} ~^\\ $", r"a\_b \& c\#1 \{x\} "
     r"\textasciitilde{}\textasciicircum{}\textbackslash{} \$"), ("p·v (mm²/s)", r"p$\cdot$v (mm$^{2}$/s)"),
     ("q̇±1", r"$\dot{q}\pm$1"), ("`key_depth` is *ground truth*", r"\texttt{key\_depth} is \emph{ground truth}")],
)  # fmt: skip
def test_labels_and_symbols_are_escaped_for_pdflatex(text: str, latex: str) -> None:
    assert latex_text(text) == latex


def test_every_mapped_symbol_becomes_ascii() -> None:
    assert all(escape(c).isascii() for c in (*MATH, *TEXT))
    assert slug("Table II: μ 0.3") == "table-ii-mu-0-3" and slug("GA-SVM [fast]") == "ga-svm-fast"


def test_the_summary_table_has_its_columns_and_a_row_per_strategy_with_the_paper_beside() -> None:
    run = view()
    table = summary_block(summarise(run), run)
    tex = latex_table(table, label="summary")
    assert tex.count(r"\toprule") == tex.count(r"\midrule") == tex.count(r"\bottomrule") == 1
    assert r"\begin{tabular}{lrrrrrrrr}" in tex and r"\label{tab:summary}" in tex
    header, rule, *rows = body(tex)
    assert header == ["strategy", "trials", r"success (95\,\% CI)", "paper success", "mean time s", "median s",
                      "std s", "paper mean s", "invalid/errors"]  # fmt: skip
    assert rule == [r"\midrule"] and [r[0] for r in rows] == [r"$\mu$ 0.3", "GA-SVM", "spiral, 0.09 mm pitch"]
    assert rows[1][2] == r"50.0\,\% (n = 4: too few for an interval)" and rows[1][3] == r"50.0\,\%"  # then paper
    assert rows[1][4] == "2.50" and rows[1][7] == "9.55" and rows[0][3] == "--"
    assert r"Paper figures: paper\_000 \& co." in tex
    assert tex.isascii()


def test_a_row_opening_with_a_bracket_is_not_read_as_the_previous_rows_argument() -> None:
    tex = latex_table(Table("t", ["a", "b"], [["x", "1"], ["[fast]", "2"]]), label="t")
    assert r"{}[fast] & 2 \\" in tex
    with pytest.raises(ValueError, match="2 columns"):
        Table("t", ["a", "b"], [["x"]])


def test_pih_report_latex_writes_every_table_beside_an_unchanged_report_md(tmp_path: Path) -> None:
    run_dir = RunDirectory(tmp_path / "run")
    run_dir.path.mkdir()
    run_dir.write_manifest(manifest("layered_p_phase", ["uni", "bi"], P_REFERENCE))
    for row in P_ROWS:
        run_dir.append(row)
    result = CliRunner().invoke(app, ["report", str(run_dir.path)])
    assert result.exit_code == 0, result.output
    plain = (run_dir.path / "report.md").read_text()
    (run_dir.path / "tables").mkdir()
    (run_dir.path / "tables" / "gone.tex").write_text("% Written by `pih report --latex` earlier\n")
    (run_dir.path / "tables" / "mine.tex").write_text("% the user's own file\n")
    result = CliRunner().invoke(app, ["report", str(run_dir.path), "--latex"])
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines()[-1] == str(run_dir.path)  # the contract: the path is the last line
    assert (run_dir.path / "report.md").read_text() == plain
    folder = run_dir.path / "tables"
    names = ["summary", "layered-table-i", "layered-power-change-bi-uni", "failures"]
    assert sorted(p.stem for p in folder.glob("*.tex")) == sorted([*names, "tables", "mine"])
    preview = (folder / "tables.tex").read_text()
    assert [m for m in re.findall(r"\\input\{(.+?)\}", preview)] == names and r"\usepackage{booktabs}" in preview
    table_i = (folder / "layered-table-i.tex").read_text()
    header, _, *rows = body(table_i)
    assert header[:3] == ["arm", "motion", r"success (95\,\% CI)"] and [r[0] for r in rows] == ["uni", "bi"]
    assert rows[0][3] == "12.00 (paper 10.97)" and r"$\Sigma$\_i" in table_i  # the paper's figure beside ours
    section = plain.split("### Table I (paper 002)", 1)[1].split("\n\n")[1]  # report.md's pipe table
    assert len(section.splitlines()) == 2 + len(rows)
    change = body((folder / "layered-power-change-bi-uni.tex").read_text())
    assert change[0] == ["quantity", r"simulated (95\,\% CI)", "paper"] and len(change) == 2 + 5
    assert all(p.read_text().isascii() for p in folder.glob("*.tex"))
