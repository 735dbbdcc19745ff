"""Paper 001's tables from hand-made rows: the numbers can be checked by eye."""

from __future__ import annotations

import math

import pytest

from pih.report.papers.car import CaRSection
from pih.report.papers.car_diagnosis import attempts_frame, diagnosis_markdown
from pih.report.papers.car_tables import estimate_errors_deg, table_i_markdown, table_ii, with_top_distance
from pih.report.view import RunView, rows_frame

PEG_LENGTH_MM = 50.0
MANIFEST = {
    "campaign": {"reference": {"table": {"within 2 mm": {"success_rate": 1.0, "mean_time_s": 7.89}, "made up": {}}}},
    "arms": [{"label": "CaR", "strategy": "car", "facts": {"peg_length_m": 0.05}}],
}


def row(trial: int, x: float, tilt_deg: float, attempt: int | None, time_s: float, inserted: bool = True,
        status: str = "ok") -> dict:  # fmt: skip
    error = {"x_mm": x, "y_mm": 0.0, "distance_mm": abs(x), "azimuth_deg": 0.0, "tilt_azimuth_deg": 180.0,
             "tilt_deg": tilt_deg}  # fmt: skip
    return {"trial": trial, "strategy": "CaR", "strategy_name": "car", "status": status,
            "success": attempt is not None and inserted, "released_attempt": attempt, "time_s": time_s,
            "initial_error": error}  # fmt: skip


ROWS = [
    row(0, 1.0, 0.0, 1, 2.0),  # top 1.0 mm from the axis
    row(1, 3.0, 2.0, 2, 6.0),  # leaning toward the axis: top 3 - 50·sin 2° = 1.255 mm
    row(2, 3.0, 0.0, 3, 10.0, inserted=False),  # top 3.0 mm: released at the third attempt, not inserted
    row(3, 3.5, 0.0, None, 9.0),  # top 3.5 mm, failed
    row(4, 5.0, 0.0, None, 9.0),  # top 5.0 mm, failed
    row(5, 0.0, 0.0, 1, 1.0, status="invalid"),  # left out of every rate
]


def test_top_of_peg_includes_the_lean() -> None:
    frame = with_top_distance(rows_frame(ROWS), PEG_LENGTH_MM)
    assert frame.loc[1, "top_distance_mm"] == pytest.approx(3.0 - 50.0 * math.sin(math.radians(2.0)))


def test_table_ii_rows_count_the_papers_criterion_with_the_ground_truth_beside() -> None:
    ok = [r for r in ROWS if r["status"] == "ok"]
    rows = {r["row"]: r for r in table_ii(with_top_distance(rows_frame(ok), PEG_LENGTH_MM))}
    assert (rows["within 2 mm"]["trials"], rows["within 2 mm"]["successes"]) == (2, 2)
    assert rows["within 2 mm"]["mean_time_s"] == pytest.approx(4.0)
    assert (rows["within 4 mm"]["trials"], rows["within 4 mm"]["successes"]) == (4, 3)
    assert rows["all"]["success_rate"] == pytest.approx(3 / 5)
    assert rows["all"]["inserted_rate"] == pytest.approx(2 / 5) and rows["all"]["false_releases"] == 1
    assert [rows[k]["success_rate"] for k in ("without correction", "after first correction",
                                             "after second correction")] == pytest.approx([0.2, 0.4, 0.6])  # fmt: skip
    assert [rows[f"{w} attempt successes"]["mean_time_s"] for w in ("first", "second", "third")] == [2.0, 6.0, 10.0]
    assert rows["third attempt successes"]["false_releases"] == 1


def test_report_section_prints_the_paper_beside_and_keeps_unmatched_reference_rows() -> None:
    text = "\n".join(CaRSection().markdown(RunView(MANIFEST, ROWS), ["CaR"]))
    few = "(n = 2: too few for an interval)"  # two trials: the rate, and no interval
    assert f"| within 2 mm | 2 | 100.0 % {few} |" in text and f"| 100.0 % | 100.0 % {few} |" in text
    assert "| 4.00 | 7.89 |" in text
    assert "| made up (paper only) |" in text
    assert "1 invalid or error trial(s) are left out of every rate." in text


def test_estimate_error_wraps_around_north() -> None:
    rows = [dict(ROWS[0], estimate_deg=355.0, initial_error={"tilt_azimuth_deg": 5.0}),
            dict(ROWS[0], estimate_deg=-170.0, initial_error={"tilt_azimuth_deg": 170.0}),
            dict(ROWS[0], estimate_deg=None, initial_error={"tilt_azimuth_deg": 0.0})]  # fmt: skip
    assert estimate_errors_deg(rows_frame(rows)).tolist() == pytest.approx([-10.0, 20.0])


def test_table_i_puts_the_papers_figure_on_the_ii_c_row_only() -> None:
    rows = [dict(ROWS[0], estimate_deg=10.0, estimate_ccw_deg=20.0, initial_error={"tilt_azimuth_deg": 0.0})]
    lines = table_i_markdown([("16 mm", rows_frame(rows))], {"16 mm": {"mean_abs_error_deg": 11.1}})
    ii_c, simplified = (line for line in lines if line.startswith("| 16 mm"))
    assert "| 10.00 |" in ii_c and ii_c.endswith("| 11.10 | – |")
    assert "| 20.00 |" in simplified and simplified.endswith("| – | – |")


def attempt(number: int, rim: str, released: str | None = None, confirmed: bool = False) -> dict:
    return {"attempt": number, "direct": False, "rim_landed": rim, "contact_type": "single point",
            "pivot_within_clearance": rim == "hole", "released": released, "confirmed": confirmed}  # fmt: skip


def test_diagnosis_counts_attempts_by_contact_state_and_where_corrections_moved_the_rim() -> None:
    rows = [dict(ROWS[0], trial=0, success=True, attempts=[attempt(1, "plate"), attempt(2, "hole", "cw", True)]),
            dict(ROWS[0], trial=1, success=False, attempts=[attempt(1, "hole", "ccw", True)]),
            dict(ROWS[0], trial=2, success=False, attempts=[attempt(1, "plate"), attempt(2, "plate")])]  # fmt: skip
    frame = attempts_frame(rows_frame(rows))
    assert len(frame) == 5 and frame["inserted"].sum() == 1 and frame["confirmed"].sum() == 2
    text = "\n".join(diagnosis_markdown("CaR", rows_frame(rows)))
    assert "| lowest rim point over the: hole | 2 | 2 | 2 | 1 | 50.0 % |" in text
    assert "| lowest rim point over the: plate | 3 | 0 | 0 | 0 | 0.0 % |" in text
    assert "| plate → hole | 1 | 1 | 1 | 1 | 100.0 % |" in text and "| plate → plate | 1 | 0 | 0 | 0 | 0.0 % |" in text


def test_an_arms_own_reported_rate_goes_on_the_all_row_when_the_table_has_none() -> None:
    manifest = {"campaign": {"reference": {"strategies": {"CaR": {"success_rate": 0.82}}}},
                "arms": MANIFEST["arms"]}  # fmt: skip
    text = "\n".join(CaRSection().markdown(RunView(manifest, ROWS), ["CaR"]))
    assert "| all | 5 | 60.0 % (n = 5: too few for an interval) |" in text and "| 82.0 % |" in text


def test_rows_without_a_release_record_ask_for_a_rerun_instead_of_a_table_of_zeros() -> None:
    old = [{k: v for k, v in r.items() if k != "released_attempt"} for r in ROWS]
    text = "\n".join(CaRSection().markdown(RunView(MANIFEST, old), ["CaR"]))
    assert "run the campaign again" in text and "| within 2 mm |" not in text
