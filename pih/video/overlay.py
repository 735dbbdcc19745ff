"""Text drawn onto video frames: lines in a box at the top left, white on a darkened band.

The glyphs are rasterised by matplotlib's FreeType wrapper (`matplotlib.ft2font`, what its Agg backend draws
text with) in DejaVu Sans Mono, the font matplotlib ships, so no OpenCV and no system font is needed, and the
digits keep their places from frame to frame.
"""

from __future__ import annotations

from functools import cache, lru_cache
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib import ft2font

FONT = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSansMono.ttf"
PAD_PX = 6
DIM = 0.45  # what is left of the frame's brightness behind the text


@cache
def _font(size_px: int) -> ft2font.FT2Font:
    font = ft2font.FT2Font(str(FONT))
    font.set_size(size_px, 72)  # points at 72 dpi: pixels
    return font


@lru_cache(maxsize=64)  # a caption is the same on every frame
def text_mask(text: str, size_px: int) -> np.ndarray:
    """Coverage (0-1) of `text` in a band one line high: ascent above the baseline, descent below, so lines of any
    text stack evenly. Read only: the array is shared."""
    font = _font(size_px)
    font.clear()
    font.set_text(text, 0.0, flags=ft2font.LoadFlags.FORCE_AUTOHINT)
    font.draw_glyphs_to_bitmap(antialiased=True)
    glyphs = np.asarray(font.get_image(), dtype=np.float32) / 255.0
    ascent, descent = round(font.ascender * size_px / font.units_per_EM), round(-font.descender * size_px /
                                                                                 font.units_per_EM)  # fmt: skip
    band = np.zeros((ascent + descent, glyphs.shape[1]), dtype=np.float32)
    below = round(font.get_descent() / 64)  # the bitmap reaches this far below the baseline
    top = ascent + below - glyphs.shape[0]
    rows = slice(max(0, top), min(band.shape[0], top + glyphs.shape[0]))
    band[rows] = glyphs[rows.start - top : rows.stop - top]
    band.flags.writeable = False
    return band


def draw_lines(image: np.ndarray, lines: list[str], *, size_px: int) -> np.ndarray:
    """`image` (H × W × 3, uint8) with `lines` written at its top left; a new array, the input untouched."""
    out = image.copy()
    masks = [text_mask(line, size_px) for line in lines if line]
    if not masks:
        return out
    height = sum(m.shape[0] for m in masks) + PAD_PX * (len(masks) + 1)
    width = max(m.shape[1] for m in masks) + 2 * PAD_PX
    box = out[:height, :width].astype(np.float32) * DIM  # clipped to the frame by the slice
    y = PAD_PX
    for mask in masks:
        rows, cols = min(mask.shape[0], box.shape[0] - y), min(mask.shape[1], box.shape[1] - PAD_PX)
        if rows <= 0 or cols <= 0:
            break
        cover = mask[:rows, :cols, None]
        region = box[y : y + rows, PAD_PX : PAD_PX + cols]
        region[:] = region * (1.0 - cover) + 255.0 * cover
        y += mask.shape[0] + PAD_PX
    out[:height, :width] = np.clip(np.rint(box), 0, 255).astype(np.uint8)
    return out
