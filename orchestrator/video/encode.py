"""Writing frames to a video file: MP4 (H.264) through imageio's ffmpeg, GIF through PIL.

MP4 streams the frames to the ffmpeg binary that the imageio-ffmpeg package ships (no system
ffmpeg needed), H.264 in yuv420p, which every player decodes, so width and height must be even.
A GIF keeps its frames (palette images, a byte a pixel) until it closes; each frame gets its
own adaptive palette of GIF_COLOURS colours, without dithering (smaller files, steady colours).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

GIF_COLOURS = 128
MP4_QUALITY = 7          # imageio's 0-10 scale


def ffmpeg_available() -> bool:
    """Whether imageio-ffmpeg and its ffmpeg binary are there."""
    try:
        import imageio_ffmpeg

        imageio_ffmpeg.get_ffmpeg_exe()
        return True
    except Exception:
        return False


class VideoWriter:
    """`with VideoWriter(path, fps, (w, h)) as video: video.append(frame)`; the kind follows the
    suffix (.mp4, .gif)."""

    def __init__(self, path: str | Path, fps: float, size: tuple[int, int]):
        self.path = Path(path)
        self.fps = float(fps)
        self.size = tuple(size)
        self.count = 0
        self.kind = self.path.suffix.lower().lstrip(".")
        if self.kind not in ("mp4", "gif"):
            raise ValueError(f"{self.path}: a video is .mp4 or .gif")
        if self.kind == "mp4" and (self.size[0] % 2 or self.size[1] % 2):
            raise ValueError(f"an MP4 needs an even width and height, got {self.size[0]}x{self.size[1]}")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._frames: list[Image.Image] = []
        self._writer = None
        if self.kind == "mp4":
            import imageio.v2 as imageio

            self._writer = imageio.get_writer(
                self.path, format="FFMPEG", mode="I", fps=self.fps, codec="libx264", quality=MP4_QUALITY,
                pixelformat="yuv420p", macro_block_size=1, ffmpeg_log_level="error")

    def append(self, frame: np.ndarray) -> None:
        """Add one frame (h, w, 3) uint8."""
        if frame.shape[1::-1] != self.size:
            raise ValueError(f"frame of {frame.shape[1]}x{frame.shape[0]}, the video is {self.size[0]}x{self.size[1]}")
        if self._writer is not None:
            self._writer.append_data(frame)
        else:
            self._frames.append(Image.fromarray(frame).quantize(colors=GIF_COLOURS, dither=Image.Dither.NONE))
        self.count += 1

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        elif self._frames:
            self._frames[0].save(self.path, save_all=True, append_images=self._frames[1:], loop=0,
                                 duration=int(round(1000.0 / self.fps)), optimize=False, disposal=1)
            self._frames = []

    def __enter__(self) -> "VideoWriter":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close()
