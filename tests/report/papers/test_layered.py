"""Paper 002's tables and figures from hand-made rows: the numbers can be checked by eye."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import pih.report.build as build
from pih.report.papers.layered import LayeredSection, success_radius_mm
from pih.report.papers.layered_tables import (
    failure_counts,
    failure_kind,
    paired_power,
    power_change,
    rate_cell,
    split_summary,
)
from pih.report.view import RunView
from pih.store import RunDirectory, trace_name

FACTS = {"radial_clearance_m": 2.5e-5, "polygon_error_m": 5e-6}  # success radius 0.030 mm
RMS = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]


def campaign(name: str, labels: list[str], reference: dict) -> dict:
    return {"name": name, "seed": 3, "trials": 5, "scenario": {"name": "dual_arm"},
            "strategies": [{"name": "layered_search", "label": x} for x in labels],
            "reference": {"source": "Lee et al. (paper 002)", **reference}}  # fmt: skip


def manifest(name: str, labels: list[str], reference: dict) -> dict:
    arms = [{"label": x, "strategy": "layered_search", "facts": FACTS} for x in labels]
    return {"campaign": campaign(name, labels, reference), "arms": arms, "status": "complete"}


def row(trial: int, label: str, *, success: bool = True, time_s: float = 10.0, status: str = "ok", **fields) -> dict:
    base = {"trial": trial, "strategy": label, "strategy_name": "layered_search", "seed": 100 + trial,
            "status": status, "success": success, "time_s": time_s, "reason": fields.pop("reason", ""),
            "initial_error": {"x_mm": 1.0, "y_mm": 0.0, "distance_mm": 1.0, "azimuth_deg": 0.0},
            "final_offset_mm": 0.01, "rms_torque_task_nm": RMS, "rms_torque_assist_nm": RMS,
            "rms_velocity_task_rad_s": RMS, "rms_velocity_assist_rad_s": RMS, "wall_s": 0.5}  # fmt: skip
    return base | fields


def p_row(trial: int, label: str, task: float, assist: float, **kwargs) -> dict:
    power = {"joint_power_task_w": task, "joint_power_assist_w": assist, "joint_power_total_w": task + assist}
    motion = {"p_motion": label, "d_mode": "none"}
    split = {"split_pitch_task_mm": 0.5 + 0.01 * trial, "split_pitch_assist_mm": 0.5 - 0.01 * trial,
             "split_speed_task_mm_s": 5.0, "split_speed_assist_mm_s": 5.0, "split_delta_theta_rad": math.pi,
             "effective_mass_task_kg": 2.0, "effective_mass_assist_kg": 3.0} if label == "bi" else {}  # fmt: skip
    return row(trial, label, **power, **motion, **split, **kwargs)


P_REFERENCE = {
    "strategies": {
        "uni": {"success_rate": 1.0, "mean_time_s": 10.97,
                "values": {"joint_power_task_w": 1.13, "joint_power_assist_w": 0.12, "joint_power_total_w": 1.25}},
        "bi": {"success_rate": 1.0, "mean_time_s": 11.64,
               "values": {"joint_power_task_w": 0.48, "joint_power_assist_w": 0.31, "joint_power_total_w": 0.79}},
    },
    "table": {"relative change in total joint power": {"values": {"relative_change": -0.368}}},
}  # fmt: skip
UNI_TOTAL = [1.0, 1.2, 1.4, 1.1, 1.3]  # mean 1.2
BI_TOTAL = [0.6, 0.8, 0.7, 0.9, 0.5]  # mean 0.7
P_ROWS = (
    [p_row(i, "uni", t - 0.1, 0.1, time_s=10.0 + i) for i, t in enumerate(UNI_TOTAL)]
    + [
        p_row(i, "bi", t - 0.3, 0.3, time_s=12.0, success=i != 4, reason="time budget" if i == 4 else "")
        for i, t in enumerate(BI_TOTAL)
    ]
    + [row(5, "bi", success=False, status="error", reason="Traceback: boom")]
)  # an error row lacks every field

D_ROWS = [
    row(0, "sync", d_mode="sync", p_motion="none", detected_at_s=2.0, detected_offset_mm=0.01, time_s=4.0),
    row(1, "sync", success=False, d_mode="sync", p_motion="none", detected_at_s=3.0, detected_offset_mm=0.5),
    row(2, "sync", success=False, d_mode="sync", p_motion="none", detected_at_s=3.0, detected_offset_mm=0.02),
    row(3, "sync", success=False, d_mode="sync", p_motion="none", detected_at_s=None, detected_offset_mm=None,
        reason="time budget of 60 s spent"),
    row(4, "sync", d_mode="sync", p_motion="none", detected_at_s=2.0, detected_offset_mm=0.0, time_s=6.0),
    row(5, "sync", success=False, status="invalid", reason="penetration"),
] + [row(i, "async", d_mode="async", p_motion="none", detected_at_s=1.0, detected_offset_mm=0.0, time_s=5.0)
     for i in range(5)]  # fmt: skip
D_REFERENCE = {"strategies": {"sync": {"success_rate": 0.92}, "async": {"success_rate": 1.0}}}


def p_view() -> RunView:
    return RunView(manifest("layered_p_phase", ["uni", "bi"], P_REFERENCE), P_ROWS)


def d_view() -> RunView:
    return RunView(manifest("layered_d_phase", ["sync", "async"], D_REFERENCE), D_ROWS)


def write_trace(path: Path, start: tuple[float, float]) -> None:
    t = np.linspace(0.0, 4.0, 41)
    path.parent.mkdir(parents=True, exist_ok=True)
    pd.DataFrame({
        "t_s": t, "task_x_m": start[0] + 1e-3 * np.cos(t), "task_y_m": start[1] + 1e-3 * np.sin(t),
        "task_z_m": 0.0, "assist_x_m": -1e-3 * np.cos(t), "assist_y_m": 0.3 - 1e-3 * np.sin(t), "assist_z_m": 0.0,
        "power_task_w": 0.5, "power_assist_w": 0.2, "x_m": 0.0, "y_m": 0.0, "cmd_x_m": 0.0, "cmd_y_m": 0.0,
        "something_new": 1.0,
    }).to_csv(path, index=False)  # fmt: skip


def test_table_i_prints_rate_time_and_power_beside_the_paper() -> None:
    text = "\n".join(LayeredSection().markdown(p_view(), ["uni", "bi"]))
    few = "(n = 5: too few for an interval)"
    assert f"| uni | uni | 5/5 = 100.0 % {few} (paper 100.0 %) | 12.00 (paper 10.97) |" in text
    assert "| 1.10 (paper 1.13) | 0.10 (paper 0.12) | 1.20 (paper 1.25) |" in text
    assert f"| bi | bi | 4/5 = 80.0 % {few}" in text and "| 12.00 (paper 11.64) | – | 0.40 (paper 0.48) |" in text
    assert "0.70 (paper 0.79)" in text  # bi's power is over all 5 ok trials, the failure too
    assert "Left out of every rate and mean (not status ok): bi: 1 error." in text
    assert "Σ_i |τ_i·q̇_i|" in text


def test_rate_cell_counts_status_ok_rows_only() -> None:
    group = pd.DataFrame({"status": ["ok", "ok", "invalid"], "success": [True, False, False]})
    assert rate_cell(group, 0.92) == "1/2 = 50.0 % (n = 2: too few for an interval) (paper 92.0 %)"
    many = pd.DataFrame({"status": ["ok"] * 12, "success": [True] * 9 + [False] * 3})
    assert rate_cell(many, None) == "9/12 = 75.0 % [46.8 %, 91.1 %]"  # Wilson's 95 % interval from 10 trials on


def test_relative_change_is_the_ratio_of_means_with_a_seeded_interval() -> None:
    view = p_view()
    paired = paired_power(view.group("uni"), view.group("bi"))
    assert list(paired.index) == [0, 1, 2, 3, 4]  # the error row of bi (trial 5) is not paired
    change = power_change(paired)
    value, low, high = change["change"]
    assert value == pytest.approx(0.7 / 1.2 - 1)
    assert low < value < high
    assert power_change(paired) == change  # the same seed, the same interval
    assert power_change(paired, seed=1)["change"][1:] != change["change"][1:]
    task, assist = change["task_part"][0], change["assist_part"][0]
    assert task == pytest.approx((0.4 - 1.1) / 1.2) and assist == pytest.approx((0.3 - 0.1) / 1.2)
    assert task + assist == pytest.approx(value)
    assert change["assist_own"][0] == pytest.approx(2.0)
    text = "\n".join(LayeredSection().markdown(view, ["uni", "bi"]))
    assert (
        f"| total joint power, mean bi / mean uni − 1 | {100 * value:+.1f} % (n = 5: too few for an interval)" in text
    )
    assert "| -36.8 % |" in text and "| task arm's part of the change |" in text and "| -52.0 % |" in text
    assert "10,000 resamples" in text and "Over the 5 trials" in text


def test_split_line_gives_mean_and_range_and_labels_the_paper_example() -> None:
    view = p_view()
    assert split_summary(view.group("bi"))["split_pitch_task_mm"] == pytest.approx((0.52, 0.5, 0.54, 5))
    assert split_summary(view.group("uni")) == {}
    text = "\n".join(LayeredSection().markdown(view, ["uni", "bi"]))
    assert "p_p 0.52 mm (0.5–0.54)" in text and "m_h 3 kg (3–3)" in text
    assert "The paper's worked example, for comparison only: p_p 0.521 mm" in text


def test_table_ii_groups_failures() -> None:
    view = d_view()
    assert success_radius_mm(view, "sync") == pytest.approx(0.030)
    counts = failure_counts(view.group("sync"), 0.030)
    assert counts == {"false detection": 1, "jam in insertion": 1, "ring left the peg": 0, "budget": 1,
                      "no detection": 0, "other": 0, "invalid": 1, "error": 0}  # fmt: skip
    pushed_past = {"success": False, "detected_at_s": 3.0, "detected_offset_mm": 0.02, "ring_on_peg": False,
                   "through_ring": False, "reason": ""}  # fmt: skip
    assert failure_kind(pushed_past, 0.030) == "ring left the peg"
    assert failure_kind({**pushed_past, "ring_on_peg": True}, 0.030) == "jam in insertion"
    assert failure_counts(view.group("sync"), None)["other"] == 2  # no radius: a detection cannot be judged
    text = "\n".join(LayeredSection().markdown(view, ["sync", "async"]))
    assert (
        "| sync | sync | 2/5 = 40.0 % (n = 5: too few for an interval)" in text
        and "(paper 92.0 %) | 5.00 | 1 | 1 | 0 | 1 | 0 | 0 | 1 | 0 |" in text
    )
    assert (
        "| async | async | 5/5 = 100.0 % (n = 5: too few for an interval)" in text
        and "(paper 100.0 %) | 5.00 | 0 | 0 | 0 | 0 | 0 | 0 | 0 | 0 |" in text
    )
    assert "### Table I (" not in text and "sync 0.03 mm" in text


def test_full_campaign_arm_is_in_both_tables() -> None:
    rows = [dict(r, strategy="layered", p_motion="bi", d_mode="async") for r in P_ROWS if r["strategy"] == "bi"]
    text = "\n".join(LayeredSection().markdown(RunView(manifest("layered_full", ["layered"], {}), rows), ["layered"]))
    assert "### Table I" in text and "### Table II" in text and "Relative change" not in text


def test_missing_columns_skip_tables_and_figures(tmp_path: Path) -> None:
    rows = [{"trial": 0, "strategy": "old", "status": "error", "success": False, "time_s": 0.0, "reason": "x"}]
    view = RunView(manifest("old", ["old"], {}), rows)
    assert LayeredSection().markdown(view, ["old"]) == []
    assert LayeredSection().figures(view, ["old"], tmp_path) == []
    trace = tmp_path / "traces" / trace_name(0, "old")
    trace.parent.mkdir()
    pd.DataFrame({"t_s": [0.0], "task_x_m": [0.0]}).to_csv(trace, index=False)
    assert LayeredSection().figures(view, ["old"], tmp_path) == []


def test_figures_are_written(tmp_path: Path) -> None:
    view = p_view()
    write_trace(tmp_path / "traces" / trace_name(0, "uni"), (0.4, 0.0))
    write_trace(tmp_path / "traces" / trace_name(2, "bi"), (0.4, 0.1))
    figures = LayeredSection().figures(view, ["uni", "bi"], tmp_path)
    assert [f.name for f in figures] == ["fig6-rms-joints.png", "fig7-paths-uni.png", "fig7-paths-bi.png"]
    assert all(f.png.is_file() and f.png.stat().st_size > 1000 and f.caption for f in figures)
    write_trace(tmp_path / "d" / "traces" / trace_name(0, "sync"), (0.0, 0.0))  # its row has a detection at 2 s
    d_figures = LayeredSection().figures(d_view(), ["sync", "async"], tmp_path / "d")
    assert [f.name for f in d_figures] == ["fig6-rms-joints.png", "fig7-paths-sync.png"]


def test_whole_report_pipeline(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    run_dir = RunDirectory(tmp_path / "run")
    run_dir.path.mkdir()
    run_dir.write_manifest(manifest("layered_p_phase", ["uni", "bi"], P_REFERENCE))
    for r in P_ROWS:
        run_dir.append(r)
    write_trace(run_dir.path / "traces" / trace_name(0, "bi"), (0.4, 0.0))
    monkeypatch.setattr(build, "sections_for", lambda view: [(LayeredSection(), ["uni", "bi"])])
    report = build.build_report(run_dir)
    assert "### Table I (paper 002)" in report.markdown and "### Relative change" in report.markdown
    assert "(fig6-rms-joints.png)" in report.markdown and "RMS joint torque and velocity per joint" in report.markdown
    assert (run_dir.path / "fig7-paths-bi.png").is_file() and (run_dir.path / "report.md").is_file()
