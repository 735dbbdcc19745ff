"""trials.csv and trials-<field>.csv: the rows flattened, one line per row; lists of records as their own tables."""

from __future__ import annotations

import json
import math

import pandas as pd
import pytest

from pih.errors import InputError
from pih.report.flat import MAX_LIST_COLUMNS, flat_trials, nested_fields, nested_records, write_trials_csv
from pih.store import RunDirectory
from tests.conftest import REPO


def row(trial: int, strategy: str, **fields) -> dict:
    error = {"x_mm": 0.1 * trial, "y_mm": -0.2}
    base = dict(trial=trial, strategy=strategy, seed=2**62 + trial, status="ok", success=True, time_s=1.5, reason="",
                initial_error=error, wall_s=0.01)  # fmt: skip
    return {**base, **fields}


LONG = list(range(MAX_LIST_COLUMNS + 1))
A_ATTEMPTS = [{"attempt": 1, "xy": [1.0, 2.0]}, {"attempt": 2, "deep": [{"k": 1}]}]
ROWS = [
    row(1, "b", axis=[1.0, 2.0], attempts=[{"attempt": 1, "xy": [0.5, 0.25], "trial": 99}], note=None),
    row(0, "b", axis=[3.0], attempts=[], long=LONG, grid=[[1, 2]], note="x"),
    row(0, "a", axis=[5.0, 6.0], attempts=A_ATTEMPTS, depth=math.nan, force=math.inf, count=3),
]


def test_one_line_per_row_sorted_by_trial_then_strategy() -> None:
    frame = flat_trials(ROWS)
    assert list(frame[["trial", "strategy"]].itertuples(index=False, name=None)) == [(0, "a"), (0, "b"), (1, "b")]
    assert list(frame.columns[:2]) == ["trial", "strategy"]
    assert frame["initial_error.x_mm"].tolist() == [0.0, 0.0, 0.1]  # mappings flatten with '.'
    assert "attempts" not in frame.columns and not any(c.startswith("attempts.") for c in frame.columns)


def test_lists_of_scalars_become_columns_longer_ones_json_text() -> None:
    frame = flat_trials(ROWS)
    assert frame["axis.0"].tolist() == [5.0, 3.0, 1.0]
    assert frame["axis.1"].tolist()[0] == 6.0 and math.isnan(frame["axis.1"].tolist()[1])  # a shorter list: a gap
    assert "axis" not in frame.columns
    assert json.loads(frame.loc[1, "long"]) == list(range(MAX_LIST_COLUMNS + 1))
    assert json.loads(frame.loc[1, "grid"]) == [[1, 2]]


def test_dtypes_gaps_and_non_finite_numbers() -> None:
    frame = flat_trials(ROWS)
    assert frame["seed"].dtype == "int64" and frame["seed"].tolist()[0] == 2**62  # every digit kept
    assert frame["success"].dtype == bool
    assert str(frame["count"].dtype) == "Int64" and frame["count"].isna().tolist() == [False, True, True]
    assert frame["depth"].isna().all() and frame["force"].isna().all()  # NaN and inf are gaps, never tokens
    assert frame["note"].tolist() == [None, "x", None]


def test_nested_fields_and_records() -> None:
    assert nested_fields(ROWS) == ["attempts"]
    records = nested_records(ROWS, "attempts")
    assert list(records.columns[:3]) == ["trial", "strategy", "record"]
    assert list(records[["trial", "strategy", "record", "attempt"]].itertuples(index=False, name=None)) == [
        (0, "a", 0, 1), (0, "a", 1, 2), (1, "b", 0, 1)]  # fmt: skip
    assert records["xy.1"].tolist()[0] == 2.0 and records["xy.0"].tolist()[2] == 0.5
    assert json.loads(records.loc[1, "deep"]) == [{"k": 1}]  # a list of records inside a record: JSON text
    assert records["attempts.trial"].tolist()[2] == 99  # a record field named like a key column is renamed
    assert records["trial"].tolist() == [0, 0, 1]


def test_variant_is_a_key_column_in_front() -> None:
    rows = [row(0, "s [v2]", variant="v2", attempts=[{"n": 1}]), row(0, "s [v1]", variant="v1", attempts=[{"n": 2}])]
    assert list(flat_trials(rows).columns[:3]) == ["trial", "strategy", "variant"]
    assert flat_trials(rows)["variant"].tolist() == ["v1", "v2"]
    assert list(nested_records(rows, "attempts").columns[:4]) == ["trial", "strategy", "variant", "record"]


def test_unknown_nested_field_names_the_known_ones() -> None:
    with pytest.raises(InputError, match=r"'success'.*nested fields: attempts"):
        nested_records(ROWS, "success")
    with pytest.raises(InputError, match="nested fields: none"):
        nested_records([row(0, "a")], "attempts")
    assert nested_records([row(0, "a", attempts=[])], "attempts").empty  # the field, with no record yet
    assert flat_trials([]).empty and "success" in flat_trials([]).columns


def test_written_csv_reads_back_without_nan_tokens(tmp_path) -> None:
    directory = RunDirectory(tmp_path)
    path = write_trials_csv(directory, ROWS)
    assert path == tmp_path / "trials.csv"
    text = path.read_text()
    assert "nan" not in text.lower() and "inf" not in text.lower() and "<NA>" not in text
    back = pd.read_csv(path)
    assert len(back) == len(ROWS) and back["seed"].tolist()[0] == 2**62
    assert back["axis.1"].isna().tolist() == [False, True, False]
    attempts = pd.read_csv(tmp_path / "trials-attempts.csv")
    assert len(attempts) == sum(len(r["attempts"]) for r in ROWS)
    assert not list(tmp_path.glob("*.tmp"))


def test_car_rows_attempts_frame() -> None:
    rows = [json.loads(line) for line in (REPO / "campaigns/regression/regression_car.reference.jsonl").open()]
    frame = flat_trials(rows)
    assert len(frame) == len(rows) and frame["success"].sum() == sum(r["success"] for r in rows)
    attempts = nested_records(rows, "attempts")
    assert len(attempts) == sum(len(r.get("attempts") or []) for r in rows)
    assert {"axis_xy_mm.0", "axis_xy_mm.1", "contact_type", "released"} <= set(attempts.columns)


@pytest.mark.slow
def test_pih_run_campaign_writes_trials_csv(tmp_path) -> None:
    from typer.testing import CliRunner

    from pih.cli import app

    out = tmp_path / "run"
    command = ["run", "campaign", "quickstart", "--trials", "2", "--out", str(out), "--jobs", "1"]
    result = CliRunner().invoke(app, command)
    assert result.exit_code == 0, result.output
    lines = (out / "trials.jsonl").read_text().splitlines()
    flat = pd.read_csv(out / "trials.csv")
    assert len(flat) == len(lines) == 4
    recorded = {(r["trial"], r["strategy"]): r["success"] for r in map(json.loads, lines)}
    assert dict(zip(zip(flat["trial"], flat["strategy"], strict=True), flat["success"], strict=True)) == recorded
    assert not list(out.glob("trials-*.csv"))  # the spiral's rows hold no list of records
