"""The figure check finds what a reader would notice, each on a figure built to show it, and nothing on a clean
one; pih's style writes PNG at 300 dpi beside PDF and SVG."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from matplotlib.ticker import LogFormatterSciNotation

from pih.report.figure_check import figure_problems
from pih.report.figure_file import (
    checking_figures,
    figure_formats,
    new_figure,
    pih_style,
    plain_log_ticks,
    plain_number,
    save_figure,
)


def clean_figure():
    fig = new_figure(4, 3)
    ax = fig.add_subplot()
    ax.plot([0, 1, 2], [0, 1, 4], marker="o", label="data")
    ax.set(xlabel="time (s)", ylabel="force (N)")
    fig.legend(loc="outside right upper")
    return fig


def problems_of(fig) -> list[str]:
    with pih_style():
        return figure_problems(fig)


def test_a_clean_figure_has_no_problems():
    assert problems_of(clean_figure()) == []


def test_overlapping_texts_are_found():
    fig = clean_figure()
    fig.axes[0].text(1, 1, "a note", fontsize=8)
    fig.axes[0].text(1, 1, "another note", fontsize=8)
    assert any("overlap" in p and "a note" in p for p in problems_of(fig))


def test_tick_labels_run_together_are_found():
    """Ticks so dense that their labels touch ('0.220.24'), as the spiral figure's log axis had them."""
    fig = new_figure(2.5, 2)
    ax = fig.add_subplot()
    ax.plot([0.1, 0.3], [1, 2])
    ax.set_xticks(np.arange(0.1, 0.31, 0.02))
    ax.set(xlabel="p·v (mm²/s)", ylabel="time (s)")
    assert any("overlap" in p for p in problems_of(fig))


def test_text_off_the_canvas_is_found():
    fig = clean_figure()
    fig.text(0.98, 0.5, "far off")
    assert any("leaves the canvas" in p and "far off" in p for p in problems_of(fig))


def test_an_axis_without_label_or_unit_is_found():
    fig = clean_figure()
    fig.axes[0].set_xlabel("")
    fig.axes[0].set_ylabel("force")
    problems = problems_of(fig)
    assert "x axis without a label" in problems
    assert any("'force' has no unit" in p for p in problems)


def test_a_legend_over_data_is_found():
    fig = new_figure(4, 3)
    ax = fig.add_subplot()
    x = np.linspace(0, 1, 50)
    ax.plot(x, x, marker="o", label="points everywhere")
    ax.plot(x, 1 - x, marker="s", label="and here")
    ax.set(xlabel="x (mm)", ylabel="y (mm)")
    ax.legend(loc="center")
    assert any("legend covers" in p for p in problems_of(fig))


def test_a_tick_label_that_is_not_a_plain_number_is_found():
    fig = clean_figure()
    ax = fig.axes[0]
    ax.set_yscale("log")
    ax.set_ylim(0.5, 50)
    ax.yaxis.set_major_formatter(LogFormatterSciNotation())
    assert any("is not a plain number" in p for p in problems_of(fig))
    plain_log_ticks(ax.yaxis)
    assert not any("is not a plain number" in p for p in problems_of(fig))


def test_data_outside_the_axis_limits_is_found():
    """An error bar cut off by the axis, as the spiral figure's was."""
    fig = clean_figure()
    ax = fig.axes[0]
    ax.errorbar([1], [2], yerr=[[0.5], [10]], fmt="o")
    ax.set_ylim(-1, 5)
    assert any("outside the axis limits" in p for p in problems_of(fig))


def test_plain_numbers_have_no_exponent():
    assert [plain_number(v) for v in (1e-4, 0.05, 1.0, 250.0, -2.5)] == ["0.0001", "0.05", "1", "250", "−2.5"]


def test_save_figure_writes_vector_files_and_a_300_dpi_png(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    monkeypatch.delenv("PIH_FIGURE_FORMATS", raising=False)
    with checking_figures():
        figure = save_figure(clean_figure(), tmp_path / "clean.png", "A clean   figure.\n Two lines.")
    assert figure.caption == "A clean figure. Two lines."
    assert figure.problems == ()
    assert set(figure.files) == {"png", "pdf", "svg"}
    assert (tmp_path / "clean.pdf").read_bytes().startswith(b"%PDF")
    assert b"<svg" in (tmp_path / "clean.svg").read_bytes()
    width, height = struct.unpack(">II", (tmp_path / "clean.png").read_bytes()[16:24])
    assert (width, height) == (4 * 300, 3 * 300)
    again = save_figure(clean_figure(), tmp_path / "again.png", "same")
    for suffix in ("pdf", "svg"):  # no creation date: the same figure gives the same bytes
        assert (tmp_path / f"clean.{suffix}").read_bytes() == (tmp_path / f"again.{suffix}").read_bytes()
    assert again.problems == ()  # outside checking_figures nothing is checked


def test_figure_formats_may_be_narrowed_to_png(monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setenv("PIH_FIGURE_FORMATS", "svg")
    assert figure_formats() == ("png", "svg")
    monkeypatch.setenv("PIH_FIGURE_FORMATS", "png,eps")
    with pytest.raises(Exception, match="unknown format eps"):
        figure_formats()


@pytest.mark.slow  # runs a campaign and reports it twice
def test_pih_report_check_figures_prints_each_problem_and_exits_1(write_campaign, tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from pih.cli import app
    from pih.report import figure_file
    from tests.conftest import small_campaign

    out = tmp_path / "run"
    ran = CliRunner().invoke(app, ["run", "campaign", str(write_campaign(small_campaign(trials=2))), "--out", str(out)])
    assert ran.exit_code == 0, ran.output
    clean = CliRunner().invoke(app, ["report", str(out), "--check-figures"])
    assert clean.exit_code == 0, clean.output
    monkeypatch.setattr(figure_file, "figure_problems", lambda fig: ["texts 'a' and 'b' overlap"])
    flagged = CliRunner().invoke(app, ["report", str(out), "--check-figures"])
    assert flagged.exit_code == 1
    assert f"figure {out / 'final_offset.png'}: texts 'a' and 'b' overlap" in flagged.output
