"""One report table as a value: what report.md prints and `pih report --latex` typesets, from the same cells.

A section returns blocks: Markdown lines (str) and `Table`s. report.md renders a table as its heading, the text
before it, the pipe table and the notes after it; `pih.report.latex` renders the same title, header and rows as a
booktabs table, so the two never disagree.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field


@dataclass(frozen=True)
class Table:
    """A titled table: header, rows of cells (already formatted, as report.md shows them), and text around it.

    `name` is the file stem of its LaTeX copy (`tables/<name>.tex`); `level` the Markdown heading level of its
    title (no heading without a title); `intro` the lines between title and table, `notes` those after it;
    `caption` the LaTeX caption where it differs from the title (a table report.md shows without a heading).
    """

    name: str
    header: list[str]
    rows: list[list[str]]
    title: str | None = None
    intro: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    level: int = 3
    caption: str | None = None

    def __post_init__(self) -> None:
        widths = {len(row) for row in self.rows}
        if widths - {len(self.header)}:
            raise ValueError(f"table {self.name!r}: {len(self.header)} columns in the header, rows with {widths}")

    def markdown(self) -> list[str]:
        """The table's lines in report.md."""
        lines = [f"{'#' * self.level} {self.title}", ""] if self.title else []
        lines += [*self.intro, ""] if self.intro else []
        lines += [pipe_row(self.header), "|" + "---|" * len(self.header)]
        lines += [pipe_row(row) for row in self.rows]
        return lines + (["", *self.notes] if self.notes else [])


Block = str | Table
"""What a report section returns, in order: a Markdown line, or a table."""


def pipe_row(cells: Sequence[str]) -> str:
    """One row of a Markdown pipe table."""
    return "| " + " | ".join(cells) + " |"


def markdown_lines(blocks: Sequence[Block]) -> list[str]:
    """Blocks as report.md lines."""
    lines: list[str] = []
    for block in blocks:
        lines += block.markdown() if isinstance(block, Table) else [block]
    return lines


def markdown_text(blocks: Sequence[Block]) -> str:
    """Blocks as a Markdown document's text."""
    return "\n".join(markdown_lines(blocks)) + "\n"


def tables_of(blocks: Sequence[Block]) -> list[Table]:
    """The tables among the blocks, in order."""
    return [block for block in blocks if isinstance(block, Table)]
