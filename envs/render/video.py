"""Frames to an animated GIF (Pillow) or an MP4 video (imageio-ffmpeg)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np


def write_video(
    frames: Sequence[np.ndarray] | np.ndarray, path: str | Path, fps: float = 10.0
) -> Path:
    """Write frames (each (H, W, 3) uint8) as an animated ``.gif`` or an ``.mp4`` video.

    GIFs are written with Pillow (no extra dependency; consecutive identical frames are merged
    by the GIF encoder, so a changing caption keeps one frame per step). MP4 needs the
    ``imageio-ffmpeg`` package (``pip install 'dronesearch[video]'``).

    :raises ValueError: no frames, an unknown suffix, or ``.mp4`` without imageio-ffmpeg.
    """
    import imageio.v3 as iio

    out = Path(path)
    if len(frames) == 0:
        raise ValueError("write_video needs at least one frame")
    if fps <= 0:
        raise ValueError(f"fps must be > 0, got {fps}")
    suffix = out.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"video path must end in .gif or .mp4, got {str(out)!r}")
    stack = np.stack([np.asarray(f, dtype=np.uint8) for f in frames])
    if suffix == ".mp4":
        try:
            import imageio_ffmpeg  # noqa: F401
        except ImportError:
            raise ValueError(
                f"writing {out.name} needs imageio-ffmpeg: `pip install 'dronesearch[video]'` "
                "(or `pip install imageio-ffmpeg`), or write a .gif instead"
            ) from None
        # H.264 wants sides divisible by 16; pad with white instead of letting ffmpeg rescale.
        _, h, w, _ = stack.shape
        ph, pw = -h % 16, -w % 16
        if ph or pw:
            stack = np.pad(stack, ((0, 0), (0, ph), (0, pw), (0, 0)), constant_values=255)
        out.parent.mkdir(parents=True, exist_ok=True)
        iio.imwrite(out, stack, plugin="FFMPEG", fps=fps)
        return out
    out.parent.mkdir(parents=True, exist_ok=True)
    iio.imwrite(out, stack, plugin="pillow", duration=round(1000.0 / fps), loop=0)
    return out
