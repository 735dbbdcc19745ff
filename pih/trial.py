"""Run one trial: build (or reuse) the scene, start the rig at the sampled error, run the strategy, make the row."""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass
from typing import Any

from pih.seeding import strategy_rng
from pih.sim.rig import InvalidSimulation, Rig, TrialStop
from pih.sim.scenes import BuiltScene, build_scene
from pih.spec import LimitsSpec, ScenarioSpec, StrategySpec, spec_hash
from pih.strategies import STRATEGIES

MM = 1e-3


@dataclass(frozen=True)
class TrialTask:
    """Everything one trial needs, picklable for a worker process."""

    trial: int
    seed: int
    strategy: StrategySpec
    initial_error: dict[str, float]
    scenario: ScenarioSpec
    limits: LimitsSpec
    trace: bool = False
    variant: str | None = None

    @property
    def key(self) -> tuple[int, str]:
        return self.trial, self.strategy.label


_SCENES: dict[str, BuiltScene] = {}


def scene_for(scenario: ScenarioSpec) -> BuiltScene:
    """The compiled scene for `scenario`, built once per process (the model is never modified)."""
    key = spec_hash(scenario)
    if key not in _SCENES:
        _SCENES[key] = build_scene(scenario)
    return _SCENES[key]


def run_trial(task: TrialTask, *, trace: bool | None = None, rig_class: type[Rig] = Rig) -> dict[str, Any]:
    """The trial's row (DESIGN.md section 3); with `trace` (default: the task's), `_trace` holds its time series.

    `rig_class` lets a benchmark substitute an instrumented rig; campaigns always use `Rig`.
    """
    wall_start = time.perf_counter()
    trace = task.trace if trace is None else trace
    row: dict[str, Any] = {
        "trial": task.trial,
        "strategy": task.strategy.label,
        "strategy_name": task.strategy.name,
        **({"variant": task.variant} if task.variant is not None else {}),
        "seed": task.seed,
        "initial_error": task.initial_error,
    }
    rig: Rig | None = None
    status, success, reason, info = "ok", False, "", {}
    try:
        scene = scene_for(task.scenario)
        rng = strategy_rng(task.seed, task.strategy.label)
        rig = rig_class(
            scene,
            rig=task.scenario.rig,
            sensor=task.scenario.sensor,
            limits=task.limits,
            rng=rng,
            trace=trace,
        )
        rig.start(
            x_m=task.initial_error["x_mm"] * MM,
            y_m=task.initial_error["y_mm"] * MM,
            tilt_azimuth_deg=task.initial_error.get("tilt_azimuth_deg", 0.0),
            tilt_deg=task.initial_error.get("tilt_deg", 0.0),
        )
        strategy = STRATEGIES.get(task.strategy.name).from_dict(task.strategy.params)
        outcome = strategy.run(rig, rng)
        reason, info = outcome.reason, outcome.info
        success = rig.is_inserted()
        if outcome.finished and not success:
            reason = "strategy reported the peg inserted, but it is not within the clearance at depth"
    except TrialStop as stop:
        reason = str(stop)
    except InvalidSimulation as exc:
        status, reason = "invalid", str(exc)
    except Exception as exc:  # a bug in a strategy or scene must not end the campaign
        status = "error"
        reason = f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=-3)}"
    row.update(status=status, success=bool(success and status == "ok"), reason=reason)
    row.update(_physics_fields(rig))
    row.update(rig.record if rig is not None else {})  # what the strategy noted so far, even if it was stopped
    row.update(info)
    row["wall_s"] = time.perf_counter() - wall_start
    if trace and rig is not None and rig.trace is not None:
        row["_trace"] = rig.trace
    return row


def _physics_fields(rig: Rig | None) -> dict[str, Any]:
    if rig is None:
        return {"time_s": 0.0, "finite": True, "max_penetration_mm": 0.0}
    x, y = rig.true_offset()
    return {
        "time_s": rig.time,
        "final_offset_mm": (x**2 + y**2) ** 0.5 / MM,
        "final_depth_mm": (rig.facts.surface_z_m - rig.tip_z()) / MM,
        "max_penetration_mm": rig.max_penetration_m / MM,
        "finite": rig.finite,
        "max_force_n": rig.max_force_n,
        "max_moment_nm": rig.max_moment_nm,
    }
