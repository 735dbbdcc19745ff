"""Dual monocular vision for the square stage (paper 000, III-B.2, Fig. 7): coarse turn from two corners, fine
turn from the gap, then the pressed 0.04 mm steps.

0. Before the search, each camera is calibrated onto its plane as a user calibrates it: a checkerboard laid in
   the key's top plane (end camera) and in the gear face (bottom camera), photographed, its corners fitted with
   a homography (`pih.vision.calibration`). Corners found later map through these, never through the
   simulator's own camera model.
1. Coarse: the end camera (on the robot before its sixth joint, or fixed over the gear: the key moves in its
   image as the shaft turns) finds the key's corner Q, the bottom camera the keyway's corner P; the peg turns
   by α = 2·arcsin(PQ / 2·OP) while pressing.
2. If the axial force has not fallen to the completion threshold: the bottom camera finds the bright gap's
   corners e1, e2, and β = 2·arcsin(e1e2 / 2·Oe1) gives the direction and size of the fine turn, made in
   `step_mm` steps of arc toward the gap, each checked, and on until the threshold (paper: "fine tunes the
   deflection angle β ... with a fixed step distance of 0.04 mm").
3. If no gap is recognised: step clockwise, `step_mm` at a time, until the threshold.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Literal

import numpy as np
from pydantic import Field, PositiveFloat, PositiveInt, model_validator

from pih.config import CampaignSpec, ModelFile
from pih.errors import InputError
from pih.sim.calibration_board import BoardSpec
from pih.sim.robots.carriage import Carriage
from pih.sim.sensors.camera import Frame
from pih.strategies import Outcome, Strategy, require_trained_on
from pih.strategies.circumferential import (
    CLOCKWISE,
    CircumferentialParams,
    dropped,
    push_in,
    step_until_dropped,
)

if TYPE_CHECKING:
    from pih.vision.calibration import PlaneCalibration
    from pih.vision.corners import Region
    from pih.vision.segmenters import Segmenter

MM = 1e-3
# Mounts a camera may sit on to see the key move as the shaft turns: the table, or the robot before its sixth
# joint (its position then adds the robot's). A camera on the turning flange sees the key at the same pixels in
# every frame, so its "corner" would measure nothing.
ROBOT_MOUNT = "carriage"
FIXED_MOUNT = "table"


class KeywayVisionParams(CircumferentialParams):
    detector: Literal["learned", "morphology"]
    segmentation: Annotated[str | None, ModelFile()] = None  # the learned net (detector: learned)
    threshold: Annotated[int, Field(ge=0, le=255)] | None = None  # morphology: None is Otsu's threshold
    end_camera: str = "end_camera"
    bottom_camera: str = "bottom_camera"
    end_board: BoardSpec  # the calibration board in the key's top plane, in the end camera mount's frame
    bottom_board: BoardSpec  # the calibration board in the gear face, in the bottom camera mount's frame
    turn_speed_deg_s: PositiveFloat = 15.0
    key_min_area_px: PositiveInt = 250
    key_min_aspect: PositiveFloat = 2.0
    key_max_aspect: PositiveFloat = 10.0
    keyway_min_area_px: PositiveInt = 20
    gap_min_area_px: PositiveInt = 6
    gap_min_aspect: PositiveFloat = 2.0
    min_rectangularity: float = Field(default=0.6, ge=0, le=1)
    keyway_min_rectangularity: float = Field(default=0.5, ge=0, le=1)
    clearance_line_px: PositiveInt = 9
    max_fine_steps: PositiveInt = 50

    @model_validator(mode="after")
    def _model_for_learned(self) -> KeywayVisionParams:
        if self.detector == "learned" and self.segmentation is None:
            raise ValueError("detector 'learned' needs `segmentation`, the trained net (pih train ...)")
        if self.detector == "morphology" and self.segmentation is not None:
            raise ValueError("detector 'morphology' uses no `segmentation` model; leave it out")
        return self


class KeywayVision(Strategy):
    """Coarse-fine circumferential deflection from dual monocular vision (paper 000, III-B.2).

    `detector` picks how the frames are segmented: `learned` (the trained encoder-decoder) or `morphology`
    (binary threshold); corners come from the same rectangle fit either way. A frame in which the key's or
    the keyway's corner is not found is an identification failure: the trial ends there (the method has no
    angle to turn by). Randomised: the start (the key's deflection and the light, by the campaign) and the
    sensor noise. Success (judged by the rig): the key `key_insertion_depth_mm` into the keyway.
    """

    name = "keyway_vision"
    Params = KeywayVisionParams
    needs = frozenset({"turn", "cameras"})
    params: KeywayVisionParams

    @classmethod
    def check_campaign(cls, params: KeywayVisionParams, campaign: CampaignSpec) -> None:
        missing = [name for name in _vision_modules(params) if importlib.util.find_spec(name) is None]
        if missing:
            raise InputError(f"detector {params.detector!r} needs {', '.join(missing)}, from the vision extra: "
                             "pip install -e \".[vision]\"")  # fmt: skip
        cameras = {n for n, s in campaign.scenario.sensors.items() if s.kind == "camera"}
        for key, mounts in (("end_camera", (ROBOT_MOUNT, FIXED_MOUNT)), ("bottom_camera", (FIXED_MOUNT,))):
            name = getattr(params, key)
            if name not in cameras:
                raise InputError(f"params.{key}: {name!r} is not one of the scenario's cameras "
                                 f"({', '.join(sorted(cameras)) or 'none'})")  # fmt: skip
            mount = campaign.scenario.sensors[name].params.get("mount")
            if mount not in mounts:
                raise InputError(f"params.{key}: camera {name!r} is on mount {mount!r}; this strategy maps its "
                                 "pixels onto the table from a calibration, so it must be on "
                                 f"{' or '.join(mounts)} (a camera turning with the shaft sees the key at the "
                                 "same pixels every frame)")  # fmt: skip
        if params.segmentation is not None:
            from pih.vision.segnet_card import read_card

            path = Path(params.segmentation)
            require_trained_on(read_card(path), campaign, path, "segmentation net")

    def run(self, rig: Carriage, rng: np.random.Generator) -> Outcome:
        p = self.params
        segmenter = _segmenter(p)
        info = rig.notes
        info.update(detector=p.detector, identified_q=False, identified_p=False, gap_found=False, fine_steps=0)
        end_calibration = _calibrate(rig, p.end_camera, p.end_board)
        bottom_calibration = _calibrate(rig, p.bottom_camera, p.bottom_board)
        info.update(end_calibration_rms_px=end_calibration.rms_px, bottom_calibration_rms_px=bottom_calibration.rms_px)
        if not rig.touch_down(p.press_n):
            return Outcome(False, "the key met no face: it fell in before the search", info)
        axis = rig.commanded_xy()  # the hole axis, where the circular stage left the peg

        from pih.vision.corners import ShapeFilter, best_region
        from pih.vision.keyway import (
            azimuth,
            chord_angle,
            outer_clockwise_corner,
            outer_corners,
            vertical_opening,
        )

        key_shape = ShapeFilter(min_area_px=p.key_min_area_px, min_rectangularity=p.min_rectangularity,
                                min_aspect=p.key_min_aspect, max_aspect=p.key_max_aspect, whole=True)  # fmt: skip
        keyway_shape = ShapeFilter(min_area_px=p.keyway_min_area_px, min_rectangularity=p.keyway_min_rectangularity)
        gap_shape = ShapeFilter(min_area_px=p.gap_min_area_px, min_aspect=p.gap_min_aspect,
                                min_rectangularity=p.min_rectangularity)  # fmt: skip

        # Coarse: Q from the end camera, P from the bottom camera.
        end = rig.capture(p.end_camera)
        key_region = best_region(segmenter.mask(end.image, "key"), key_shape)
        if key_region is None:
            return Outcome(False, "the key's corner was not identified", info)
        key_xy = _on_table(rig, p.end_camera, end_calibration, key_region.corners_px)
        q = outer_clockwise_corner(key_xy, axis)
        _mark(end, "Q", key_region, key_xy, q)
        info.update(identified_q=True, q_mm=[float(v / MM) for v in q])
        turn_at_q = rig.turn_angle()
        key_centre_offset = azimuth(key_xy.mean(axis=0), axis) - azimuth(q, axis)  # centre is ccw of Q

        def light_through_keyway(shape: ShapeFilter) -> tuple[Frame, Region | None]:
            """A bottom-camera frame and its region of light through the keyway, the top clearance's line dropped."""
            frame = rig.capture(p.bottom_camera)
            mask = vertical_opening(segmenter.mask(frame.image, "aperture"), p.clearance_line_px)
            return frame, best_region(mask, shape)

        bottom, keyway_region = light_through_keyway(keyway_shape)
        if keyway_region is None:
            return Outcome(False, "the keyway's corner was not identified", info)
        keyway_xy = _on_table(rig, p.bottom_camera, bottom_calibration, keyway_region.corners_px)
        pc = outer_clockwise_corner(keyway_xy, axis)
        _mark(bottom, "P", keyway_region, keyway_xy, pc)
        alpha = chord_angle(q, pc, axis)
        info.update(identified_p=True, p_mm=[float(v / MM) for v in pc], alpha_deg=math.degrees(alpha))

        def done() -> bool:
            return dropped(rig, p)

        speed = math.radians(p.turn_speed_deg_s)
        if rig.turn_to(rig.commanded_turn() + alpha, speed, until=done) or rig.press(p.press_n, p.dwell_s, until=done):
            info["coarse_s"] = rig.time
            return push_in(rig, p, info)
        info["coarse_s"] = rig.time

        # Fine: the gap's corners e1, e2 in the bottom camera.
        bottom, gap = light_through_keyway(gap_shape)
        direction = CLOCKWISE
        if gap is not None:
            gap_xy = _on_table(rig, p.bottom_camera, bottom_calibration, gap.corners_px)
            e1, e2 = outer_corners(gap_xy, axis)
            _mark(bottom, "e1", gap, gap_xy, e1)
            _mark(bottom, "e2", gap, gap_xy, e2)
            beta = abs(chord_angle(e1, e2, axis))
            key_now = azimuth(q, axis) + key_centre_offset + (rig.turn_angle() - turn_at_q)
            gap_at = azimuth((e1 + e2) / 2, axis)
            direction = 1.0 if math.remainder(gap_at - key_now, 2 * math.pi) > 0 else -1.0
            info.update(gap_found=True, gap_mm=float(np.hypot(*(e2 - e1)) / MM), beta_deg=math.degrees(beta))
        # β is turned as the paper does, in `step_mm` steps toward the gap, checking after each, and stepping
        # on past it (up to `max_fine_steps` more) until the key drops; with no gap, the same steps go clockwise
        limit = p.max_steps
        if gap is not None:
            limit = math.ceil(beta * p.arc_radius_mm / p.step_mm) + p.max_fine_steps
        steps = step_until_dropped(rig, p, direction, max_steps=limit)
        info["fine_steps"] = steps if steps is not None else limit
        if steps is None:
            return Outcome(False, f"no drop after {limit} fine steps", info)
        return push_in(rig, p, info)


def _vision_modules(p: KeywayVisionParams) -> list[str]:
    """What the detector imports: OpenCV always (the rectangle fit), jax and equinox for the learned net."""
    return ["cv2", "jax", "equinox", "optax"] if p.detector == "learned" else ["cv2"]


def _segmenter(p: KeywayVisionParams) -> Segmenter:
    """The detector's segmentation (`segnet.load` checks the net's card and loads it once per process)."""
    from pih.vision.segmenters import LearnedSegmenter, ThresholdSegmenter

    if p.detector == "morphology":
        return ThresholdSegmenter(p.threshold)
    assert p.segmentation is not None
    return LearnedSegmenter(Path(p.segmentation))


def _calibrate(rig: Carriage, camera: str, board: BoardSpec) -> PlaneCalibration:
    """The camera's calibration onto the board's plane, from its picture of the board; a picture that gives none
    is the campaign's fault (the board is out of view), said as such."""
    from pih.vision.calibration import CalibrationError, calibrate_plane

    picture = rig.board_picture(camera, board)
    try:
        return calibrate_plane(picture.image, board.inner_corners_mm(), viewed_from_above=picture.from_above)
    except CalibrationError as exc:
        raise InputError(f"params: the {camera} camera's calibration board at {board.centre_mm} mm: {exc}") from None


def _on_table(rig: Carriage, camera: str, calibration: PlaneCalibration, corners_px: np.ndarray) -> np.ndarray:
    """Pixels through the camera's calibration to the table (m): a camera on the robot adds where the robot is."""
    xy = calibration.to_plane_mm(corners_px) * MM
    return xy + rig.commanded_xy() if rig.camera_mount(camera) == ROBOT_MOUNT else xy


def _mark(frame: Frame, label: str, region: Region, corners_xy: np.ndarray, chosen_xy: np.ndarray) -> None:
    """Note the found corner `chosen_xy` (one of the region's corners on the table) on the frame at its pixel, for
    the saved image and the corner-error ground truth (which measures the detection, not the calibration)."""
    index = int(np.argmin(np.hypot(*(corners_xy - chosen_xy).T)))
    frame.mark(label, region.corners_px[index])
