"""Paper 002's joint power by definition: each definition's paired change beside the paper's, and Fig. 6's
reading from the RMS torque and velocity."""

from __future__ import annotations

import pandas as pd

from pih.report.papers.layered_power import power_definitions_blocks
from pih.report.table import Table
from pih.report.view import rows_frame

REFERENCE = {
    "strategies": {"uni": {"values": {"joint_power_task_w": 1.13, "joint_power_assist_w": 0.12,
                                      "joint_power_total_w": 1.25}},
                   "bi": {"values": {"joint_power_task_w": 0.48, "joint_power_assist_w": 0.31,
                                     "joint_power_total_w": 0.79}}},
    "table": {"relative change in total joint power": {"values": {"relative_change": -0.368}}},
}  # fmt: skip
NAMES = ("abs_sum", "net", "positive", "rms_product")


def row(trial: int, label: str, scale: float, velocity: float) -> dict:
    """A P-phase row whose every definition is `scale` x (task 1, assist 0.5), RMS τ 1 and RMS q̇ `velocity`."""
    definitions = {f"{n}{r}": {"task": scale, "assist": 0.5 * scale, "total": 1.5 * scale}
                   for n in NAMES for r in ("", "_bias_removed")}  # fmt: skip
    return {"trial": trial, "strategy": label, "status": "ok", "success": True, "time_s": 5.0,
            "joint_power_by_definition_w": definitions, "rms_torque_task_nm": [1.0] * 7,
            "rms_torque_assist_nm": [1.0] * 7, "rms_velocity_task_rad_s": [velocity] * 7,
            "rms_velocity_assist_rad_s": [velocity] * 7}  # fmt: skip


def groups(rows: list[dict]) -> tuple[tuple[str, pd.DataFrame], tuple[str, pd.DataFrame]]:
    frame = rows_frame(rows)
    return ("uni", frame[frame["strategy"] == "uni"]), ("bi", frame[frame["strategy"] == "bi"])


def test_every_definition_gets_its_paired_change_beside_the_papers() -> None:
    rows = [row(t, "uni", 1.0 + 0.01 * t, 0.2) for t in range(12)] + [row(t, "bi", 0.5 + 0.005 * t, 0.1)
                                                                      for t in range(12)]  # fmt: skip
    table, _, reading = power_definitions_blocks(*groups(rows), REFERENCE)
    assert isinstance(table, Table) and len(table.rows) == 2 * len(NAMES) + 1
    assert all(r[3].startswith("-50.0 %") for r in table.rows[:-1])  # bi is half of uni, trial by trial
    assert table.rows[-1] == ["the paper's (Table I)", "1.25", "0.79", "-36.8 %", "-57.5 %", "+158.3 %"]
    assert "the task arm's Σ RMS τ +0.0 %" in reading and "Σ RMS q̇ -50.0 %" in reading


def test_rows_from_before_the_definitions_give_no_table() -> None:
    old = [{k: v for k, v in row(t, label, 1.0, 0.2).items() if k != "joint_power_by_definition_w"}
           for t in range(3) for label in ("uni", "bi")]  # fmt: skip
    assert power_definitions_blocks(*groups(old), REFERENCE) == []
