"""`pih report --latex`: every table of report.md as a booktabs LaTeX table, ready to \\input into a paper.

Each table is rendered from the same `Table` value report.md prints (pih.report.table), so the paper's column stays
beside the simulated one and a rate keeps its 95 % interval in brackets ("80.5\\,\\% [73.1\\,\\%, 86.3\\,\\%]").
Text is escaped for pdflatex: LaTeX's specials, and the report's non-ASCII symbols as math (μ → $\\mu$, ± → $\\pm$,
° → $^{\\circ}$) or text (– → --); Markdown's `code` and *emphasis* become \\texttt and \\emph. A table needs only
`\\usepackage{booktabs}`; `tables.tex` beside them is a preview document (`pdflatex tables.tex` in that folder).
Nothing here runs LaTeX.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Sequence
from pathlib import Path

from pih.report.table import Table
from pih.store import RunDirectory

FOLDER = "tables"
PREVIEW = "tables"  # tables/tables.tex: a document that \input's every table
MARK = "% Written by `pih report --latex`"  # first line of each file it writes; a rebuild removes those it left


def _greek(letter: str) -> str:
    """A Greek letter's math command, from its Unicode name: α → \\alpha, Δ → \\Delta (Unicode spells λ "lamda")."""
    name = unicodedata.name(letter).split()[-1].lower().replace("lamda", "lambda")
    return "\\" + (name.capitalize() if letter.isupper() else name)


TEXT = {
    "\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_", "{": r"\{", "}": r"\}",
    "~": r"\textasciitilde{}", "^": r"\textasciicircum{}", "–": "--", "—": "---", "‘": "`", "’": "'", "“": "``",
    "”": "''", "…": r"\ldots{}", "\u00a0": "~", "\u2009": r"\,",
}  # fmt: skip
MATH = {
    "<": "<", ">": ">", "|": "|", "±": r"\pm", "≥": r"\geq", "≤": r"\leq", "≈": r"\approx", "≠": r"\neq",
    "×": r"\times", "·": r"\cdot", "−": "-", "→": r"\rightarrow", "←": r"\leftarrow", "↔": r"\leftrightarrow",
    "∞": r"\infty", "√": r"\surd", "°": r"^{\circ}", "µ": r"\mu", "⁺": "^{+}", "⁻": "^{-}", "ᵀ": "^{T}",
    **{c: f"^{{{d}}}" for c, d in zip("⁰¹²³⁴⁵⁶⁷⁸⁹", "0123456789", strict=True)},
    **{c: f"_{{{d}}}" for c, d in zip("₀₁₂₃₄₅₆₇₈₉", "0123456789", strict=True)},
    **{c: _greek(c) for c in "αβγδεζηθικλμνξπρστυφχψωΓΔΘΛΞΠΣΥΦΨΩ"},
}  # fmt: skip
COMBINING = {"\u0307": r"\dot", "\u0308": r"\ddot", "\u0302": r"\hat", "\u0303": r"\tilde", "\u0304": r"\bar"}
INLINE = re.compile(r"`([^`]+)`|\*([^*\s][^*]*?)\*")  # Markdown's `code` and *emphasis*
NUMERIC = re.compile(r"^([-+−]?\d|–$|-$)")  # a cell that reads as a number (or is missing): right-aligned


def escape(text: str) -> str:
    """Plain text as LaTeX for pdflatex: specials escaped, the report's symbols as math or text commands.

    "μ 0.3" → "$\\mu$ 0.3", "50 %" → "50\\,\\%", "GA-SVM" stays; a character with no mapping passes through
    (pdflatex reads UTF-8 Latin letters such as é with T1 fonts).
    """
    text = text.replace(" %", "\u2009%")
    parts: list[tuple[bool, str]] = []  # (math?, LaTeX); consecutive math pieces share one $...$
    i = 0
    while i < len(text):
        char = text[i]
        after = text[i + 1] if i + 1 < len(text) else ""
        if after in COMBINING:
            base = MATH.get(char, char if char.isalnum() else TEXT.get(char, char))
            parts.append((True, f"{COMBINING[after]}{{{base}}}"))
            i += 2
            continue
        if char in MATH:
            parts.append((True, MATH[char]))
        else:
            parts.append((False, TEXT.get(char, char)))
        i += 1
    out: list[str] = []
    for j, (math, piece) in enumerate(parts):
        opens = math and (j == 0 or not parts[j - 1][0])
        closes = math and (j == len(parts) - 1 or not parts[j + 1][0])
        if math and not opens and piece[0] in "^_" and parts[j - 1][1][0] in "^_":
            piece = "{}" + piece  # a script after a script ("°²"): a double superscript otherwise
        out.append(("$" if opens else "") + piece + ("$" if closes else ""))
    return "".join(out)


def latex_text(text: str) -> str:
    """Markdown-formatted text (a cell, a caption, a note) as LaTeX: `code` → \\texttt, *x* → \\emph, the rest
    escaped (`escape`)."""
    out, last = [], 0
    for match in INLINE.finditer(text):
        out.append(escape(text[last : match.start()]))
        code, emphasis = match.groups()
        out.append(rf"\texttt{{{escape(code)}}}" if code is not None else rf"\emph{{{escape(emphasis)}}}")
        last = match.end()
    return "".join(out) + escape(text[last:])


def slug(name: str) -> str:
    """A table's name as an ASCII file stem and label: "Table II: μ 0.3" → "table-ii-mu-0-3"."""
    words = []
    for char in unicodedata.normalize("NFKD", name):
        if char.isascii():
            words.append(char.lower() if char.isalnum() else "-")
        elif char.isalpha():  # a Greek letter by its name: μ → mu
            words.append("-" + unicodedata.name(char, "x").split()[-1].lower() + "-")
    return re.sub(r"-+", "-", "".join(words)).strip("-") or "table"


def column_spec(table: Table) -> str:
    """l for the first column and for text, r for a column whose every cell reads as a number."""
    spec = []
    for k in range(len(table.header)):
        numeric = k > 0 and table.rows and all(NUMERIC.match(row[k].strip()) for row in table.rows)
        spec.append("r" if numeric else "l")
    return "".join(spec)


def _paragraphs(lines: Sequence[str]) -> list[str]:
    """Markdown lines as LaTeX paragraphs: blank lines part them, and each "- " item is one (with a bullet)."""
    paragraphs: list[tuple[bool, list[str]]] = [(False, [])]
    for line in lines:
        if not line.strip():
            paragraphs.append((False, []))
        elif line.startswith("- "):
            paragraphs += [(True, [line[2:]]), (False, [])]
        else:
            paragraphs[-1][1].append(line)
    return [(r"\textbullet{} " if bullet else "") + latex_text(" ".join(p)) for bullet, p in paragraphs if p]


def _row(cells: Sequence[str]) -> str:
    r"""One tabular row, ended by \\; a row opening with "[" is guarded by {}, or the \\ before it would read the
    bracket as its optional argument."""
    text = " & ".join(latex_text(c) for c in cells)
    return ("{}" if text.startswith("[") else "") + text + r" \\"


def latex_table(table: Table, *, label: str, source: str = "") -> str:
    """The table as a LaTeX table float: caption, booktabs tabular, and its text (intro, notes) below it small."""
    caption = table.caption or table.title or table.name
    body = [" & ".join(latex_text(c) for c in table.header) + r" \\", r"\midrule"]
    body += [_row(row) for row in table.rows]
    text = _paragraphs([*table.intro, "", *table.notes])
    lines = [
        f"{MARK}{f' from {source}' if source else ''}; needs \\usepackage{{booktabs}}",
        r"\begin{table}[htbp]",
        r"  \centering",
        f"  \\caption{{{latex_text(caption)}}}",
        f"  \\label{{tab:{label}}}",
        f"  \\begin{{tabular}}{{{column_spec(table)}}}",
        r"    \toprule",
        *(f"    {line}" for line in body),
        r"    \bottomrule",
        r"  \end{tabular}",
    ]
    if text:
        lines += [r"  \par\smallskip", r"  \begin{minipage}{\linewidth}\footnotesize\raggedright",
                  *(f"    {p}\\par" for p in text), r"  \end{minipage}"]  # fmt: skip
    return "\n".join([*lines, r"\end{table}"]) + "\n"


def preview_document(names: Sequence[str], *, title: str) -> str:
    """A document that \\input's every table: `pdflatex tables.tex` in the tables folder shows them."""
    return "\n".join([
        f"{MARK}: every table of report.md; run `pdflatex {PREVIEW}.tex` in this folder to preview them",
        r"\documentclass{article}", r"\usepackage[T1]{fontenc}", r"\usepackage[utf8]{inputenc}",
        r"\usepackage[landscape,margin=1.5cm]{geometry}", r"\usepackage{booktabs}", r"\begin{document}",
        rf"\section*{{{latex_text(title)}}}", *(rf"\input{{{name}}}" for name in names), r"\end{document}",
    ]) + "\n"  # fmt: skip


def write_latex_tables(run_dir: RunDirectory, tables: Sequence[Table], *, title: str) -> list[Path]:
    """Write `tables/<name>.tex` for each table and `tables/tables.tex` to preview them; files an earlier
    `--latex` wrote that this one does not are removed. Returns the table files, in report order."""
    folder = run_dir.path / FOLDER
    for old in folder.glob("*.tex") if folder.is_dir() else []:
        with old.open(encoding="utf-8", errors="replace") as handle:
            if handle.readline().startswith(MARK):
                old.unlink()
    names: list[str] = []
    written = []
    for table in tables:
        name = base = slug(table.name)
        count = 1
        while name in names or name == PREVIEW:
            count += 1
            name = f"{base}-{count}"
        names.append(name)
        written.append(run_dir.write_text(f"{FOLDER}/{name}.tex", latex_table(table, label=name, source=title)))
    run_dir.write_text(f"{FOLDER}/{PREVIEW}.tex", preview_document(names, title=title))
    return written
