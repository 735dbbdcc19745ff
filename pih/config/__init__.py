"""Specs as pure data: campaigns, scenarios, strategies, samplers, limits, references; YAML with source lines.

Nothing here imports MuJoCo or a plugin: which scene, robot, sensor or strategy a name means, and whether
its keys are right, is checked by `pih.load`.
"""

from pih.config.base import AsTuple, ModelFile, Pair, Strict, Vector3, changed_keys, deep_merge, spec_hash
from pih.config.campaign import (
    Arm,
    CampaignSpec,
    LimitsSpec,
    ReferenceRow,
    ReferenceSpec,
    StrategySpec,
    VariantSpec,
)
from pih.config.expect import ArmExpectation, Band, Blessed, Comparison, ExpectSpec
from pih.config.samplers import (
    AzimuthSweep,
    Fixed,
    InitialErrorSpec,
    Normal,
    OrientationCone,
    UniformDisc,
    UniformDistance,
    UniformSquare,
)
from pih.config.scenario import PhysicsSpec, RobotSpec, ScenarioSpec, SensorSpec, ValiditySpec

__all__ = [
    "Arm",
    "ArmExpectation",
    "AsTuple",
    "AzimuthSweep",
    "Band",
    "Blessed",
    "CampaignSpec",
    "Comparison",
    "ExpectSpec",
    "Fixed",
    "InitialErrorSpec",
    "LimitsSpec",
    "ModelFile",
    "Normal",
    "OrientationCone",
    "Pair",
    "PhysicsSpec",
    "ReferenceRow",
    "ReferenceSpec",
    "RobotSpec",
    "ScenarioSpec",
    "SensorSpec",
    "StrategySpec",
    "Strict",
    "UniformDisc",
    "UniformDistance",
    "UniformSquare",
    "ValiditySpec",
    "VariantSpec",
    "Vector3",
    "changed_keys",
    "deep_merge",
    "spec_hash",
]
