"""pih: randomized peg-in-hole search campaigns in MuJoCo, with tables beside the papers'."""

import os

# Cameras render offscreen (there is no display on a cluster node or CI runner). MuJoCo picks its OpenGL
# platform when it is first imported, so this must be set before any module imports mujoco; a user's own
# choice (MUJOCO_GL=osmesa) is kept.
os.environ.setdefault("MUJOCO_GL", "egl")

__version__ = "0.1.0"
