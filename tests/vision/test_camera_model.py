"""The pinhole camera model: projections worked out by hand, pixels back to a plane, and agreement with what
MuJoCo's Renderer draws for a camera looking straight down and for a tilted one."""

from __future__ import annotations

import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: headless rendering

import mujoco
import numpy as np
import pytest

from pih.vision.camera_model import PinholeCamera

W, H = 200, 150


def look_at(eye: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Rotation (columns: camera x, y, z in world) of a camera at `eye` looking at `target`, image up towards +z."""
    z = (eye - target) / np.linalg.norm(eye - target)  # the camera looks along its -z
    x = np.cross([0.0, 0.0, 1.0], z) / np.linalg.norm(np.cross([0.0, 0.0, 1.0], z))
    return np.column_stack((x, np.cross(z, x), z))


DOWN = PinholeCamera(width=W, height=H, fovy_deg=90.0, position=np.array([0.0, 0.0, 1.0]), rotation=np.eye(3))
EYE = np.array([0.12, -0.25, 0.32])
TILTED = PinholeCamera(width=W, height=H, fovy_deg=55.0, position=EYE, rotation=look_at(EYE, np.zeros(3)))


def test_straight_down_projection_by_hand() -> None:
    assert DOWN.focal_px == pytest.approx(75.0)  # (150 / 2) / tan(45 degrees)
    assert DOWN.project(np.zeros(3)).shape == (1, 2)  # one point is a batch of one
    np.testing.assert_allclose(DOWN.project(np.zeros(3)), [[100.0, 75.0]])
    np.testing.assert_allclose(DOWN.project(np.array([0.1, 0.0, 0.0])), [[100.0 + 75.0 * 0.1, 75.0]])
    np.testing.assert_allclose(DOWN.project(np.array([0.0, 0.1, 0.0])), [[100.0, 75.0 - 75.0 * 0.1]])  # y is up
    np.testing.assert_allclose(DOWN.project(np.array([[0.2, -0.1, 0.5]])), [[100.0 + 75.0 * 0.4, 75.0 + 75.0 * 0.2]])


def test_straight_down_back_to_the_plane() -> None:
    np.testing.assert_allclose(DOWN.ray(np.array([100.0, 75.0])), [[0.0, 0.0, -1.0]], atol=1e-12)
    np.testing.assert_allclose(DOWN.to_plane(np.array([107.5, 75.0]), 0.0), [[0.1, 0.0, 0.0]], atol=1e-12)
    assert DOWN.mm_per_px(0.0) == pytest.approx(1000.0 / 75.0)
    assert DOWN.mm_per_px(0.5) == pytest.approx(500.0 / 75.0)


@pytest.mark.parametrize("camera", [DOWN, TILTED], ids=["down", "tilted"])
def test_to_plane_inverts_project(camera: PinholeCamera) -> None:
    rng = np.random.default_rng(3)
    z = 0.01
    points = np.column_stack((rng.uniform(-0.05, 0.05, (20, 2)), np.full(20, z)))
    uv = camera.project(points)
    assert uv.shape == (20, 2)
    np.testing.assert_allclose(camera.to_plane(uv, z), points, atol=1e-12)
    rays = camera.ray(uv)
    np.testing.assert_allclose(np.linalg.norm(rays, axis=1), 1.0)
    np.testing.assert_allclose(np.cross(rays, points - camera.position), 0.0, atol=1e-12)


def test_tilted_ground_sampling_distance_is_the_root_of_a_pixel_footprint() -> None:
    half_steps = np.array([[-0.5, 0.0], [0.5, 0.0], [0.0, -0.5], [0.0, 0.5]])
    left, right, top, bottom = TILTED.to_plane(np.array([W / 2, H / 2]) + half_steps, 0.0)
    footprint_mm2 = 1e6 * np.linalg.norm(np.cross(right - left, bottom - top))
    assert TILTED.mm_per_px(0.0) == pytest.approx(math.sqrt(footprint_mm2), rel=1e-4)


def test_points_behind_and_planes_out_of_reach_are_errors() -> None:
    with pytest.raises(ValueError, match="behind"):
        DOWN.project(np.array([0.0, 0.0, 2.0]))
    with pytest.raises(ValueError, match="behind"):
        DOWN.to_plane(np.array([100.0, 75.0]), 2.0)
    side = PinholeCamera(
        width=W, height=H, fovy_deg=60.0, position=np.zeros(3), rotation=look_at(np.zeros(3), [1, 0, 0])
    )
    with pytest.raises(ValueError, match="parallel"):
        side.to_plane(np.array([100.0, 75.0]), -1.0)


def test_invalid_cameras_are_rejected() -> None:
    with pytest.raises(ValueError):
        PinholeCamera(width=W, height=H, fovy_deg=45.0, position=np.zeros(3), rotation=np.zeros((3, 3)))
    with pytest.raises(ValueError):
        PinholeCamera(width=W, height=H, fovy_deg=45.0, position=np.zeros(3), rotation=-np.eye(3))
    with pytest.raises(ValueError):
        PinholeCamera(width=W, height=H, fovy_deg=180.0, position=np.zeros(3), rotation=np.eye(3))


# Small white spheres that glow (no light reaches the scene) on a black ground, seen by two cameras.
SPHERES = np.array(
    [[0.0, 0.0, 0.0], [0.06, 0.035, 0.0], [-0.07, -0.04, 0.01], [0.05, -0.045, 0.02], [-0.03, 0.05, 0.0]]
)
RADIUS = 0.003


def scene_xml() -> str:
    x, y = look_at(EYE, np.zeros(3))[:, 0], look_at(EYE, np.zeros(3))[:, 1]
    spheres = "".join(
        f'<geom type="sphere" size="{RADIUS}" pos="{p[0]} {p[1]} {p[2]}" material="glow"/>' for p in SPHERES
    )
    return f"""
    <mujoco>
      <visual><headlight ambient="0 0 0" diffuse="0 0 0" specular="0 0 0"/></visual>
      <asset><material name="glow" rgba="1 1 1 1" emission="1" specular="0" shininess="0"/></asset>
      <worldbody>
        {spheres}
        <camera name="down" pos="0 0 0.3" xyaxes="1 0 0 0 1 0" fovy="45"/>
        <camera name="tilted" pos="{EYE[0]} {EYE[1]} {EYE[2]}" xyaxes="{x[0]} {x[1]} {x[2]} {y[0]} {y[1]} {y[2]}"
                fovy="55"/>
      </worldbody>
    </mujoco>"""


@pytest.fixture(scope="module")
def rendered() -> tuple[mujoco.MjModel, mujoco.MjData, mujoco.Renderer]:
    model = mujoco.MjModel.from_xml_string(scene_xml())
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    try:
        renderer = mujoco.Renderer(model, H, W)
    except Exception as error:  # no OpenGL context on this machine
        pytest.skip(f"cannot create a mujoco.Renderer: {error}")
    yield model, data, renderer
    renderer.close()


def blob_centroid(grey: np.ndarray, near: np.ndarray, half_window: int = 8) -> np.ndarray:
    """Brightness-weighted centroid (u, v) of the blob around pixel coordinates `near`, pixel centres at +0.5."""
    j0, i0 = int(near[0]) - half_window, int(near[1]) - half_window
    window = grey[i0 : i0 + 2 * half_window + 1, j0 : j0 + 2 * half_window + 1].astype(float)
    v, u = np.mgrid[i0 : i0 + window.shape[0], j0 : j0 + window.shape[1]] + 0.5
    return np.array([(window * u).sum(), (window * v).sum()]) / window.sum()


@pytest.mark.parametrize("name", ["down", "tilted"])
def test_projection_matches_mujoco_render(rendered, name: str) -> None:
    model, data, renderer = rendered
    camera = PinholeCamera.from_mujoco(model, data, name, width=W, height=H)
    renderer.update_scene(data, camera=name)
    grey = renderer.render().mean(axis=2)
    projected = camera.project(SPHERES)
    assert np.all((projected > 10) & (projected < [W - 10, H - 10]))  # every sphere well inside the frame
    assert (grey > 0).sum() < 0.05 * grey.size  # black ground: only the spheres are lit
    found = np.array([blob_centroid(grey, p) for p in projected])
    # A quarter pixel, tight enough to catch a half-pixel slip of the pixel-centre convention.
    np.testing.assert_allclose(found, projected, atol=0.25)
    on_ground = np.isclose(SPHERES[:, 2], 0.0)
    back = camera.to_plane(found[on_ground], 0.0)
    np.testing.assert_allclose(back, SPHERES[on_ground], atol=0.25e-3 * camera.mm_per_px(0.0))


def test_from_mujoco_reads_the_camera_pose(rendered) -> None:
    model, data, _ = rendered
    tilted = PinholeCamera.from_mujoco(model, data, "tilted", width=W, height=H)
    np.testing.assert_allclose(tilted.position, EYE, atol=1e-12)
    np.testing.assert_allclose(tilted.rotation, TILTED.rotation, atol=1e-9)
    assert tilted.fovy_deg == pytest.approx(55.0)
    by_id = PinholeCamera.from_mujoco(model, data, model.camera("down").id, width=W, height=H)
    np.testing.assert_allclose(by_id.rotation, np.eye(3), atol=1e-12)
    with pytest.raises(ValueError):
        PinholeCamera.from_mujoco(model, data, model.ncam, width=W, height=H)
