"""The keyed-peg paper's gearbox shaft (paper 000, II-A): a 60 mm peg with a flat key, a gear bore with a keyway.

Two stages, two scenes. In the circular hole-finding stage (`keyed_peg`) the key rides above the gear face,
and the peg's bottom face presses on the gear face where both the bore and the keyway gap break it: the
contact is not symmetric about the axis. In the square stage (`keyed_peg_square`, paper 000, III-B) the peg
is in the bore and the key rests on the gear face, turned off the keyway: the robot turns its sixth joint
until the key drops in, watched by an end camera on the robot (before the sixth joint, so the key moves in its
image) and a bottom camera under the gear.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
from pydantic import PositiveFloat, field_validator, model_validator

from pih.config import ScenarioSpec
from pih.config.base import added_key, deep_merge
from pih.sim.goal import FixedHole
from pih.sim.lighting import BACKLIGHT_MATERIAL, LightCondition, LightSpec, add_lights, room_levels
from pih.sim.materials import MaterialSpec, add_material
from pih.sim.physics import set_contact
from pih.sim.robots import carriage
from pih.sim.scenes import BuiltScene, Scene, SceneFacts, View, hole_views
from pih.sim.scenes.rings import add_box_ring
from pih.sim.scenes.round_peg import RoundPegParams, Slot, build_round_scene, hole_polygon, polygon_facts
from pih.sim.sensors import mount_sensors

MM = 1e-3
KEY = "key"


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

    @classmethod
    def views(cls, scenario: ScenarioSpec) -> dict[str, View]:
        return keyed_views(cls.facts(scenario))

    def build(self, scenario: ScenarioSpec) -> BuiltScene:
        g = KeyedPegParams.model_validate(scenario.geometry)
        return build_round_scene(scenario, g, slot=keyway_slot(scenario, g),
                                 add_to_peg=lambda spec, peg: add_key(peg, g, scenario))  # fmt: skip


def keyed_views(facts: SceneFacts) -> dict[str, View]:
    """As the round peg's (`round_peg.RoundPeg.views`), from between +x and +y: the keyway (+x) and the key (at
    90 degrees in the circular stage, turned off +x in the square one) face the camera."""
    return hole_views(facts, span_m=3.5 * facts.hole_radius_m, rim_span_m=10 * MM, azimuth_deg=225.0)


def keyway_slot(scenario: ScenarioSpec, g: KeyedPegParams) -> Slot:
    """The keyway cut into the plate along +x, its walls and bottom set back by the contact margin."""
    margin = scenario.physics.margin_mm * MM
    bore_r = g.hole_diameter_mm * MM / 2 + margin
    return Slot(half_width_m=g.keyway_width_mm * MM / 2 + margin, reach_m=bore_r + g.keyway_depth_mm * MM)


def add_key(peg: mujoco.MjsBody, g: KeyedPegParams, scenario: ScenarioSpec) -> mujoco.MjsGeom:
    """The flat key: a box set into the shaft at `key_azimuth_deg`, standing `key_protrusion_mm` proud."""
    half_height = g.key_height_mm * MM / 2
    centre = g.peg_diameter_mm * MM / 2 + g.key_protrusion_mm * MM - half_height
    a = math.radians(g.key_azimuth_deg)
    geom = peg.add_geom(
        name=KEY,
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[half_height, g.key_width_mm * MM / 2, g.key_length_mm * MM / 2],
        pos=[centre * math.cos(a), centre * math.sin(a), (g.key_bottom_mm + g.key_length_mm / 2) * MM],
        quat=[math.cos(a / 2), 0, 0, math.sin(a / 2)],
        density=g.peg_density_kg_m3,
    )
    set_contact(geom, scenario.physics, friction=g.friction)
    return geom


# --------------------------------------------------------------------------- the square stage

KEY_FACE = "key_face"  # the key's top face as the end camera sees it: the segmentation label of class "key"
GEAR_MATERIAL, KEY_MATERIAL, SHAFT_MATERIAL = "machined_steel", "ground_steel", "shaft_steel"
# Steel as the cameras see it: a ground (bright) key, a machined (duller) gear and shaft, untextured
DEFAULT_MATERIALS = {
    GEAR_MATERIAL: MaterialSpec(rgba=(0.42, 0.42, 0.44, 1), specular=0.5, shininess=0.3),
    KEY_MATERIAL: MaterialSpec(rgba=(0.78, 0.78, 0.80, 1), specular=0.8, shininess=0.6),
    SHAFT_MATERIAL: MaterialSpec(rgba=(0.60, 0.60, 0.62, 1), specular=0.6, shininess=0.5),
}
DEFAULT_LIGHTS = [LightSpec(name="lamp", pos_mm=(100.0, -150.0, 600.0), dir=(-0.15, 0.25, -1.0))]  # one room lamp
LIGHT_MOUNTS = ("world", "flange", "carriage", "table")  # the flange turns with the shaft; the carriage does not


class KeyedPegSquareParams(KeyedPegParams):
    """The square stage: the key must go `key_insertion_depth_mm` into the keyway; the gear's visible body, the
    light conditions the cameras may see it under (names the campaign draws from), the lights those conditions
    set (and any they do not), and the parts' materials (each key given is merged over the default's)."""

    key_insertion_depth_mm: PositiveFloat = 2.0
    gear_outer_diameter_mm: PositiveFloat = 160.0
    lighting: dict[str, LightCondition] = {}
    lights: list[LightSpec] = added_key(DEFAULT_LIGHTS)
    materials: dict[str, MaterialSpec] = added_key(DEFAULT_MATERIALS)

    @field_validator("materials", mode="before")
    @classmethod
    def _over_defaults(cls, value: object) -> object:
        """A material given in part keeps the default's other keys; a new name must be given whole."""
        if not isinstance(value, dict):
            return value
        merged = {name: m.model_dump() for name, m in DEFAULT_MATERIALS.items()}
        for name, given in value.items():
            given = given.model_dump() if isinstance(given, MaterialSpec) else given
            merged[name] = deep_merge(merged[name], given) if name in merged and isinstance(given, dict) else given
        return merged

    @model_validator(mode="after")
    def _lights_mounted(self) -> KeyedPegSquareParams:
        names = [light.name for light in self.lights]
        if len(set(names)) != len(names):
            raise ValueError(f"light names must be unique; got {names}")
        for light in self.lights:
            if light.mount not in LIGHT_MOUNTS:
                raise ValueError(f"light {light.name!r}: mount {light.mount!r} is none of {', '.join(LIGHT_MOUNTS)}")
        unknown = sorted(set(self.materials) - set(DEFAULT_MATERIALS))
        if unknown:
            raise ValueError(f"materials: {', '.join(unknown)} is no part's material ({', '.join(DEFAULT_MATERIALS)})")
        return self

    @model_validator(mode="after")
    def _key_registered_at_zero(self) -> KeyedPegSquareParams:
        if self.key_azimuth_deg != 0.0:
            raise ValueError(
                f"key_azimuth_deg must be 0 in the square stage (got {self.key_azimuth_deg}): the sixth joint's "
                "zero registers key and keyway, and the start's deflection turns the key off"
            )
        return self


def square_facts(scenario: ScenarioSpec, g: KeyedPegSquareParams) -> SceneFacts:
    """The peg tip's 'surface' is where it stands when the key rests on the gear face; depth is the key's.

    The clearance the penetration check guards is the tightest fit: the key's side clearance in the keyway.
    """
    circular = polygon_facts(scenario, g, sensor_height_m=g.peg_length_mm * MM)
    side_clearance = (g.keyway_width_mm - g.key_width_mm) * MM / 2
    return SceneFacts(
        radial_clearance_m=min(circular.radial_clearance_m, side_clearance),
        polygon_error_m=circular.polygon_error_m,
        insertion_depth_m=g.key_insertion_depth_mm * MM,
        surface_z_m=-g.key_bottom_mm * MM,
        sensor_height_m=circular.sensor_height_m,
        peg_length_m=circular.peg_length_m,
        hole_radius_m=circular.hole_radius_m,
    )


class KeyInKeyway(FixedHole):
    """Ground truth of the square stage: how far the key is below the gear face and how far it is turned off
    the keyway (the arc at its outer face, where the side fit binds); inserted when the key is at depth.

    A key below the gear face can only be in the keyway (the rig's penetration check keeps it from being in
    the face), so depth is the test; the misalignment is reported beside it. It is not a second test: inside
    the keyway the key turns by its 25 µm side fit plus what the shaft's 50 µm play in the bore allows.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, facts: SceneFacts,
                 g: KeyedPegSquareParams) -> None:  # fmt: skip
        super().__init__(model, data, facts)
        self._turn = model.joint(carriage.TURN).qposadr[0]
        self._outer_r = (g.peg_diameter_mm / 2 + g.key_protrusion_mm) * MM
        self._half_width = g.key_width_mm * MM / 2
        self._keyway_half = g.keyway_width_mm * MM / 2
        self._reach = g.hole_diameter_mm * MM / 2 + g.keyway_depth_mm * MM
        self._key_top = (g.key_bottom_mm + g.key_length_mm) * MM

    def misalignment_rad(self) -> float:
        """The key's turn off the keyway (rad, counterclockwise positive), wrapped to (−π, π]."""
        angle = float(self.data.qpos[self._turn])
        return math.remainder(angle, 2 * math.pi)

    def misalignment_m(self) -> float:
        """The misalignment as arc at the key's outer face (34 mm out), where the side fit binds."""
        return self.misalignment_rad() * self._outer_r

    def is_inserted(self) -> bool:
        """The key `key_insertion_depth_mm` below the gear face."""
        return self.depth() >= self.facts.insertion_depth_m - 1e-9

    def shortfall(self) -> str:
        return "the key is not in the keyway at depth"

    def extra_fields(self) -> dict[str, Any]:
        return {
            "final_misalignment_mm": self.misalignment_m() / MM,
            "final_misalignment_deg": math.degrees(self.misalignment_rad()),
        }

    def landmarks(self) -> dict[str, np.ndarray]:
        """True corners in the world: the key's outer corners on its top face (Q on the clockwise side) and the
        keyway's outer corners on the gear face (P on the clockwise side)."""
        angle = float(self.data.qpos[self._turn])
        c, s = math.cos(angle), math.sin(angle)
        tip = self.data.site_xpos[self._tip]
        top = tip[2] + self._key_top

        def key_corner(side: float) -> np.ndarray:
            x, y = self._outer_r, side * self._half_width
            return np.array([tip[0] + c * x - s * y, tip[1] + s * x + c * y, top])

        return {
            "Q": key_corner(-1.0),
            "Q'": key_corner(1.0),
            "P": np.array([self._reach, -self._keyway_half, 0.0]),
            "P'": np.array([self._reach, self._keyway_half, 0.0]),
        }


def _add_materials(spec: mujoco.MjSpec, g: KeyedPegSquareParams) -> None:
    """The parts' materials, and the room's light behind any gap, whose emission the light condition sets."""
    for name, material in g.materials.items():
        add_material(spec, name, material)
    spec.add_material(name=BACKLIGHT_MATERIAL, rgba=[1, 1, 1, 1])


def _add_visuals(spec: mujoco.MjSpec, g: KeyedPegSquareParams, *, hole_r: float) -> None:
    """What only the cameras see (no collisions): the gear beyond the modelled face, the room light above,
    and the lights fixed in the world; MuJoCo's headlight is off so the scene's lights alone set the exposure."""
    inner = hole_r + g.ring_width_mm * MM
    width = g.gear_outer_diameter_mm * MM / 2 - inner
    thickness = g.plate_thickness_mm * MM

    def visual(geom: mujoco.MjsGeom) -> None:
        geom.contype = geom.conaffinity = 0
        geom.material = GEAR_MATERIAL

    add_box_ring(spec.worldbody, prefix="gear_body", inner_r=inner - 1e-4, width=width, z_bottom=-thickness,
                 thickness=thickness, boxes=24, configure=visual)  # fmt: skip
    panel = spec.worldbody.add_geom(name="room_light", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.3, 0.3, 0.005],
                                    pos=[0, 0, 0.3], material=BACKLIGHT_MATERIAL)  # fmt: skip
    panel.contype = panel.conaffinity = 0
    add_lights(spec.worldbody, g.lights, "world", [0.0, 0.0, 0.0])
    spec.visual.headlight.active = 0


class KeyedPegSquare(Scene):
    """The square stage: the keyed peg in the bore on a sixth joint, key resting on the gear face, two cameras.

    Mounts: `wrist` (the F/T sensor, at the peg's top), `flange` (the peg's top, turning with it), `carriage`
    (the robot's end before its sixth joint, at the peg tip's mount: it moves with the robot and does not turn,
    the end camera's bracket) and `table` (the gear's underside, fixed: the bottom camera, looking up through
    the bore).
    """

    name = "keyed_peg_square"
    Params = KeyedPegSquareParams
    features = frozenset({"turn", "cameras"})
    mounts = ("wrist", "flange", "carriage", "table")

    @classmethod
    def facts(cls, scenario: ScenarioSpec) -> SceneFacts:
        return square_facts(scenario, KeyedPegSquareParams.model_validate(scenario.geometry))

    @classmethod
    def light_conditions(cls, scenario: ScenarioSpec) -> set[str]:
        return set(KeyedPegSquareParams.model_validate(scenario.geometry).lighting)

    @classmethod
    def views(cls, scenario: ScenarioSpec) -> dict[str, View]:
        """The circular stage's views (`keyed_views`); the model's end and bottom cameras may film it too."""
        return keyed_views(cls.facts(scenario))

    def build(self, scenario: ScenarioSpec) -> BuiltScene:
        g = KeyedPegSquareParams.model_validate(scenario.geometry)
        hole_r, _ = hole_polygon(scenario, g)
        length = g.peg_length_mm * MM

        def add_key_and_joint(spec: mujoco.MjSpec, peg: mujoco.MjsBody) -> None:
            carriage.add_turn_joint(peg)
            add_key(peg, g, scenario).material = KEY_MATERIAL
            # A film on the part of the key's top face that stands proud of the shaft: what a camera above sees
            # of the key, and, as its own geom, what MuJoCo's segmentation labels as the key.
            shaft_r = g.peg_diameter_mm * MM / 2
            outer_r = shaft_r + g.key_protrusion_mm * MM
            top = (g.key_bottom_mm + g.key_length_mm) * MM
            face = peg.add_geom(name=KEY_FACE, type=mujoco.mjtGeom.mjGEOM_BOX, material=KEY_MATERIAL,
                                size=[(outer_r - shaft_r) / 2, g.key_width_mm * MM / 2, 5e-6],
                                pos=[(outer_r + shaft_r) / 2, 0.0, top + 1e-5])  # fmt: skip
            face.contype = face.conaffinity = 0
            mount_sensors(spec, scenario, "flange", peg, [0, 0, length])
            add_lights(peg, g.lights, "flange", [0.0, 0.0, length])

        def prepare(spec: mujoco.MjSpec) -> None:
            _add_materials(spec, g)
            _add_visuals(spec, g, hole_r=hole_r)
            mount_sensors(spec, scenario, "table", spec.worldbody, [0, 0, -g.plate_thickness_mm * MM])
            add_lights(spec.worldbody, g.lights, "table", [0.0, 0.0, -g.plate_thickness_mm * MM])

        def finish(spec: mujoco.MjSpec) -> None:
            robot_end = spec.body(carriage.CARRIAGE)
            mount_sensors(spec, scenario, "carriage", robot_end, [0.0, 0.0, 0.0])
            add_lights(robot_end, g.lights, "carriage", [0.0, 0.0, 0.0])
            for geom in spec.geoms:
                if geom.name.startswith(("ring", "keyway")):
                    geom.material = GEAR_MATERIAL
                elif geom.name == "peg":
                    geom.material = SHAFT_MATERIAL

        built = build_round_scene(scenario, g, slot=keyway_slot(scenario, g), add_to_peg=add_key_and_joint,
                                  prepare=prepare, finish=finish, facts=square_facts(scenario, g))  # fmt: skip
        built.goal = lambda m, d, facts: KeyInKeyway(m, d, facts, g)
        room = room_levels(g.lights)
        built.lighting = {name: condition.for_room(room) for name, condition in g.lighting.items()}
        return built
