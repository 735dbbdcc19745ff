"""Paper 001's tables from hand-made rows: the numbers can be checked by eye."""

from __future__ import annotations

import math

import pytest

from pih.report.papers.car import CaRSection
from pih.report.papers.car_tables import estimate_errors_deg, table_ii, with_top_distance
from pih.report.view import RunView, rows_frame

PEG_LENGTH_MM = 50.0
MANIFEST = {
    "campaign": {"reference": {"table": {"within 2 mm": {"success_rate": 1.0, "mean_time_s": 7.89}, "made up": {}}}},
    "arms": [{"label": "CaR", "strategy": "car", "facts": {"peg_length_m": 0.05}}],
}


def row(trial: int, x: float, tilt_deg: float, attempt: int | None, time_s: float) -> dict:
    error = {"x_mm": x, "y_mm": 0.0, "distance_mm": abs(x), "azimuth_deg": 0.0, "tilt_azimuth_deg": 180.0,
             "tilt_deg": tilt_deg}  # fmt: skip
    return {"trial": trial, "strategy": "CaR", "strategy_name": "car", "status": "ok", "success": attempt is not None,
            "success_attempt": attempt, "time_s": time_s, "initial_error": error}  # fmt: skip


ROWS = [
    row(0, 1.0, 0.0, 1, 2.0),  # top 1.0 mm from the axis
    row(1, 3.0, 2.0, 2, 6.0),  # leaning toward the axis: top 3 - 50·sin 2° = 1.255 mm
    row(2, 3.0, 0.0, 3, 10.0),  # top 3.0 mm
    row(3, 3.5, 0.0, None, 9.0),  # top 3.5 mm, failed
    row(4, 5.0, 0.0, None, 9.0),  # top 5.0 mm, failed
]


def test_top_of_peg_includes_the_lean() -> None:
    frame = with_top_distance(rows_frame(ROWS), PEG_LENGTH_MM)
    assert frame.loc[1, "top_distance_mm"] == pytest.approx(3.0 - 50.0 * math.sin(math.radians(2.0)))


def test_table_ii_rows() -> None:
    rows = {r["row"]: r for r in table_ii(with_top_distance(rows_frame(ROWS), PEG_LENGTH_MM))}
    assert (rows["within 2 mm"]["trials"], rows["within 2 mm"]["successes"]) == (2, 2)
    assert rows["within 2 mm"]["mean_time_s"] == pytest.approx(4.0)
    assert (rows["within 4 mm"]["trials"], rows["within 4 mm"]["successes"]) == (4, 3)
    assert rows["all"]["success_rate"] == pytest.approx(3 / 5)
    assert [rows[k]["success_rate"] for k in ("without correction", "after first correction",
                                             "after second correction")] == pytest.approx([0.2, 0.4, 0.6])  # fmt: skip
    assert [rows[f"{w} attempt successes"]["mean_time_s"] for w in ("first", "second", "third")] == [2.0, 6.0, 10.0]


def test_report_section_prints_the_paper_beside_and_keeps_unmatched_reference_rows() -> None:
    text = "\n".join(CaRSection().markdown(RunView(MANIFEST, ROWS), ["CaR"]))
    assert "| within 2 mm | 2 | 100.0 % [" in text and "| 100.0 % | 4.00 | 7.89 |" in text
    assert "| made up (paper only) |" in text


def test_estimate_error_wraps_around_north() -> None:
    rows = [dict(ROWS[0], estimates_deg=[355.0], initial_error={"tilt_azimuth_deg": 5.0}),
            dict(ROWS[0], estimates_deg=[-170.0], initial_error={"tilt_azimuth_deg": 170.0}),
            dict(ROWS[0], initial_error={"tilt_azimuth_deg": 0.0})]  # fmt: skip
    assert estimate_errors_deg(rows_frame(rows)).tolist() == pytest.approx([-10.0, 20.0])
