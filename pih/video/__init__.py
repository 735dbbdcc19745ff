"""Videos of trials: the trial's state captured at a fixed simulated-time interval, rendered offscreen once the
trial is over, with the simulated time and the wrist's force drawn on each frame, encoded as H.264 MP4.

The physics never sees any of it. While the trial runs, an observer of the rig (`capture.ObservedRig`) copies
out what a frame needs after the physics steps it is due at (positions, mocap poses, the force readings a trace
records): it reads the simulation and writes nothing into it, so the rig's watch, which turns any change made
outside the physics step into an `error` row, still holds. When the row is made, `render` replays the copies into
a rendering copy of the model and its own MjData (`mujoco.Renderer`, EGL or OSMesa), and `encode` pipes the
frames to ffmpeg (libx264, yuv420p, faststart): the `video` extra, imageio-ffmpeg, which carries its own
binary. A video is an artifact like a trace, `videos/trial-<i>-<label>.mp4` in the run directory.

This module imports neither mujoco nor the extra, so the runner and the CLI can check a campaign's videos early.
"""

from __future__ import annotations

import importlib.util

from pih.errors import InputError
from pih.rows import label_slug

INSTALL = 'pip install -e ".[video]"'


def video_name(trial: int, label: str) -> str:
    """The file a trial's video is written to in `videos/` (named as its trace is, `pih.store.trace_name`)."""
    return f"trial-{trial}-{label_slug(label)}.mp4"


def encoder_installed() -> bool:
    """Whether imageio-ffmpeg, the H.264 encoder (the `video` extra), can be imported."""
    try:
        return importlib.util.find_spec("imageio_ffmpeg") is not None
    except (ImportError, ValueError):  # a broken install, or a module set to None in sys.modules
        return False


def require_encoder(what: str) -> None:
    """An InputError naming the extra to install when imageio-ffmpeg (the H.264 encoder) is missing."""
    if not encoder_installed():
        raise InputError(f"{what} needs imageio-ffmpeg to encode the video, from the video extra: {INSTALL}")
