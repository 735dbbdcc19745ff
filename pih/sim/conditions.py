"""What a trained model's scenario must match: everything but the keys that describe the test's conditions.

A lab trains once and tests later, with the robot moving at whatever speed the test asks and a sensor whose zero
has drifted since. Plugin params declare such keys (`test_time_keys`): the carriage's `move_speed_mm_s`, at
which no training sample moves (each presses at one offset); the wrench sensor's `tare_bias_*`, its zero error
on the day. `trained_hash` is the scenario's hash with those keys left out, so a sweep over them tests the
models trained on the default scenario, while any other difference (geometry, physics, the settle-and-measure
dwell, the white noise) still refuses them. A scenario that states none of them hashes as `spec_hash` does.
"""

from __future__ import annotations

from pih.config import RobotSpec, ScenarioSpec, SensorSpec, spec_hash
from pih.sim.robots import ROBOTS
from pih.sim.sensors import SENSORS


def training_scenario(scenario: ScenarioSpec) -> ScenarioSpec:
    """The scenario without the keys its robot and sensors declare as test-time conditions."""
    dropped = ROBOTS.get(scenario.robot.kind).Params.test_time_keys
    robot = RobotSpec(kind=scenario.robot.kind, **{k: v for k, v in scenario.robot.params.items() if k not in dropped})
    sensors = {}
    for name, sensor in scenario.sensors.items():
        dropped = SENSORS.get(sensor.kind).Params.test_time_keys
        sensors[name] = SensorSpec(kind=sensor.kind, **{k: v for k, v in sensor.params.items() if k not in dropped})
    return scenario.model_copy(update={"robot": robot, "sensors": sensors})


def trained_hash(scenario: ScenarioSpec) -> str:
    """The hash a model card records and `require_trained_on` compares: the scenario's, test conditions left out."""
    return spec_hash(training_scenario(scenario))
