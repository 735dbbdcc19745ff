"""report.html and the pages of `pih compare --html` and `pih report RUN_DIR... --html`, without a browser: the
HTML parsed, every table of report.md and every figure's caption on the page, nothing fetched from a network, and a
label holding `<script>` shown as text. tests/browser/ loads the same pages in a real browser."""

from __future__ import annotations

import json
import re
from html.parser import HTMLParser
from pathlib import Path

import pytest
from typer.testing import CliRunner

from pih.cli import app
from pih.report.build import build_report
from pih.report.compare import compare_runs
from pih.report.expectations import CheckResult
from pih.report.html import REPORT_HTML, page_segments, replay_command
from pih.report.html_compare import compare_page
from pih.report.html_family import FamilyRun, family_frame, family_page
from pih.report.table import Table
from pih.report.verdicts import read_verdicts, write_verdicts
from pih.report.view import RunView
from pih.store import RunDirectory
from tests.conftest import small_campaign
from tests.report.test_expectations import FAST, make_run

EVIL = "<script>alert('x')</script> arm"
PLAIN = "plain arm"


class Page(HTMLParser):
    """What a test reads off a page: every tag's attributes, the tables (caption, header, body rows, as text), the
    figure captions, and the text of each <script>."""

    def __init__(self, text: str) -> None:
        super().__init__(convert_charrefs=True)
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.tables: list[dict] = []
        self.figcaptions: list[str] = []
        self.scripts: list[str] = []
        self._stack: list[str] = []
        self._text: list[str] | None = None
        self._row: list[str] | None = None
        self._section = ""
        self.feed(text)

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.append((tag, dict(attrs)))
        if tag in ("br", "div") and self._text is not None:
            self._text.append(" ")
        if tag == "table":
            self.tables.append({"id": dict(attrs).get("id"), "caption": "", "header": [], "rows": []})
        elif tag in ("thead", "tbody"):
            self._section = tag
        elif tag == "tr":
            self._row = []
        elif tag in ("td", "th", "caption", "figcaption", "script"):
            self._text = []

    def handle_endtag(self, tag: str) -> None:
        text = " ".join("".join(self._text or []).split())
        if tag in ("td", "th") and self._row is not None:
            self._row.append(text)
        elif tag == "tr" and self._row is not None and self.tables:
            (self.tables[-1]["header"] if self._section == "thead" else self.tables[-1]["rows"]).append(self._row)
            self._row = None
        elif tag == "caption" and self.tables:
            self.tables[-1]["caption"] = text
        elif tag == "figcaption":
            self.figcaptions.append(text)
        elif tag == "script":
            self.scripts.append("".join(self._text or []))
        if tag in ("td", "th", "caption", "figcaption", "script"):
            self._text = None

    def handle_data(self, data: str) -> None:
        if self._text is not None:
            self._text.append(data)

    def table(self, header: list[str]) -> dict | None:
        return next((t for t in self.tables if t["header"] and t["header"][0] == header), None)

    def urls(self) -> list[str]:
        return [v or "" for tag, attrs in self.tags for k, v in attrs.items() if k in ("src", "href", "poster")]


def synthetic_run(folder: Path) -> RunDirectory:
    """A finished run of two arms (one labelled with a <script>), with errors and an invalid row, a strategy field of
    its own, a paper reference, and one trace: no physics, the rows written as a run writes them."""
    labels = [EVIL, PLAIN]
    rows = []
    for trial in range(6):
        for label in labels:
            status = "error" if (trial, label) == (4, PLAIN) else "invalid" if (trial, label) == (5, EVIL) else "ok"
            success = status == "ok" and trial % 3 != 2
            rows.append({
                "trial": trial, "strategy": label, "seed": 100 + trial, "status": status, "success": success,
                "time_s": 1.0 + trial, "reason": "" if success else f"gave up <b>{trial}</b>\nsecond line",
                "initial_error": {"x_mm": 0.1 * trial - 0.2, "y_mm": 0.05 * trial, "distance_mm": 0.1 * trial},
                "wall_s": 0.1, "final_offset_mm": 0.01 + 0.01 * trial, "strategy_name": "dummy", "passes": trial,
            })  # fmt: skip
    campaign = {
        "name": "synthetic html", "seed": 5, "trials": 6, "scenario": {"name": "round_60mm"},
        "strategies": [{"label": label, "name": "dummy"} for label in labels],
        "description": "A made-up run for the page's tests.",
        "reference": {"source": "Made-up paper <i>(2026)</i>",
                      "strategies": {PLAIN: {"success_rate": 0.9, "mean_time_s": 2.5}}},
    }  # fmt: skip
    manifest = {
        "campaign": campaign, "arms": [{"label": label, "strategy": "dummy"} for label in labels],
        "status": "complete", "seed": 5, "code": {"version": "0.1.0", "commit": "abc123", "dirty": False},
        "versions": {"mujoco": "4.0.1", "numpy": "2.4.6", "python": "3.11.7"}, "campaign_file": "campaigns/x.yaml",
        "started": "2026-12-15T00:00:00+00:00", "finished": "2026-12-15T00:01:00+00:00",
    }  # fmt: skip
    run_dir = RunDirectory(folder)
    folder.mkdir(parents=True)
    run_dir.write_manifest(manifest)
    for row in rows:
        run_dir.append(row)
    trace = ["t_s,x_m,y_m,cmd_x_m,cmd_y_m,wrist_fx_n,wrist_fy_n,wrist_fz_n,wrist_mx_nm,wrist_my_nm,wrist_mz_nm"]
    trace += [f"{i * 0.01:.2f},0,0,0,0,{i % 5},{-i % 3},{i / 10},0.01,0.02,0.0" for i in range(200)]
    run_dir.write_text("traces/trial-0-plain_arm.csv", "\n".join(trace) + "\n")
    return run_dir


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory):
    """The synthetic run with `pih check`'s verdicts stored, its report built once for the module."""
    run_dir = synthetic_run(tmp_path_factory.mktemp("html") / "run")
    results = [
        CheckResult("synthetic html", f"{PLAIN}: success rate", "66.7 %", "in [50 %, 100 %]", True),
        CheckResult("synthetic html", f"{EVIL}: mean time", "9 s", "in [1 s, 2 s]", False, "slower <em>than</em>"),
    ]
    write_verdicts(run_dir, campaign_file=Path("campaigns/x.yaml"), mode="bands (no blessed reference)",
                   results=results)  # fmt: skip
    report = build_report(run_dir)
    text = (run_dir.path / REPORT_HTML).read_text(encoding="utf-8")
    return run_dir, report, text, Page(text)


def _plain(cell: str) -> str:
    return " ".join(re.sub(r"[*`]", "", cell).split())


def markdown_tables(markdown: str) -> list[tuple[list[str], list[list[str]]]]:
    """report.md's pipe tables: header and body cells, as text."""
    tables, lines = [], markdown.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("|") and i + 1 < len(lines) and lines[i + 1].startswith("|---"):
            cells = lambda row: [_plain(c) for c in row.strip().strip("|").split(" | ")]  # noqa: E731
            body = []
            for row in lines[i + 2 :]:
                if not row.startswith("|"):
                    break
                body.append(cells(row))
            tables.append((cells(line), body))
    return tables


def test_the_page_holds_every_table_of_report_md_and_every_figure_caption(built) -> None:
    run_dir, report, _, page = built
    assert report.html == run_dir.path / REPORT_HTML
    tables = markdown_tables(report.markdown)
    assert len(tables) >= 2  # the summary and the failures
    for header, body in tables:
        shown = page.table(header)
        assert shown is not None, f"no table with header {header}"
        assert shown["rows"] == body
    summary = page.table(tables[0][0])
    assert "paper success" in summary["header"][0] and "success (95 % CI)" in summary["header"][0]
    assert summary["caption"] == "synthetic html: each strategy beside the paper's figures"
    plain = next(r for r in summary["rows"] if r[0] == PLAIN)
    assert "90.0 %" in plain and "2.50" in plain  # the paper's figures beside the simulated ones
    assert len(report.figures) >= 2  # final offsets and the trace
    for figure in report.figures:
        caption = " ".join(str(figure.caption if hasattr(figure, "caption") else Path(figure).stem).split())
        assert any(caption in shown for shown in page.figcaptions), caption
    images = [attrs["src"] for tag, attrs in page.tags if tag == "img"]
    assert len(images) == len(report.figures) and all((run_dir.path / src).is_file() for src in images)


def test_the_page_asks_no_network_and_carries_plotly_once(built) -> None:
    _, _, text, page = built
    for url in page.urls():
        assert not re.match(r"^\s*(https?:)?//", url, re.I), url
    assert all(not attrs.get("src") for tag, attrs in page.tags if tag == "script")  # every script inline
    assert sum("plotly.js v" in s for s in page.scripts) == 1
    assert "Plotly.newPlot" in text and text.count('class="plotly-graph-div"') >= 3  # starts, times, the trace


def test_labels_and_reasons_are_escaped(built) -> None:
    _, _, text, page = built
    assert "<script>alert(" not in text and "&lt;script&gt;alert(" in text
    assert "<b>0</b>" not in text and "<i>(2026)</i>" not in text and "<em>than</em>" not in text
    trials = next(t for t in page.tables if t["id"] == "trial-table")
    assert {row[1] for row in trials["rows"]} == {EVIL, PLAIN}  # shown as the text it is


def test_the_trial_table_has_every_row_its_replay_command_and_trace_link(built) -> None:
    run_dir, _, _, page = built
    trials = next(t for t in page.tables if t["id"] == "trial-table")
    header = trials["header"][0]
    assert header[:6] == ["trial", "arm", "start (mm)", "start distance (mm)", "outcome", "reason"]
    assert "passes" in header and header[-2:] == ["replay", "files"]
    assert len(trials["rows"]) == 12
    outcomes = {(int(r[0]), r[1]): r[4] for r in trials["rows"]}
    assert outcomes[(4, PLAIN)] == "error" and outcomes[(5, EVIL)] == "invalid" and outcomes[(2, PLAIN)] == "failed"
    assert outcomes[(0, EVIL)] == "success"
    row = next(r for r in trials["rows"] if r[:2] == ["0", PLAIN])
    assert row[-2] == replay_command(str(run_dir.path), 0, PLAIN)
    assert row[-2].endswith("--trial 0 --strategy 'plain arm'") and row[-1] == "trace"
    assert "traces/trial-0-plain_arm.csv" in page.urls()
    rows = [attrs for tag, attrs in page.tags if tag == "tr" and "data-arm" in attrs]
    assert {a["data-arm"] for a in rows} == {EVIL, PLAIN}
    assert {a["data-outcome"] for a in rows} == {"success", "failed", "error", "invalid"}
    options = {attrs.get("value") for tag, attrs in page.tags if tag == "option"}
    assert {EVIL, PLAIN, "success", "failed", "error", "invalid"} <= options


def test_pih_checks_verdicts_are_shown_and_go_stale_when_the_rows_change(built, tmp_path: Path) -> None:
    run_dir, _, text, page = built
    verdicts = next(t for t in page.tables if t["id"] == "check-table")
    assert "1 of 2 expectations fell outside" in " ".join(text.split())
    assert verdicts["rows"][0][-1] == "pass" and verdicts["rows"][1][-1].startswith("FAIL")
    assert "slower <em>than</em>" in verdicts["rows"][1][-1]  # the detail, as text
    copy = RunDirectory(tmp_path / "copy")
    copy.path.mkdir()
    for name in ("manifest.json", "trials.jsonl", "check.json"):
        (copy.path / name).write_bytes((run_dir.path / name).read_bytes())
    assert read_verdicts(copy.path).stale is False
    copy.append({**json.loads((run_dir.path / "trials.jsonl").read_text().splitlines()[0]), "trial": 6})
    assert read_verdicts(copy.path).stale is True
    (copy.path / "check.json").write_text("{not json")
    assert "could not be read" in read_verdicts(copy.path).problem


def test_figure_lines_of_report_md_become_the_captioned_gallery() -> None:
    blocks = ["# title", "", "text", "## Figures", "", "![Figure 1](a.png)", "", "*Figure 1.* A caption (PDF)", "",
              Table("failures", ["x"], [["1"]], title="Failures", level=2)]  # fmt: skip
    segments = page_segments(blocks, {"a.png"}, {"A caption"})
    kinds = [s.kind for s in segments]
    assert kinds == ["markdown", "figures", "markdown", "table"]
    assert "title" not in segments[0].html and "<h2>Figures</h2>" in segments[0].html
    assert "caption" not in segments[2].html.lower()


def test_the_compare_page_sets_both_runs_side_by_side_with_the_flips(tmp_path: Path) -> None:
    after = list(FAST)
    after[2] = (False, 60.0)
    a, b = make_run({"fast": FAST}), make_run({"fast": after})
    run_a, run_b = tmp_path / "run a", tmp_path / "run-b"
    text = compare_page(compare_runs(a, b), a, b, run_a=run_a, run_b=run_b, out=tmp_path / "compare.html")
    page = Page(text)
    summaries = [t for t in page.tables if t["header"] and t["header"][0][0] == "strategy" and t["caption"]]
    assert len(summaries) == 2
    comparison = page.table(["strategy", "paired", "success A", "success B", "McNemar p", "mean time A s",
                             "mean time B s", "B − A s [95 %]"])  # fmt: skip
    assert comparison["rows"][0][:2] == ["fast", "20"]
    flips = next(t for t in page.tables if t["id"] == "flip-table")
    assert flips["rows"] == [["fast", "2", "1002", "success", "failure: budget",
                              f"A: pih run trial '{run_a}' --trial 2 --strategy fast "
                              f"B: pih run trial {run_b} --trial 2 --strategy fast"]]  # fmt: skip
    assert "plotly.js v" not in text and not any(re.match(r"^(https?:)?//", u) for u in page.urls())


def test_the_family_page_plots_the_swept_variable_with_intervals(tmp_path: Path) -> None:
    views = []
    for pitch in (0.06, 0.1):
        view = make_run({f"spiral [p {pitch}]": FAST})
        view.manifest["campaign"]["variants"] = [{"name": f"p {pitch}", "params": {"pitch_mm": pitch}}]
        view.manifest["arms"] = [{"label": f"spiral [p {pitch}]", "strategy": "spiral", "variant": f"p {pitch}"}]
        views.append(RunView(view.manifest, view.rows))
    runs = [FamilyRun(tmp_path / f"run{i}", view) for i, view in enumerate(views)]
    frame, swept = family_frame(runs)
    assert swept == ["params.pitch_mm"] and frame["params.pitch_mm"].tolist() == [0.06, 0.1]
    page = Page(family_page(runs, tmp_path / "family.html"))
    table = next(t for t in page.tables if t["id"] == "headline-table")
    assert table["header"][0][:4] == ["run", "campaign", "arm", "params.pitch_mm"]
    assert [r[3] for r in table["rows"]] == ["0.06", "0.1"]
    assert all("90.0 % [" in r[5] for r in table["rows"])  # 18 of 20 with the Wilson interval
    assert sum("plotly.js v" in s for s in page.scripts) == 1
    assert any('"error_y"' in s for s in page.scripts)


@pytest.mark.slow  # a campaign run and checked through the CLI
def test_pih_check_stores_its_verdicts_and_the_report_shows_them(write_campaign, tmp_path: Path) -> None:
    expect = {"arms": {"Archimedes spiral": {"success_rate": [0.5, 1.0], "errors_max": 0}}}
    campaign = write_campaign(small_campaign(trials=2, expect=expect))
    out = tmp_path / "run"
    result = CliRunner().invoke(app, ["check", str(campaign), "--out", str(out), "--jobs", "1"])
    assert result.exit_code == 0, result.output
    stored = json.loads((out / "check.json").read_text())
    assert stored["passed"] is True and stored["results"][0]["name"] == "Archimedes spiral: success rate"
    page = Page((out / REPORT_HTML).read_text(encoding="utf-8"))
    verdicts = next(t for t in page.tables if t["id"] == "check-table")
    assert [r[0] for r in verdicts["rows"]] == [r["name"] for r in stored["results"]]
    assert {r[-1] for r in verdicts["rows"]} == {"pass"}
