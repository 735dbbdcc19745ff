"""Effective mass of an arm in its end effector's search plane: the bi-spiral's M_p, M_h (paper 002, eq. 6).

M = m_m + (1/2π)∮ 1/(u(φ)ᵀ Λ_v⁻¹ u(φ)) dφ with Λ_v⁻¹ = J_v M(q)⁻¹ J_vᵀ and u = (cos φ, sin φ, 0) in the end
effector frame: the mass the arm presents to a push along u, averaged over the directions a spiral moves in.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np


def translational_inverse_inertia(
    model: mujoco.MjModel, data: mujoco.MjData, *, site: int, dofs: np.ndarray, out: np.ndarray | None = None
) -> np.ndarray:
    """Λ_v⁻¹ = J_v M(q)⁻¹ J_vᵀ (3x3, world coordinates) at `site`, counting only the joints in `dofs`.

    Λ_v⁻¹ maps a force on the site to the site's acceleration at rest (a = Λ_v⁻¹ F). It is read from the
    state in `data`: the caller must have run `mujoco.mj_forward` (`mj_fwdPosition` is enough) at the posture,
    so that the kinematics and the factorised inertia (which includes joint armature) are current.

    `dofs` (indices into the nv degrees of freedom) keeps one arm's Jacobian columns and zeroes the rest, so
    two arms in one model are treated separately. This gives J_S (M⁻¹)_SS J_Sᵀ; it is exactly the arm-alone
    value J_S (M_SS)⁻¹ J_Sᵀ when the arms are independent chains (no shared moving base), because M is then
    block-diagonal between them and (M⁻¹)_SS = (M_SS)⁻¹.
    """
    dofs = np.asarray(dofs, dtype=np.intp)
    if dofs.ndim != 1 or np.any((dofs < 0) | (dofs >= model.nv)):
        raise ValueError(f"dofs must be a 1-D array of indices in [0, {model.nv}), got {dofs!r}")
    jacobian = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacobian, None, site)
    kept = np.zeros((3, model.nv))
    kept[:, dofs] = jacobian[:, dofs]
    jacobian_minv = np.empty_like(kept)
    mujoco.mj_solveM(model, data, jacobian_minv, kept)  # rows of M⁻¹ J_vᵀ, i.e. J_v M⁻¹ (M is symmetric)
    if out is None:
        out = np.empty((3, 3))
    np.matmul(jacobian_minv, kept.T, out=out)
    out[...] = 0.5 * (out + out.T)  # symmetric in exact arithmetic; remove the rounding asymmetry
    return out


def _plane_block(inverse_inertia_world: np.ndarray, frame_xmat: np.ndarray) -> np.ndarray:
    """The 2x2 block of Rᵀ A R on the frame's x-y plane."""
    rotation = np.asarray(frame_xmat, dtype=float).reshape(3, 3)
    local = rotation.T @ np.asarray(inverse_inertia_world, dtype=float) @ rotation
    return local[:2, :2]


def belt_effective_mass(
    inverse_inertia_world: np.ndarray, frame_xmat: np.ndarray, *, object_mass_kg: float = 0.0
) -> float:
    """(1/2π)∮ dφ / (uᵀ A u) over the unit circle u = R·(cos φ, sin φ, 0), plus `object_mass_kg`.

    A is Λ_v⁻¹ in world coordinates (`translational_inverse_inertia`), R = `frame_xmat` the end effector
    frame in the world (3x3 or MuJoCo's flat 9). With B the frame-plane block of Rᵀ A R the integral is
    exactly 1/√det B, which is used here (`belt_effective_mass_quadrature` is the numeric check).

    The paper adds the held workpiece's mass m_m because its robot model excludes the object. In pih the
    workpiece is a rigid child of the flange, so M(q) already includes it: callers pass 0 (the default)
    unless the object really is missing from the model.
    """
    block = _plane_block(inverse_inertia_world, frame_xmat)
    det = block[0, 0] * block[1, 1] - block[0, 1] * block[1, 0]
    if not (block[0, 0] > 0 and det > 0):
        raise ValueError(f"the inverse inertia is not positive definite on the frame's x-y plane (block {block})")
    return 1.0 / math.sqrt(det) + object_mass_kg


def belt_effective_mass_quadrature(
    inverse_inertia_world: np.ndarray, frame_xmat: np.ndarray, *, samples: int = 2000, object_mass_kg: float = 0.0
) -> float:
    """`belt_effective_mass` by the periodic trapezoid rule over `samples` directions (for checking)."""
    phi = 2 * math.pi * np.arange(samples) / samples
    directions = np.stack((np.cos(phi), np.sin(phi)))
    block = _plane_block(inverse_inertia_world, frame_xmat)
    inverse_mass = np.einsum("in,ij,jn->n", directions, block, directions)
    return float(np.mean(1.0 / inverse_mass)) + object_mass_kg
