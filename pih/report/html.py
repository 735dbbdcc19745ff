"""report.html: one offline page of a run (DESIGN.md section 3), beside report.md and built from the same blocks.

The page holds what report.md holds (its Markdown lines as HTML, its tables as HTML tables with the paper's column
beside the simulated one), the figures with their captions, interactive charts of the starts, the times and the
traced trials' wrench (pih.report.interactive), every trial in a table that sorts and filters with the command that
replays it and links to its trace and video, and `pih check`'s verdicts where it stored them (check.json).

Offline by construction: plotly.js is inlined once (the page then works copied alone, as a CI artifact or a mail
attachment, at the cost of its 4.8 MB, which a copy beside it would cost each run directory as well), every other
reference is a relative path into the run directory, and templates autoescape. Reads rows, the manifest and the
files the report wrote; no MuJoCo.
"""

from __future__ import annotations

import functools
import math
import re
import shlex
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any
from urllib.parse import quote

import pandas as pd
from markupsafe import Markup

from pih.report.figures import trace_subject
from pih.report.flat import flat_trials, nested_fields
from pih.report.interactive import outcome_of, start_scatter, time_strip, trace_plot
from pih.report.table import Block, Table
from pih.report.verdicts import CHECK_JSON, read_verdicts
from pih.report.view import RunView
from pih.rows import is_reserved, label_slug
from pih.store import RunDirectory

if TYPE_CHECKING:
    import jinja2
    from markdown_it import MarkdownIt

REPORT_HTML = "report.html"
TEMPLATES = Path(__file__).with_name("templates")
_IMAGE_LINE = re.compile(r"^\s*!\[[^\]]*\]\(<?([^)>\s]+)>?\)\s*$")
_NUMBER_CELL = re.compile(r"^[-+−]?(\d|\.\d)[\d.,]*(\s?%|\s?s)?(\s*\[.*\])?(\s*\(.*\))?$|^[–-]$|^\d+\s*(/|of)\s*\d+")
START_FIELDS = ("x_mm", "y_mm", "distance_mm", "azimuth_deg", "top_x_mm", "top_y_mm", "top_distance_mm")
LINKED_FILES = ("report.md", "summary.csv", "trials.csv", "trials.jsonl", "manifest.json", CHECK_JSON)


# ---------------------------------------------------------------------------------------------------- rendering


@functools.cache
def environment() -> jinja2.Environment:
    """The templates under pih/report/templates, autoescaped (a label holding `<script>` is shown, never run)."""
    import jinja2

    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES),
        autoescape=True,
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
    )


def render_page(template: str, **context: Any) -> str:
    """A page from `template`, with plotly.js inlined once (only where the page draws a chart)."""
    from plotly.offline import get_plotlyjs

    plotly_js = Markup(get_plotlyjs()) if context.get("has_plots", True) else Markup("")
    return environment().get_template(template).render(plotly_js=plotly_js, **context)


@functools.cache
def _markdown() -> MarkdownIt:
    from markdown_it import MarkdownIt

    return MarkdownIt("commonmark", {"html": False})  # raw HTML in a line is shown as text


def markdown_html(lines: Sequence[str]) -> Markup:
    """Markdown lines (report.md's: headings, paragraphs, lists, emphasis, code) as HTML; raw HTML is escaped."""
    text = "\n".join(lines).strip("\n")
    return Markup(_markdown().render(text)) if text else Markup("")


def inline_html(text: str) -> Markup:
    """One table cell's Markdown (emphasis, code) as inline HTML."""
    return Markup(_markdown().renderInline(text))


def href(path: str) -> str:
    """A relative path as a URL (each part percent-encoded)."""
    return quote(path, safe="/")


# ---------------------------------------------------------------------------------------------------- report.md


@dataclass
class Segment:
    """A piece of the page from report.md's blocks: Markdown lines as HTML, a table, or where the figures go."""

    kind: str  # "markdown", "table", "figures"
    html: Markup = field(default_factory=Markup)
    table: dict[str, Any] = field(default_factory=dict)


def table_context(table: Table) -> dict[str, Any]:
    """A report table as the template draws it: cells as inline HTML, numbers right-aligned, paper columns marked."""
    paper = [h.lower().startswith("paper") or "(paper" in h.lower() for h in table.header]
    numeric = [
        bool(table.rows) and all(_NUMBER_CELL.match(row[i].strip()) for row in table.rows)
        for i in range(len(table.header))
    ]
    classes = [" ".join(c for c, on in (("paper", p), ("num", n)) if on) for p, n in zip(paper, numeric, strict=True)]
    return {
        "id": f"table-{label_slug(table.name) or 'table'}",
        "name": table.name,
        "title": inline_html(table.title) if table.title else None,
        "level": min(max(table.level, 2), 6),
        "intro": markdown_html(table.intro),
        "header": [(inline_html(h), c) for h, c in zip(table.header, classes, strict=True)],
        "rows": [[(inline_html(cell), c) for cell, c in zip(row, classes, strict=True)] for row in table.rows],
        "notes": markdown_html(table.notes),
        "caption": table.caption or "",
    }


def page_segments(blocks: Sequence[Block], figure_names: set[str], captions: set[str]) -> list[Segment]:
    """report.md's blocks as page segments, its first heading (the page's title) left out; its figure lines (an
    image of one of the report's figures, and a caption line right after one) become one `figures` segment, where
    the page shows them captioned."""
    segments: list[Segment] = []
    lines: list[str] = []
    placed = after_image = False
    items = list(blocks)
    if items and isinstance(items[0], str) and items[0].startswith("# "):
        items = items[1:]

    def flush() -> None:
        if lines:
            segments.append(Segment("markdown", markdown_html(lines)))
            lines.clear()

    for block in items:
        if isinstance(block, Table):
            flush()
            segments.append(Segment("table", table=table_context(block)))
            after_image = False
            continue
        match = _IMAGE_LINE.match(block)
        if match and Path(match.group(1)).name in figure_names:
            if not placed:
                flush()
                segments.append(Segment("figures"))
                placed = True
            after_image = True
            continue
        if after_image and block.strip() and _caption_line(block, captions):
            continue
        after_image = after_image and not block.strip()
        lines.append(block)
    flush()
    if not placed:
        segments.append(Segment("figures"))
    return segments


def _caption_line(line: str, captions: set[str]) -> bool:
    """Whether a line right after a figure's image is its caption ('*Figure 3.* caption (PDF, SVG)')."""
    text = re.sub(r"[*_`]", "", line).strip()
    return bool(re.match(r"^(Figure|Fig\.)\s*\d+[.:]", text)) or any(c in text for c in captions)


# ---------------------------------------------------------------------------------------------------- figures


def figure_entries(run_path: Path, figures: Sequence[Any]) -> list[dict[str, Any]]:
    """Each figure as the page shows it: its SVG where one was written (else its PNG), caption, and every format."""
    entries = []
    for figure in figures:
        png = Path(getattr(figure, "png", figure))
        files = getattr(figure, "files", None) or {png.suffix.lstrip("."): png}
        present = {suffix: _in_run(run_path, Path(p)) for suffix, p in files.items()}
        present = {suffix: p for suffix, p in present.items() if (run_path / p).is_file()}
        shown = present.get("svg") or present.get("png") or _in_run(run_path, png)
        entries.append({
            "id": f"figure-{label_slug(png.stem)}",
            "src": href(shown.as_posix()),
            "caption": " ".join(str(getattr(figure, "caption", "") or png.stem).split()),
            "files": [(suffix, href(p.as_posix())) for suffix, p in sorted(present.items())],
        })  # fmt: skip
    return entries


def _in_run(run_path: Path, path: Path) -> Path:
    """A file of the run as a path relative to its directory (one named otherwise: by its name, beside the page)."""
    try:
        return path.relative_to(run_path)
    except ValueError:
        return Path(path.name)


# ---------------------------------------------------------------------------------------------------- trials


def replay_command(run_dir: str, trial: int, label: str) -> str:
    """The command that replays one row (`pih run trial`, pih/cli/run.py)."""
    return f"pih run trial {shlex.quote(run_dir)} --trial {trial} --strategy {shlex.quote(label)}"


def _cell(value: Any, *, cls: str = "", title: str = "") -> dict[str, str]:
    """A value as the trial table's cell: shown text (numbers to four significant digits, a gap as '–'), sort key,
    class (numbers right-aligned) and a tooltip."""
    if value is None or value is pd.NA or (isinstance(value, float) and math.isnan(value)):
        text, key, cls = "–", "", cls or "num"
    elif isinstance(value, bool):
        text, key = ("yes" if value else "no"), str(int(value))
    elif isinstance(value, int):
        text, key, cls = str(value), str(value), cls or "num"
    elif isinstance(value, float):
        text, key, cls = f"{value:.4g}", repr(value), cls or "num"
    else:
        text = key = str(value)
    return {"text": text, "sort": key, "cls": cls, "title": title}


def artifact_links(run_path: Path, trial: int, label: str) -> dict[str, str | None]:
    """The trial's trace CSV and video as relative links (None where the run has no such file)."""
    stem = f"trial-{trial}-{label_slug(label)}"
    names = {"trace": f"traces/{stem}.csv", "video": f"videos/{stem}.mp4"}
    return {kind: href(name) if (run_path / name).is_file() else None for kind, name in names.items()}


def trial_table(view: RunView, run_path: Path, run_ref: str) -> dict[str, Any]:
    """Every row of the run for the trial table: key, start, outcome, reason, time, the strategy's own fields, the
    replay command and the trial's files."""
    flat = flat_trials(view.rows)
    nested = nested_fields(view.rows)
    starts = [c for c in flat.columns if c.startswith("initial_error.")]
    extra_starts = [c for c in starts if c.removeprefix("initial_error.") not in START_FIELDS]
    own = [c for c in flat.columns if not is_reserved(c.split(".")[0]) and not c.startswith("initial_error.")]
    variant = "variant" in flat.columns and bool(flat["variant"].notna().any())
    columns = ["trial", "arm", *(["variant"] if variant else []), "start (mm)", "start distance (mm)"]
    columns += [c.removeprefix("initial_error.") for c in extra_starts]
    columns += ["outcome", "reason", "time (s)", *[f"{n} (records)" for n in nested], *own, "replay", "files"]
    by_key = {(int(r["trial"]), str(r["strategy"])): r for r in view.rows}
    records = []
    for r in flat.to_dict("records"):
        trial, label = int(r["trial"]), str(r["strategy"])
        row = by_key.get((trial, label), {})
        start = row.get("initial_error") or {}
        at_top = start.get("top_x_mm") is not None
        x, y = (start.get("top_x_mm"), start.get("top_y_mm")) if at_top else (start.get("x_mm"), start.get("y_mm"))
        distance = start.get("top_distance_mm") if at_top else start.get("distance_mm")
        if at_top and distance is None and x is not None and y is not None:
            distance = math.hypot(x, y)
        outcome = outcome_of(str(r["status"]), bool(r["success"]))
        reason = str(r.get("reason") or "")
        cells = [_cell(trial), _cell(label)]
        cells += [_cell(r.get("variant"))] if variant else []
        start = _cell(None if x is None or y is None else f"{x:.3f}, {y:.3f}" + (" (top)" if at_top else ""))
        start["sort"] = "" if distance is None else repr(float(distance))
        cells += [start, _cell(distance)]
        cells += [_cell(r.get(c)) for c in extra_starts]
        cells += [
            _cell(outcome, cls=f"outcome-{outcome}"),
            {**_cell(reason.splitlines()[0] if reason else ""), "title": reason},
            _cell(r.get("time_s")),
        ]
        cells += [_cell(len(row.get(n) or [])) for n in nested]
        cells += [_cell(r.get(c)) for c in own]
        records.append({
            "arm": label,
            "outcome": outcome,
            "cells": cells,
            "replay": replay_command(run_ref, trial, label),
            "links": artifact_links(run_path, trial, label),
        })  # fmt: skip
    outcomes = [o for o in ("success", "failed", "invalid", "error") if any(x["outcome"] == o for x in records)]
    return {"columns": columns, "rows": records, "arms": view.labels(), "outcomes": outcomes}


# ---------------------------------------------------------------------------------------------------- traces


def trace_entries(view: RunView, run_path: Path) -> list[dict[str, Any]]:
    """Each traced or filmed trial: its interactive wrench chart (from traces/<stem>.csv) and its video
    (videos/<stem>.mp4), where the run has them."""
    stems = {p.stem for p in (run_path / "traces").glob("trial-*.csv")}
    stems |= {p.stem for p in (run_path / "videos").glob("trial-*.mp4")}
    entries = []
    for stem in sorted(stems, key=_stem_order):
        csv = run_path / "traces" / f"{stem}.csv"
        video = run_path / "videos" / f"{stem}.mp4"
        label, trial, outcome = trace_subject(view, csv)
        row = next((r for r in view.rows if r["trial"] == trial and r["strategy"] == label), None)
        if row is not None:
            reason = str(row.get("reason") or "").splitlines()
            outcome = outcome_of(str(row["status"]), bool(row["success"]))
            outcome += f" at {float(row['time_s']):.2f} s" if row["success"] else f": {reason[0]}" if reason else ""
        title = f"{label}, trial {trial}: {outcome}" if trial is not None else label
        plot = trace_plot(csv, f"plot-{label_slug(stem)}") if csv.is_file() else None
        entries.append({
            "id": f"trace-{label_slug(stem)}",
            "title": title,
            "plot": Markup(plot[0]) if plot else None,
            "note": inline_html(plot[1]) if plot else "",
            "csv": href(f"traces/{stem}.csv") if csv.is_file() else None,
            "video": href(f"videos/{stem}.mp4") if video.is_file() else None,
        })  # fmt: skip
    return entries


def _stem_order(stem: str) -> tuple[int, str]:
    match = re.match(r"^trial-(\d+)-(.*)$", stem)
    return (int(match.group(1)), match.group(2)) if match else (-1, stem)


# ---------------------------------------------------------------------------------------------------- the page


def run_facts(view: RunView) -> list[tuple[str, str]]:
    """What the run is, as the page's header lists it."""
    manifest, campaign = view.manifest, view.campaign
    code = manifest.get("code") or {}
    versions = manifest.get("versions") or {}
    arms = view.labels() or [a.label for a in view.arms]
    file_trials = manifest.get("campaign_file_trials", campaign.get("trials"))
    trials = f"{campaign.get('trials')} per arm" + (
        f" (the campaign file asks for {file_trials})" if file_trials != campaign.get("trials") else ""
    )
    facts = [
        ("campaign", str(campaign.get("name", "?"))),
        ("campaign file", str(manifest.get("campaign_file") or "–")),
        ("what it ran", f"{len(arms)} arms: " + "; ".join(arms)),
        ("trials", f"{trials}; {len(view.rows)} rows recorded, run {manifest.get('status', '?')}"),
        ("seed", str(campaign.get("seed"))),
        ("scenario", str((campaign.get("scenario") or {}).get("name", "–"))),
        (
            "code",
            f"{code.get('version', '?')} ({code.get('commit') or 'no git'}{', dirty' if code.get('dirty') else ''})",
        ),
        ("libraries", ", ".join(f"{k} {versions[k]}" for k in ("mujoco", "numpy", "python") if k in versions) or "–"),
        ("started / finished", f"{manifest.get('started', '–')} / {manifest.get('finished', '–')}"),
    ]
    if view.reference.get("source"):
        facts.insert(3, ("paper", str(view.reference["source"])))
    return facts


def run_page(
    run_dir: RunDirectory,
    *,
    view: RunView,
    blocks: Sequence[Block],
    figures: Sequence[Any],
    run_ref: str | None = None,
) -> str:
    """report.html's text for the run (`run_ref`: how its replay commands name the run directory)."""
    run_path = run_dir.path
    entries = figure_entries(run_path, figures)
    names = {Path(getattr(f, "png", f)).name for f in figures} | {Path(e["src"]).name for e in entries}  # report.md's
    captions = {e["caption"] for e in entries if len(e["caption"]) >= 12}
    plots = {"starts": start_scatter(view), "times": time_strip(view)}
    traces = trace_entries(view, run_path)
    return render_page(
        "run.html.j2",
        title=str(view.campaign.get("name", run_path.name)),
        facts=run_facts(view),
        description=" ".join(str(view.campaign.get("description", "")).split()),
        files=[(name, href(name)) for name in LINKED_FILES if (run_path / name).is_file()],
        verdicts=read_verdicts(run_path),
        segments=page_segments(blocks, names, captions),
        figures=entries,
        plots={k: Markup(v) for k, v in plots.items() if v},
        traces=traces,
        trials=trial_table(view, run_path, run_ref or str(run_path)),
        has_plots=any(plots.values()) or any(t["plot"] for t in traces),
    )


def write_html(run_dir: RunDirectory, *, view: RunView, blocks: Sequence[Block], figures: Sequence[Any]) -> Path:
    """Write report.html into the run directory (atomically) and return its path."""
    return run_dir.write_text(REPORT_HTML, run_page(run_dir, view=view, blocks=blocks, figures=figures))
