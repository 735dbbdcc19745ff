"""The trial row contract (DESIGN.md section 3): which fields pih itself writes, and how rows compare.

Ground-truth and contract fields are written by the trial machinery after the strategy is done; a strategy
adds fields of its own beside them, and one that names a reserved field gets an `error` row instead.
"""

from __future__ import annotations

import json
from typing import Any

Row = dict[str, Any]

RESERVED_FIELDS = frozenset(
    {"trial", "strategy", "strategy_name", "variant", "seed", "status", "success", "reason", "time_s",
     "initial_error", "finite", "wall_s"}
)  # fmt: skip
RESERVED_PREFIXES = ("final_", "max_", "strategy")
RESERVED_SUFFIXES = ("_corner_error_mm",)  # a detected corner against the true one: ground truth


def is_reserved(field: str) -> bool:
    """Whether `field` is one only the trial machinery writes (`success`, `final_offset_mm`, `max_force_n`,
    `q_corner_error_mm`, ...)."""
    return field in RESERVED_FIELDS or field.startswith(RESERVED_PREFIXES) or field.endswith(RESERVED_SUFFIXES)


def json_value(value: Any) -> Any:
    """`value` as JSON holds it: numpy scalars and arrays (what a strategy's arithmetic leaves) become Python
    numbers, booleans and lists; anything JSON cannot hold raises TypeError."""
    import numpy as np

    def convert(item: Any) -> Any:
        if isinstance(item, np.generic | np.ndarray):
            return item.tolist()
        raise TypeError(f"{type(item).__name__} is not a JSON value")

    return json.loads(json.dumps(value, default=convert, allow_nan=True))


def row_key(row: Row) -> tuple[int, str]:
    """What identifies a row in its run: the trial index and the strategy label."""
    return int(row["trial"]), str(row["strategy"])


def differing_fields(a: Row, b: Row) -> list[str]:
    """Fields in which two rows of the same trial differ (wall time excluded): [] when identical."""
    keys = (a.keys() | b.keys()) - {"wall_s"}
    return sorted(k for k in keys if json.dumps(a.get(k), sort_keys=True) != json.dumps(b.get(k), sort_keys=True))
