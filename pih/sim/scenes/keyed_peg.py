"""The keyed-peg paper's gearbox shaft (paper 000, II-A): a 60 mm peg with a flat key, a gear bore with a keyway.

In the circular hole-finding stage the key rides above the gear face, and the peg's bottom face presses on
the gear face where both the bore and the keyway gap break it: the contact is not symmetric about the axis.
"""

from __future__ import annotations

import math

import mujoco
from pydantic import PositiveFloat, model_validator

from pih.config import ScenarioSpec
from pih.sim.physics import set_contact
from pih.sim.scenes import BuiltScene, Scene, SceneFacts
from pih.sim.scenes.round_peg import RoundPegParams, Slot, build_round_scene, polygon_facts

MM = 1e-3


class KeyedPegParams(RoundPegParams):
    key_length_mm: PositiveFloat = 50.0
    key_width_mm: PositiveFloat = 18.0
    key_height_mm: PositiveFloat = 11.0
    key_protrusion_mm: PositiveFloat = 4.0
    key_bottom_mm: PositiveFloat = 5.0
    key_azimuth_deg: float = 90.0
    keyway_width_mm: PositiveFloat = 18.05
    keyway_depth_mm: PositiveFloat = 4.4

    @model_validator(mode="after")
    def _key_fits(self) -> KeyedPegParams:
        if self.key_protrusion_mm >= self.key_height_mm:
            raise ValueError(f"key_protrusion_mm ({self.key_protrusion_mm}) must be less than key_height_mm")
        if self.key_bottom_mm <= self.insertion_depth_mm:
            raise ValueError(
                f"key_bottom_mm ({self.key_bottom_mm}) must be above insertion_depth_mm ({self.insertion_depth_mm}), "
                "or the key would strike the gear face during circular hole finding"
            )
        if self.keyway_width_mm <= self.key_width_mm:
            raise ValueError(f"keyway_width_mm ({self.keyway_width_mm}) must exceed key_width_mm ({self.key_width_mm})")
        return self


class KeyedPeg(Scene):
    """Round peg with a flat key on its side, over a plate whose bore has a keyway slot along +x.

    The key is a box set into the shaft (it overlaps the peg geom; one body, so no self-contact) and stands
    `key_protrusion_mm` proud of the surface, its lower end `key_bottom_mm` above the peg tip, at azimuth
    `key_azimuth_deg`. The keyway is `keyway_width_mm` wide and reaches `keyway_depth_mm` past the bore.
    """

    name = "keyed_peg"
    Params = KeyedPegParams

    @classmethod
    def facts(cls, scenario: ScenarioSpec) -> SceneFacts:
        g = KeyedPegParams.model_validate(scenario.geometry)
        return polygon_facts(scenario, g, sensor_height_m=g.peg_length_mm * MM)

    def build(self, scenario: ScenarioSpec) -> BuiltScene:
        g = KeyedPegParams.model_validate(scenario.geometry)
        margin = scenario.physics.margin_mm * MM
        bore_r = g.hole_diameter_mm * MM / 2 + margin
        slot = Slot(half_width_m=g.keyway_width_mm * MM / 2 + margin, reach_m=bore_r + g.keyway_depth_mm * MM)

        def add_key(peg: mujoco.MjsBody) -> None:
            half_height = g.key_height_mm * MM / 2
            centre = g.peg_diameter_mm * MM / 2 + g.key_protrusion_mm * MM - half_height
            a = math.radians(g.key_azimuth_deg)
            geom = peg.add_geom(
                name="key",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[half_height, g.key_width_mm * MM / 2, g.key_length_mm * MM / 2],
                pos=[centre * math.cos(a), centre * math.sin(a), (g.key_bottom_mm + g.key_length_mm / 2) * MM],
                quat=[math.cos(a / 2), 0, 0, math.sin(a / 2)],
                density=g.peg_density_kg_m3,
            )
            set_contact(geom, scenario.physics, friction=g.friction)

        return build_round_scene(scenario, g, slot=slot, add_to_peg=add_key)
