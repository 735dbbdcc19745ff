"""Λ_v⁻¹ = J_v M⁻¹ J_vᵀ against the simulated response to a force, and the belt average against quadrature."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from pih.sim.effective_mass import (
    belt_effective_mass,
    belt_effective_mass_quadrature,
    translational_inverse_inertia,
)

AXES = ((0, 0, 1), (0, 1, 0), (0, 1, 0), (1, 0, 0))
MASSES_KG = (2.0, 1.5, 1.0, 0.5)
LINK_M = 0.3
POSTURE_RAD = (0.3, -0.7, 1.1, 0.4)


def _add_arm(spec: mujoco.MjSpec, prefix: str, base_m: tuple[float, float, float]) -> None:
    """A chain of capsules along the parent's x, hinged about `AXES`, with a site at the tip."""
    parent = spec.worldbody.add_body(name=f"{prefix}base", pos=base_m)
    for i, (axis, mass) in enumerate(zip(AXES, MASSES_KG, strict=True)):
        body = parent.add_body(name=f"{prefix}link{i}", pos=(LINK_M if i else 0.0, 0.0, 0.0))
        body.add_joint(name=f"{prefix}joint{i}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=axis)
        body.add_geom(
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=(0.0, 0.0, 0.0, LINK_M, 0.0, 0.0),
            size=(0.03, 0.0, 0.0),
            mass=mass,
            contype=0,
            conaffinity=0,
        )
        parent = body
    parent.add_site(name=f"{prefix}tip", pos=(LINK_M, 0.02, -0.01))


def _model(*prefixes: str) -> tuple[mujoco.MjModel, mujoco.MjData]:
    spec = mujoco.MjSpec()
    spec.option.gravity = (0.0, 0.0, 0.0)
    for i, prefix in enumerate(prefixes):
        _add_arm(spec, prefix, (0.0, 1.5 * i, 0.0))
    model = spec.compile()
    data = mujoco.MjData(model)
    for prefix in prefixes:
        for i, angle in enumerate(POSTURE_RAD):
            data.qpos[model.joint(f"{prefix}joint{i}").qposadr[0]] = angle
    mujoco.mj_forward(model, data)
    return model, data


def _arm_dofs(model: mujoco.MjModel, prefix: str) -> np.ndarray:
    return np.array([model.joint(f"{prefix}joint{i}").dofadr[0] for i in range(len(AXES))])


def _jacobian(model: mujoco.MjModel, data: mujoco.MjData, site: int) -> np.ndarray:
    jacobian = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacobian, None, site)
    return jacobian


def test_site_acceleration_under_a_force_is_the_inverse_inertia_times_the_force() -> None:
    model, data = _model("a_")
    site = model.site("a_tip").id
    inverse_inertia = translational_inverse_inertia(model, data, site=site, dofs=_arm_dofs(model, "a_"))
    jacobian = _jacobian(model, data, site)
    assert np.linalg.matrix_rank(jacobian) == 3  # the posture is not singular
    forces = np.array([[1.0, 0.0, 0.0], [0.3, -2.0, 0.5], [-0.4, 0.7, 1.5]])
    body = model.site_bodyid[site]
    for force in forces:
        # At zero velocity a = J q̈ exactly (the J̇ q̇ term vanishes); the force goes in as a body wrench.
        data.xfrc_applied[body, :3] = force
        data.xfrc_applied[body, 3:] = np.cross(data.site_xpos[site] - data.xipos[body], force)
        mujoco.mj_forward(model, data)
        acceleration = jacobian @ data.qacc
        np.testing.assert_allclose(acceleration, inverse_inertia @ force, rtol=1e-6, atol=1e-12)
        np.testing.assert_allclose(np.linalg.solve(inverse_inertia, acceleration), force, rtol=1e-6, atol=1e-12)
    data.xfrc_applied[:] = 0.0
    data.qfrc_applied[:] = jacobian.T @ forces[1]
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(jacobian @ data.qacc, inverse_inertia @ forces[1], rtol=1e-6)


def test_inverse_inertia_matches_the_dense_mass_matrix() -> None:
    model, data = _model("a_")
    site = model.site("a_tip").id
    inverse_inertia = translational_inverse_inertia(model, data, site=site, dofs=_arm_dofs(model, "a_"))
    mass_matrix = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, mass_matrix)
    jacobian = _jacobian(model, data, site)
    np.testing.assert_allclose(inverse_inertia, jacobian @ np.linalg.solve(mass_matrix, jacobian.T), rtol=1e-10)
    out = np.empty((3, 3))
    assert translational_inverse_inertia(model, data, site=site, dofs=_arm_dofs(model, "a_"), out=out) is out
    np.testing.assert_array_equal(out, inverse_inertia)


def test_restricting_dofs_to_one_arm_equals_the_model_with_that_arm_alone() -> None:
    both, both_data = _model("a_", "b_")
    alone, alone_data = _model("b_")
    expected = translational_inverse_inertia(
        alone, alone_data, site=alone.site("b_tip").id, dofs=_arm_dofs(alone, "b_")
    )
    site = both.site("b_tip").id
    np.testing.assert_allclose(
        translational_inverse_inertia(both, both_data, site=site, dofs=_arm_dofs(both, "b_")), expected, rtol=1e-12
    )
    other_arm = translational_inverse_inertia(both, both_data, site=site, dofs=_arm_dofs(both, "a_"))
    np.testing.assert_array_equal(other_arm, np.zeros((3, 3)))


def test_bad_dofs_are_refused() -> None:
    model, data = _model("a_")
    with pytest.raises(ValueError, match="dofs"):
        translational_inverse_inertia(model, data, site=0, dofs=np.array([0, model.nv]))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_belt_closed_form_equals_quadrature(seed: int) -> None:
    rng = np.random.default_rng(seed)
    root = rng.normal(size=(3, 3))
    inverse_inertia = root @ root.T + 0.1 * np.eye(3)
    rotation = Rotation.random(random_state=rng).as_matrix()
    closed = belt_effective_mass(inverse_inertia, rotation)
    assert closed == pytest.approx(belt_effective_mass_quadrature(inverse_inertia, rotation, samples=2000), rel=1e-9)
    assert belt_effective_mass(inverse_inertia, rotation.ravel(), object_mass_kg=0.25) == pytest.approx(closed + 0.25)


def test_belt_of_an_isotropic_inertia_is_its_mass() -> None:
    rotation = Rotation.from_euler("xyz", [0.3, -1.2, 2.0]).as_matrix()
    assert belt_effective_mass(np.eye(3) / 3.7, rotation) == pytest.approx(3.7, rel=1e-12)


def test_belt_of_the_simulated_arm_lies_between_its_extreme_directional_masses() -> None:
    model, data = _model("a_")
    site = model.site("a_tip").id
    inverse_inertia = translational_inverse_inertia(model, data, site=site, dofs=_arm_dofs(model, "a_"))
    frame = data.site_xmat[site]
    block = (frame.reshape(3, 3).T @ inverse_inertia @ frame.reshape(3, 3))[:2, :2]
    lightest, heaviest = 1 / np.linalg.eigvalsh(block)[::-1]
    assert lightest < belt_effective_mass(inverse_inertia, frame) < heaviest
    assert belt_effective_mass(inverse_inertia, frame) == pytest.approx(
        belt_effective_mass_quadrature(inverse_inertia, frame, samples=2000), rel=1e-9
    )
