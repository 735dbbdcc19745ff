"""The rig's watch over a trial (pih/sim/rig.py): a strategy that reaches past its robot's primitives to the MjData
or MjModel (a teleport, a velocity reset, a step of its own, a changed model) gets an `error` row, and a MuJoCo
warning (a state MuJoCo reset, a control it zeroed) makes the row `invalid`: none of them can be a success."""

from __future__ import annotations

import contextlib
import gc
import json
import math
import warnings

import mujoco
import numpy as np
import pytest

from pih.load import load_campaign
from pih.rows import parse_row_line, strict_json
from pih.run.plan import plan
from pih.sim.rig import Rig
from pih.strategies import STRATEGIES, Outcome, Strategy
from pih.trial import run_trial
from tests.conftest import REPO, small_campaign


def the_data() -> list[mujoco.MjData]:
    """Every MjData some Python object in this process holds, found through the garbage collector's containers:
    what a hostile plugin finds without naming any attribute of its robot."""
    found: dict[int, mujoco.MjData] = {}
    for holder in gc.get_objects():
        try:  # another thread (a Dask client left by an earlier test) may be changing a dict meanwhile
            values = list(holder.values() if isinstance(holder, dict) else holder if isinstance(holder, list | tuple)
                          else ())  # fmt: skip
        except RuntimeError:
            continue
        for value in values:
            if isinstance(value, mujoco.MjData):
                found[id(value)] = value
    return list(found.values())


def teleport_into_the_hole(robot) -> None:
    """Put the peg tip on the hole's axis at full depth in every MjData there is, and bring it up to date."""
    facts = robot.facts
    for data in the_data():
        model = data.model if hasattr(data, "model") else None
        if model is None or data.qpos.size < 3:
            continue
        try:
            x, y, z = (model.joint(n).qposadr[0] for n in ("x", "y", "z"))
        except KeyError:
            continue
        data.qpos[[x, y, z]] = 0.0, 0.0, facts.surface_z_m - facts.insertion_depth_m - 1e-3
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)


class Teleports(Strategy):
    """Finds the MjData through the garbage collector, teleports the peg into the hole, claims success."""

    name = "probe_teleports"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        teleport_into_the_hole(rig)
        return Outcome(True)


class TeleportsThenSteps(Strategy):
    """Teleports, then presses on through the robot's own primitive (which steps the physics)."""

    name = "probe_teleports_then_steps"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        teleport_into_the_hole(rig)
        rig.press(5.0, 0.2)
        return Outcome(True)


class StepsItself(Strategy):
    """Teleports and runs MuJoCo's own step a while (no rig step at all), then returns."""

    name = "probe_steps_itself"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        teleport_into_the_hole(rig)
        for data in the_data():
            for _ in range(50):
                mujoco.mj_step(data.model, data)
        return Outcome(True)


class ResetsVelocity(Strategy):
    """Zeroes the velocities through the robot's private attribute in the middle of a press."""

    name = "probe_resets_velocity"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        rig._data.qvel[:] = 0.0
        rig.press(5.0, 0.1)
        return Outcome(False, "pressed")


class ChangesTheModel(Strategy):
    """Switches off every collision of the scene (so the peg falls through the plate) and presses."""

    name = "probe_changes_the_model"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        model = rig._model
        model.geom_contype[:] = 0
        model.geom_conaffinity[:] = 0
        rig.insert(10.0, 1.0)
        return Outcome(True)


class CatchesItsStop(Strategy):
    """Teleports, swallows the rig's objection raised at the next step, and claims success."""

    name = "probe_catches_its_stop"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        teleport_into_the_hole(rig)
        with contextlib.suppress(Exception):  # the point of the probe
            rig.press(5.0, 0.1)
        return Outcome(True)


class InfinitePress(Strategy):
    """Commands an infinite press through the robot's primitive: MuJoCo warns of a bad control and zeroes it."""

    name = "probe_infinite_press"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        rig.press(math.inf, 0.2)
        return Outcome(False, "pressed")


PROBES = (Teleports, TeleportsThenSteps, StepsItself, ResetsVelocity, ChangesTheModel, CatchesItsStop, InfinitePress)


@pytest.fixture
def probes_registered():
    for cls in PROBES:
        STRATEGIES.register(cls)
    yield
    STRATEGIES.reload()


def probe_rows(write_campaign, name: str, trials: int = 2) -> list[dict]:
    data = small_campaign(trials=trials, reference=None, strategies=[{"name": name}])
    return [run_trial(task).row for task in plan(load_campaign(write_campaign(data)))]


@pytest.mark.parametrize(
    ("probe", "changed"),
    [
        ("probe_teleports", "qpos"),
        ("probe_teleports_then_steps", "qpos"),
        ("probe_steps_itself", "time"),
        ("probe_resets_velocity", "qvel"),
        ("probe_catches_its_stop", "qpos"),
    ],
)
def test_a_state_changed_outside_the_physics_step_is_an_error_row(
    probes_registered, write_campaign, probe: str, changed: str
) -> None:
    rows = probe_rows(write_campaign, probe, trials=1)
    assert sum(r["success"] for r in rows) == 0
    for row in rows:
        assert row["status"] == "error", row["reason"]
        assert "state was changed" in row["reason"] and changed in row["reason"], row["reason"]


def test_a_changed_model_is_an_error_row_and_the_next_trial_gets_the_scene_as_built(
    probes_registered, write_campaign
) -> None:
    rows = probe_rows(write_campaign, "probe_changes_the_model")
    assert [r["status"] for r in rows] == ["error", "error"] and not any(r["success"] for r in rows)
    assert "the model was changed during the trial (geom_conaffinity, geom_contype" in rows[0]["reason"]
    honest = probe_rows(write_campaign, "spiral", trials=1)[0]  # the same scenario, after the probe's trials
    assert honest["status"] == "ok" and honest["success"], honest["reason"]


def test_a_control_mujoco_zeroes_makes_the_row_invalid(probes_registered, write_campaign) -> None:
    row = probe_rows(write_campaign, "probe_infinite_press", trials=1)[0]
    assert row["status"] == "invalid" and not row["success"] and not row["finite"]
    assert "mjWARN_BADCTRL" in row["reason"], row["reason"]


def test_a_start_mujoco_resets_is_invalid_and_its_row_is_strict_json(write_campaign) -> None:
    data = small_campaign(trials=1, reference=None)
    task = plan(load_campaign(write_campaign(data)))[0]
    poisoned = type(task)(**{**task.__dict__, "initial_error": {**task.initial_error, "x_mm": math.nan}})
    row = run_trial(poisoned).row
    assert row["status"] == "invalid" and not row["success"] and not row["finite"]
    assert "mjWARN_BADQPOS" in row["reason"], row["reason"]
    line = strict_json(row)  # raises on a NaN or an infinity
    assert parse_row_line(line)["initial_error"]["x_mm"] is None  # strict JSON read back: the NaN is a null


def test_honest_strategies_pass_the_watch_unchanged(write_campaign) -> None:
    """The watch reads the state and compares; it never changes it: golden rows elsewhere hold bit for bit, and
    every shipped strategy's rows are `ok` or an honest failure (tests/strategies/test_every_strategy.py)."""
    rows = probe_rows(write_campaign, "spiral", trials=2)
    assert all(r["status"] == "ok" for r in rows)
    assert json.loads(strict_json(rows[0])) == rows[0]


def _reachable(root, depth: int = 3) -> list[tuple[str, object]]:
    """(path, object) of everything reachable from `root` through public attributes, `depth` levels deep."""
    found, frontier, seen = [], [("robot", root)], {id(root)}
    for _ in range(depth):
        following = []
        for path, obj in frontier:
            for name in dir(obj):
                if name.startswith("_"):
                    continue
                try:
                    with warnings.catch_warnings():  # pydantic's deprecated instance attributes
                        warnings.simplefilter("ignore")
                        value = getattr(obj, name)
                except Exception:  # a property that needs a feature the scene lacks
                    continue
                if callable(value) or id(value) in seen:
                    continue
                seen.add(id(value))
                found.append((f"{path}.{name}", value))
                following.append((f"{path}.{name}", value))
                if isinstance(value, dict):
                    following += [(f"{path}.{name}[{k!r}]", v) for k, v in value.items()]
        frontier = following
    return found


@pytest.mark.parametrize("campaign", ["quickstart", "regression/regression_layered", "regression/regression_car"])
def test_the_robot_a_strategy_gets_exposes_no_simulation(campaign: str) -> None:
    from pih.trial import open_rig, place

    task = plan(load_campaign(REPO / "campaigns" / f"{campaign}.yaml"))[0]
    rig, robot = open_rig(task.scenario, limits=task.limits, seed=task.seed, label=task.strategy.label)
    place(rig, robot, task.initial_error)
    leaks = [path for path, value in _reachable(robot)
             if isinstance(value, mujoco.MjData | mujoco.MjModel | Rig | np.random.Generator)]  # fmt: skip
    assert leaks == []


class ChangesTheModelThenRaises(Strategy):
    """Switches off the collisions, then fails with a bug of its own: the next trial must get the scene as built."""

    name = "probe_changes_the_model_then_raises"

    def run(self, rig, rng) -> Outcome:
        rig.touch_down(5.0)
        rig._model.geom_contype[:] = 0
        raise RuntimeError("a bug after the change")


def test_a_model_changed_before_a_strategys_own_error_does_not_reach_the_next_trial(write_campaign) -> None:
    STRATEGIES.register(ChangesTheModelThenRaises)
    try:
        row = probe_rows(write_campaign, "probe_changes_the_model_then_raises", trials=1)[0]
    finally:
        STRATEGIES.reload()
    assert row["status"] == "error" and "the model was changed during the trial (geom_contype" in row["reason"]
    honest = probe_rows(write_campaign, "spiral", trials=1)[0]
    assert honest["status"] == "ok" and honest["success"], honest["reason"]
