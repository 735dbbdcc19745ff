"""Frames to an MP4 a browser plays: H.264 (libx264), yuv420p, even frame sides, the index at the front (faststart).

Encoded by the ffmpeg binary imageio-ffmpeg carries (the `video` extra), fed the frames through a pipe as they are
rendered, in one thread so a worker of a process pool keeps to its core; written to a temporary file (faststart
rewrites it once it is complete) and returned as bytes, the way every artifact leaves a trial.
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterable
from pathlib import Path

import numpy as np

CRF = 23  # x264's default quality: small files, the peg's edges sharp
OUTPUT = ["-crf", str(CRF), "-preset", "veryfast", "-threads", "1", "-movflags", "+faststart"]


def encode_mp4(frames: Iterable[np.ndarray], *, fps: int, size: tuple[int, int]) -> tuple[bytes, int]:
    """The MP4 of `frames` (each H × W × 3 uint8, `size` = (W, H), both even) at `fps`, and how many were written."""
    import imageio_ffmpeg

    width, height = size
    if width % 2 or height % 2:
        raise ValueError(f"frame size {width}x{height}: yuv420p needs even sides")
    with tempfile.TemporaryDirectory(prefix="pih-video-") as folder:
        path = Path(folder) / "video.mp4"
        writer = imageio_ffmpeg.write_frames(str(path), size, fps=fps, codec="libx264", pix_fmt_in="rgb24",
                                             pix_fmt_out="yuv420p", quality=None, macro_block_size=2,
                                             ffmpeg_log_level="error", output_params=list(OUTPUT))  # fmt: skip
        writer.send(None)
        count = 0
        try:
            for frame in frames:
                if frame.shape != (height, width, 3) or frame.dtype != np.uint8:
                    raise ValueError(f"a frame of {frame.shape} {frame.dtype}, not ({height}, {width}, 3) uint8")
                writer.send(np.ascontiguousarray(frame))
                count += 1
        finally:
            writer.close()
        return path.read_bytes(), count
