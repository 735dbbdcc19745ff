"""Ground truth of how a round peg meets a plate with a hole: for rows and diagnosis, never for a strategy to
steer by (paper 001, II-B and II-D, Fig. 2).

Three facts about the pressed peg:
- where its lowest rim point is: over the hole (so the rim meets the hole's edge) or over the plate;
- the contact type of Fig. 2: one point, two points (two separate contact patches), or a surface (the end face
  lies flat on the plate: MuJoCo gives a flat cylinder face one contact point, so flatness is read from the
  geometry, not from the contacts);
- whether the circle the peg's axis sweeps while it pivots about the (virtual) contact point passes within
  the clearance of the hole axis: CaR's condition for the peg to find the hole by turning (II-B, Fig. 3).
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
from scipy.cluster.hierarchy import fcluster, linkage

from pih.sim.facts import SceneFacts

MM = 1e-3
PATCH_GAP_M = 1e-3  # contacts closer than this (in the plane) belong to one patch: a patch spans ~0.1 mm
SURFACE_SPAN_M = 5e-6  # an end face whose rim spans less height than this is flat on the plate: a contact's
# compliance at 10 N (a few µm in MuJoCo's soft contact, ~1 µm Hertz for steel) takes up the rest


def peg_contact_state(
    model: mujoco.MjModel, data: mujoco.MjData, facts: SceneFacts, *, peg_geom: str = "peg", tip_site: str = "tip"
) -> dict[str, Any]:
    """The pressed peg's contact state now, in mm in the hole's frame (hole axis at x = y = 0).

    Keys: `rim_landed` ("hole" or "plate", None for a face flat on the plate), `lowest_rim_xy_mm`, `contact_type`
    ("none", "single point", "two points", "surface"), `contact_xy_mm` (the normal-force-weighted centroid of
    the contacts: the virtual contact point of II-D), `axis_xy_mm` (the peg axis at the contact's height),
    `pivot_radius_mm` (axis to the contact point),
    `pivot_miss_mm` (how far the pivot circle passes from the hole axis) and `pivot_within_clearance`.
    """
    peg = model.geom(peg_geom).id
    radius = float(model.geom_size[peg][0])
    tip = data.site_xpos[model.site(tip_site).id].copy()
    axis = data.geom_xmat[peg].reshape(3, 3)[:, 2].copy()  # the cylinder's axis, from the tip toward the top
    state: dict[str, Any] = {"rim_landed": None, "lowest_rim_xy_mm": None}
    flat = 2 * radius * float(np.hypot(*axis[:2])) < SURFACE_SPAN_M
    down = np.array([0.0, 0.0, -1.0])
    across = down - (down @ axis) * axis  # the direction in the end face that points most downward
    if not flat:
        lowest = tip + radius * across / np.linalg.norm(across)
        state["rim_landed"] = "hole" if math.hypot(*lowest[:2]) < facts.hole_radius_m else "plate"
        state["lowest_rim_xy_mm"] = [float(v / MM) for v in lowest[:2]]

    points, forces = _peg_contacts(model, data, peg)
    patches = _patch_count(points[:, :2])
    kinds = {0: "none", 1: "single point", 2: "two points"}
    state["contact_type"] = "surface" if flat and patches else kinds.get(patches, "surface")
    state.update(
        contact_xy_mm=None, axis_xy_mm=None, pivot_radius_mm=None, pivot_miss_mm=None, pivot_within_clearance=None
    )
    if len(points):
        weights = forces if forces.sum() > 0 else np.ones(len(forces))
        centroid = (points * weights[:, None]).sum(axis=0) / weights.sum()
        axis_point = tip + axis * (centroid[2] - tip[2]) / axis[2]  # the peg axis at the contact's height
        pivot_radius = float(np.hypot(*(axis_point[:2] - centroid[:2])))
        miss = abs(float(np.hypot(*centroid[:2])) - pivot_radius)
        state.update(
            contact_xy_mm=[float(v / MM) for v in centroid[:2]],
            axis_xy_mm=[float(v / MM) for v in axis_point[:2]],
            pivot_radius_mm=pivot_radius / MM,
            pivot_miss_mm=miss / MM,
            pivot_within_clearance=bool(miss <= facts.success_radius_m),
        )
    return state


def _peg_contacts(model: mujoco.MjModel, data: mujoco.MjData, peg: int) -> tuple[np.ndarray, np.ndarray]:
    """Positions (n, 3) and normal forces (n,) of the peg's active contacts."""
    points, forces = [], []
    wrench = np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        if peg not in (contact.geom1, contact.geom2) or contact.dist > contact.includemargin:
            continue
        mujoco.mj_contactForce(model, data, i, wrench)
        points.append(contact.pos.copy())
        forces.append(max(0.0, float(wrench[0])))
    return np.array(points).reshape(-1, 3), np.array(forces)


def _patch_count(xy: np.ndarray) -> int:
    """How many separate patches the contact points form: single linkage at PATCH_GAP_M."""
    if len(xy) < 2:
        return len(xy)
    return int(fcluster(linkage(xy, method="single"), t=PATCH_GAP_M, criterion="distance").max())
