"""Apply a PhysicsSpec to an MjSpec: solver options and the contact parameters of contact geoms."""

from __future__ import annotations

import mujoco

from pih.config import PhysicsSpec

_INTEGRATORS = {
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}
_CONES = {"elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC, "pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL}
_SOLVERS = {
    "newton": mujoco.mjtSolver.mjSOL_NEWTON,
    "cg": mujoco.mjtSolver.mjSOL_CG,
    "pgs": mujoco.mjtSolver.mjSOL_PGS,
}


def apply_options(spec: mujoco.MjSpec, physics: PhysicsSpec) -> None:
    """Timestep, integrator, friction cone, solver and collision flags."""
    opt = spec.option
    opt.timestep = physics.timestep_s
    opt.integrator = _INTEGRATORS[physics.integrator]
    opt.cone = _CONES[physics.cone]
    opt.impratio = physics.impratio
    opt.solver = _SOLVERS[physics.solver]
    opt.iterations = physics.iterations
    opt.tolerance = physics.tolerance
    multiccd = int(mujoco.mjtDisableBit.mjDSBL_MULTICCD)  # on by default in mujoco 4
    opt.disableflags = opt.disableflags & ~multiccd if physics.multiccd else opt.disableflags | multiccd


def set_contact(geom: mujoco.MjsGeom, physics: PhysicsSpec, *, friction: float, margin_m: float = 0.0) -> None:
    """Solver reference/impedance from the preset, sliding friction, and an optional contact margin."""
    geom.solref = list(physics.solref)
    geom.solimp = [*physics.solimp, 0.5, 2.0]
    geom.friction = [friction, 0.005, 0.0001]
    geom.condim = 3
    geom.margin = margin_m
    geom.gap = 0.0
