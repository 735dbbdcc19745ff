"""A run as the report sees it: its manifest, its rows as a frame, and each arm's facts (from the manifest).

The manifest records, per arm, the strategy, whether it inserts a peg, and the scene's facts (clearance, peg
length, hole radius), so nothing here needs MuJoCo or a plugin.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

MM = 1e-3


@dataclass(frozen=True)
class ArmInfo:
    """One labelled column of the run, as its manifest describes it."""

    label: str
    strategy: str
    variant: str | None = None
    inserts: bool = True
    facts: dict[str, float] = field(default_factory=dict)
    params: dict[str, Any] = field(default_factory=dict)  # the strategy's, the variant's merged in
    robot_params: dict[str, Any] = field(default_factory=dict)  # in full, defaults included
    sensor_params: dict[str, dict[str, Any]] = field(default_factory=dict)  # per sensor name, in full
    criterion: dict[str, str] | None = None  # the paper's own success rule (name, field, source), where it has one

    @property
    def base_label(self) -> str:
        """The strategy's label without the variant's suffix (`Archimedes spiral [p·v 0.04]` → `Archimedes spiral`)."""
        suffix = f" [{self.variant}]"
        return self.label.removesuffix(suffix) if self.variant else self.label

    def fact_mm(self, name: str) -> float | None:
        """A scene fact in millimetres (`radial_clearance` → facts['radial_clearance_m'] / 1e-3), if recorded."""
        value = self.facts.get(f"{name}_m")
        return None if value is None else value / MM


def arms_of(manifest: dict[str, Any]) -> list[ArmInfo]:
    """The run's arms in campaign order; a manifest from before arms were recorded gives labels only."""
    if manifest.get("arms"):
        return [
            ArmInfo(
                a["label"],
                a["strategy"],
                a.get("variant"),
                bool(a.get("inserts", True)),
                a.get("facts") or {},
                a.get("params") or {},
                a.get("robot_params") or {},
                a.get("sensor_params") or {},
                a.get("criterion"),
            )
            for a in manifest["arms"]
        ]
    campaign = manifest["campaign"]
    variants = campaign.get("variants") or [None]
    return [
        ArmInfo(f"{s['label']} [{v['name']}]" if v else s["label"], s["name"], v["name"] if v else None)
        for v in variants
        for s in campaign["strategies"]
    ]


def rows_frame(rows: list[dict[str, Any]]) -> pd.DataFrame:
    """Trial rows as a frame sorted by trial then strategy (nested fields flattened with '.'); where the error was
    drawn at the peg's top, its distance from the hole axis beside (`initial_error.top_distance_mm`)."""
    frame = pd.json_normalize(rows) if rows else pd.DataFrame(columns=["trial", "strategy", "status", "success"])
    if {"initial_error.top_x_mm", "initial_error.top_y_mm"} <= set(frame.columns):
        top = frame[["initial_error.top_x_mm", "initial_error.top_y_mm"]].astype(float)
        frame["initial_error.top_distance_mm"] = np.hypot(top.iloc[:, 0], top.iloc[:, 1])
    return frame.sort_values(["trial", "strategy"], kind="stable").reset_index(drop=True)


@dataclass
class RunView:
    """What every table and figure of a report reads."""

    manifest: dict[str, Any]
    rows: list[dict[str, Any]]
    frame: pd.DataFrame = field(init=False)
    arms: list[ArmInfo] = field(init=False)

    def __post_init__(self) -> None:
        self.frame = rows_frame(self.rows)
        self.arms = arms_of(self.manifest)

    @property
    def campaign(self) -> dict[str, Any]:
        return self.manifest["campaign"]

    @property
    def reference(self) -> dict[str, Any]:
        return self.campaign.get("reference") or {}

    def labels(self) -> list[str]:
        """Labels of the arms that have rows, in campaign order, then any others the rows name."""
        present = set(self.frame["strategy"]) if len(self.frame) else set()
        order = [a.label for a in self.arms]
        return [x for x in order if x in present] + sorted(present - set(order))

    def arm(self, label: str) -> ArmInfo:
        for arm in self.arms:
            if arm.label == label:
                return arm
        name = self.frame.loc[self.frame["strategy"] == label, "strategy_name"]
        return ArmInfo(label, str(name.iloc[0]) if len(name) else "")

    def group(self, label: str) -> pd.DataFrame:
        return self.frame[self.frame["strategy"] == label]
