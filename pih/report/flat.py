"""Trial rows as flat tables (DESIGN.md section 3: `trials.csv` is the same rows flattened).

`trials.csv` has one line per row of trials.jsonl and one column per field: a mapping's fields become columns
named with '.' (`initial_error.x_mm`), as `pih.report.view.rows_frame` names them. A list of records (CaR's
`attempts`, one mapping per attempt) cannot be a column: it is left out of that table and written as its own,
`trials-<field>.csv`, one line per record with its row's key in front. What a list becomes:

- a list holding a mapping anywhere in the rows: a nested field (`nested_fields`), its records a table of their
  own (`nested_records`); inside a record, mappings flatten and short lists of scalars expand the same way, and a
  list of records one level further down stays JSON text;
- a list of scalars (numbers, strings, booleans, nulls) no row has more than `MAX_LIST_COLUMNS` of: one column
  per position, `name.0`, `name.1`, ... (`axis_xy_mm.0`, `axis_xy_mm.1`), empty where a row's list is shorter;
- any other list (longer, a list of lists, or empty in every row): one column holding it as compact JSON text.

A missing value, null and a non-finite number are all an empty cell (NaN in the frame): a CSV reader never meets a
`nan` or `inf` token. No column is derived (unlike the report's frame, which adds a top's distance): the tables
hold what the rows hold. Reads rows only: no MuJoCo, no plugin.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from pih.errors import InputError

if TYPE_CHECKING:
    from pih.store import RunDirectory

TRIALS_CSV = "trials.csv"
MAX_LIST_COLUMNS = 16  # a list of scalars up to this long becomes one column per position; a longer one, JSON text
KEY_COLUMNS = ("trial", "strategy", "variant")
RECORD_COLUMN = "record"  # a record's position in its row's list, 0-based
EMPTY_COLUMNS = ("trial", "strategy", "seed", "status", "success", "time_s", "reason", "wall_s")

Row = dict[str, Any]


def nested_csv_name(field: str) -> str:
    """The file a nested field's records are written to: `trials-attempts.csv`."""
    return f"trials-{field}.csv"


def nested_fields(rows: list[Row]) -> list[str]:
    """The fields that are lists of records (a list holding a mapping, in any row), '.'-named where they sit inside
    a mapping, in the order the rows first name them."""
    found: dict[str, None] = {}
    for row in rows:
        _find_records(row, "", found)
    return list(found)


def flat_trials(rows: list[Row]) -> pd.DataFrame:
    """One line per row, sorted by trial then strategy; one column per field (see the module's docstring), the key
    columns (trial, strategy, and variant where a row has one) first, the others in the order the rows name them.
    The nested fields (`nested_fields`) are left out."""
    if not rows:
        return pd.DataFrame(columns=list(EMPTY_COLUMNS))
    skip = set(nested_fields(rows))
    widths = _list_widths(rows, skip)  # once: it reads every row
    return _frame([_flatten(row, skip, widths) for row in _sorted(rows)])


def nested_records(rows: list[Row], field: str) -> pd.DataFrame:
    """The records of the nested field `field` (`attempts`), one line each in row order (trial, then strategy),
    then list order: the row's key columns (trial, strategy, variant where present) and `record` (its position in
    the list, from 0) in front, then the record's own fields flattened (a record field that has one of those names
    is named `<field>.<name>` instead). A row without the field, or with an empty list, adds no line. An InputError
    names the nested fields when `field` is not one of them."""
    known = nested_fields(rows)
    keys = [k for k in KEY_COLUMNS if k in ("trial", "strategy") or any(k in row for row in rows)]
    if field not in known:
        if not rows or any(_get(row, field) == [] for row in rows):  # no rows, or no record yet
            return pd.DataFrame(columns=[*keys, RECORD_COLUMN])
        choices = ", ".join(known) or "none"
        raise InputError(f"nested field {field!r}: not a list of records in these rows; their nested fields: {choices}")
    reserved = {*keys, RECORD_COLUMN}
    records: list[Row] = []
    for row in _sorted(rows):
        items = _get(row, field)
        for position, item in enumerate(items if isinstance(items, list) else []):
            record = item if isinstance(item, dict) else {"value": item}
            renamed = {(f"{field}.{k}" if k in reserved else k): v for k, v in record.items()}
            records.append({**{k: row.get(k) for k in keys}, RECORD_COLUMN: position, **renamed})
    if not records:
        return pd.DataFrame(columns=[*keys, RECORD_COLUMN])
    widths = _list_widths(records, set())
    return _frame([_flatten(r, set(), widths) for r in records], keys=(*keys, RECORD_COLUMN))


def write_trials_csv(run_dir: RunDirectory, rows: list[Row]) -> Path:
    """Write `trials.csv` (`flat_trials`) and, for each nested field, `trials-<field>.csv` (`nested_records`) into
    the run directory, each atomically; returns the path of trials.csv."""
    path = run_dir.write_text(TRIALS_CSV, _csv(flat_trials(rows)))
    for field in nested_fields(rows):
        run_dir.write_text(nested_csv_name(field), _csv(nested_records(rows, field)))
    return path


# ---------------------------------------------------------------------------------------------------- internals


def _csv(frame: pd.DataFrame) -> str:
    return frame.to_csv(index=False, na_rep="", lineterminator="\n")


def _sorted(rows: list[Row]) -> list[Row]:
    """Trial, then strategy label; rows that tie keep their order (a sweep's variants carry them in the label)."""
    return sorted(rows, key=lambda r: (_sort_number(r.get("trial")), str(r.get("strategy", ""))))


def _sort_number(value: Any) -> float:
    return float(value) if isinstance(value, int | float) and not isinstance(value, bool) else math.inf


def _get(row: Row, field: str) -> Any:
    """The value at a '.'-named field (`a.b`: row['a']['b']); a top-level name with a '.' in it is tried first."""
    if field in row:
        return row[field]
    value: Any = row
    for part in field.split("."):
        if not isinstance(value, dict) or part not in value:
            return None
        value = value[part]
    return value


def _find_records(value: dict[str, Any], prefix: str, found: dict[str, None]) -> None:
    for key, item in value.items():
        name = f"{prefix}{key}"
        if isinstance(item, dict):
            _find_records(item, f"{name}.", found)
        elif isinstance(item, list) and any(isinstance(x, dict) for x in item):
            found.setdefault(name)


def _scalar(value: Any) -> bool:
    return value is None or isinstance(value, bool | int | float | str)


def _leaves(value: dict[str, Any], skip: set[str], prefix: str = "") -> Iterator[tuple[str, Any]]:
    """(dotted name, value) of every field below the mappings of `value`, the nested fields (`skip`) left out."""
    for key, item in value.items():
        name = f"{prefix}{key}"
        if name in skip:
            continue
        if isinstance(item, dict):
            yield from _leaves(item, skip, f"{name}.")
        else:
            yield name, item


def _list_widths(rows: Iterable[Row], skip: set[str]) -> dict[str, int]:
    """Per list field (not a nested one): the longest list any row holds there, or -1 where the field becomes JSON
    text (longer than MAX_LIST_COLUMNS, not all scalars, or empty in every row)."""
    widths: dict[str, int] = {}
    for row in rows:
        for name, item in _leaves(row, skip):
            if isinstance(item, list):
                width = len(item) if all(_scalar(x) for x in item) and len(item) <= MAX_LIST_COLUMNS else -1
                widths[name] = -1 if widths.get(name, 0) == -1 or width == -1 else max(widths.get(name, 0), width)
    return {name: (-1 if width == 0 else width) for name, width in widths.items()}


def _flatten(row: Row, skip: set[str], widths: dict[str, int]) -> Row:
    """One row as {column: value}: mappings by '.', lists as `widths` says, a non-finite number as None."""
    flat: Row = {}
    for name, item in _leaves(row, skip):
        if not isinstance(item, list):
            flat[name] = _finite(item)
        elif (width := widths.get(name, -1)) == -1:
            flat[name] = json.dumps(_finite(item), separators=(",", ":"), allow_nan=False)
        else:
            for i in range(width):
                flat[f"{name}.{i}"] = _finite(item[i]) if i < len(item) else None
    return flat


def _finite(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, list):
        return [_finite(v) for v in value]
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    return value


def _frame(records: list[Row], *, keys: tuple[str, ...] | None = None) -> pd.DataFrame:
    """The records as a frame with one dtype per column from the values it holds: booleans (with gaps: pandas'
    nullable boolean), integers (with gaps: nullable Int64, so a seed keeps every digit), numbers (float, NaN for
    a gap), anything else as Python objects."""
    columns: dict[str, None] = {}
    for record in records:
        columns.update(dict.fromkeys(record))
    front = [k for k in (keys or KEY_COLUMNS) if k in columns]
    order = front + [c for c in columns if c not in front]
    return pd.DataFrame({name: _column([r.get(name) for r in records]) for name in order})


def _column(values: list[Any]) -> pd.Series:
    present = [v for v in values if v is not None]
    gaps = len(present) < len(values)
    if present and all(isinstance(v, bool) for v in present):
        return pd.Series(values, dtype="boolean" if gaps else bool)
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        if all(-(2**63) <= v < 2**63 for v in present):
            return pd.Series(values, dtype="Int64" if gaps else "int64")
        return pd.Series(values, dtype=object)
    if present and all(isinstance(v, int | float) and not isinstance(v, bool) for v in present):
        return pd.Series([math.nan if v is None else float(v) for v in values], dtype=float)
    return pd.Series(values, dtype=object)
