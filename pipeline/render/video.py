"""H.264 MP4 from display frames via PyAV (libx264 ships inside the wheel)."""
from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import numpy as np

from pipeline.errors import RenderError
from pipeline.render.image import atomic_target


def write_mp4(path: Path, frames: list[np.ndarray], fps: float, crf: int = 18) -> Path:
    """Encode display frames as an H.264 (yuv420p) MP4 atomically and return ``path``.

    Parameters
    ----------
    path : Path
    frames : list of (h, w, 3) uint8
        sRGB display pixels, all the same size; odd sizes are cropped by one pixel because
        4:2:0 chroma needs even dimensions.
    fps : float
        Frames per second (the shot's ``framesPerSecond``).
    crf : int
        x264 constant rate factor (lower is better quality; 18 is visually lossless).
    """
    import av

    if not frames:
        raise RenderError("no frames to encode; render at least one frame", where=str(path))
    height, width = (frames[0].shape[0] // 2) * 2, (frames[0].shape[1] // 2) * 2
    if height == 0 or width == 0:
        raise RenderError("frames must be at least 2x2 pixels to encode H.264", where=str(path))
    rate = Fraction(fps).limit_denominator(1001)
    with atomic_target(path) as temp:
        with av.open(str(temp), mode="w", format="mp4") as container:
            stream = container.add_stream("libx264", rate=rate)
            stream.width, stream.height, stream.pix_fmt = width, height, "yuv420p"
            stream.options = {"crf": str(crf), "preset": "medium"}
            for pixels in frames:
                if pixels.shape[:2] != frames[0].shape[:2]:
                    raise RenderError("all frames of a movie must have the same size; re-render "
                                      "the shot at one resolution", where=str(path))
                frame = av.VideoFrame.from_ndarray(
                    np.ascontiguousarray(pixels[:height, :width]), format="rgb24")
                for packet in stream.encode(frame):
                    container.mux(packet)
            for packet in stream.encode():
                container.mux(packet)
    return Path(path)
