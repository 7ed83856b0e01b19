"""make_video: a run's log in, a video of the run out.

Frames are taken at t = start, start + 1/fps, ... up to the end (the log's last plant state,
or end_s): floor((end - start) fps) + 1 of them. Each shows the robot posed from the last
/plant/state at or before its time, in a Scene of the log's terrain, seen by a CameraTrack,
with the Overlay of that time (timeline.py, scene.py, camera.py, overlays.py).
"""
from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Callable

import numpy as np

from ismpc.fmus.common.errors import IsmpcError
from ismpc.orchestrator.log.mcap_log import read_log
from ismpc.orchestrator.video.camera import CAMERAS, CameraTrack
from ismpc.orchestrator.video.encode import VideoWriter, ffmpeg_available
from ismpc.orchestrator.video.overlays import TRAIL_S, Overlay
from ismpc.orchestrator.video.scene import Scene
from ismpc.orchestrator.video.timeline import Timeline

DEFAULT_FPS = 25.0
DEFAULT_SIZE = (640, 480)
COM_TRACK_EVERY = 5        # the CoM's ground track: every 5th logged point


class VideoError(IsmpcError):
    """A video cannot be made from this log with these arguments (the message says why)."""


class NothingToShow(VideoError):
    """The log holds no state to show (no /plant/state nor /mpc/output)."""


def _stderr(note: str) -> None:
    print(note, file=sys.stderr)


def frame_times(start_s: float, end_s: float, fps: float) -> np.ndarray:
    """The frame times: start_s + k / fps for k = 0 .. floor((end_s - start_s) fps)."""
    n = int(math.floor((end_s - start_s) * fps + 1e-6)) + 1
    return start_s + np.arange(n) / fps


class Renderer:
    """Frames of one run: its scene, camera track and overlays (see make_video)."""

    def __init__(self, timeline: Timeline, camera: str = "follow", size=DEFAULT_SIZE):
        self.timeline = timeline
        self.width, self.height = size
        com_t, com = timeline.com_track()
        xy = com[:, :2] if len(com) else np.zeros((1, 2))
        ground = ((float(xy[:, 0].min()), float(xy[:, 0].max())), (float(xy[:, 1].min()), float(xy[:, 1].max())))
        self.scene = Scene(timeline.robot if timeline.has_robot else None, timeline.terrain, ground)
        spec = self.scene.spec
        if spec is None and timeline.robot:
            from ismpc.robots import load_robot

            spec = load_robot(timeline.robot)
        robot_height_m = spec.head_height_m if spec is not None else 1.4
        self.track = CameraTrack(camera, com_t, com, *timeline.headings(), robot_height_m, self.width, self.height)
        self._com_t, self._com_ground = com_t, _on_ground(com, timeline)
        self.overlay = Overlay(self.width, self.height, timeline.foot_size_m, timeline.name, robot_height_m)

    def frame(self, t_s: float) -> np.ndarray:
        """The frame (h, w, 3) uint8 at t_s."""
        state = self.timeline.at(t_s)
        self.scene.pose(state.base_position_m, state.base_quat_xyzw, state.joints_rad)
        camera = self.track.at(t_s)
        rgb, seg = self.scene.render(camera)
        n = int(np.searchsorted(self._com_t, t_s + 1e-9))
        trails = {"zmp": self.timeline.trail(("/mpc/output", "zmp_m"), t_s, TRAIL_S),
                  "com": np.r_[self._com_ground[:n:COM_TRACK_EVERY], self._com_ground[max(n - 1, 0):n]]}
        return self.overlay.draw(rgb, seg, self.scene.robot_id, camera, state, self.timeline.terrain, trails)

    def close(self) -> None:
        self.scene.close()


def _on_ground(points: np.ndarray, timeline: Timeline) -> np.ndarray:
    """CoM points dropped onto the ground under them (the terrain's surface; z = 0 off it)."""
    from ismpc.orchestrator.plant.world import ground_height_m

    out = np.array(points, float).reshape(-1, 3)
    for p in out:
        z = ground_height_m(timeline.terrain, p[0], p[1])
        p[2] = (z if z is not None else 0.0) + 0.003
    return out


def make_video(log_path: str | Path, out_path: str | Path | None = None, fps: float = DEFAULT_FPS,
               camera: str = "follow", size: tuple[int, int] = DEFAULT_SIZE, start_s: float | None = None,
               end_s: float | None = None, recover: bool = False,
               on_note: Callable[[str], None] = _stderr,
               on_progress: Callable[[int, int], None] | None = None) -> Path:
    """Render the run of a log to out_path (default: video.mp4 beside the log; .mp4 or .gif) and
    return the path written; an MP4 becomes a GIF when ffmpeg is missing (a note says so).

    Raises LogError for a missing or invalid log, VideoError when it holds nothing to show or the
    arguments do not fit it.
    """
    log_path = Path(log_path)
    out = Path(out_path) if out_path is not None else log_path.parent / "video.mp4"
    if camera not in CAMERAS:
        raise VideoError(f"unknown camera {camera!r}; choose one of {', '.join(CAMERAS)}")
    if not fps > 0:
        raise VideoError(f"fps must be positive, got {fps!r}")
    width, height = size
    if width < 16 or height < 16:
        raise VideoError(f"the frame size {width}x{height} is too small (at least 16x16)")
    if out.suffix.lower() not in (".mp4", ".gif"):
        raise VideoError(f"{out}: give a .mp4 or .gif file")
    if out.suffix.lower() == ".mp4" and (width % 2 or height % 2):
        raise VideoError(f"an MP4 needs an even width and height, got {width}x{height}")
    if out.suffix.lower() == ".mp4" and not ffmpeg_available():
        out = out.with_suffix(".gif")
        on_note(f"imageio-ffmpeg (ffmpeg) is not available: writing a GIF instead, {out}")
    timeline = Timeline(read_log(log_path, recover=recover))
    if timeline.empty:
        raise NothingToShow(f"{log_path}: no /plant/state nor /mpc/output messages, nothing to show")
    start = timeline.start_s if start_s is None else float(start_s)
    end = timeline.end_s if end_s is None else min(float(end_s), timeline.end_s)
    if not end >= start:
        raise VideoError(f"nothing between start {start} s and end {end} s (the run lasts {timeline.end_s} s)")
    if not timeline.has_robot:
        on_note(f"{log_path}: no base pose and joints in /plant/state (the model plant?): "
                "the video shows the terrain and the overlays only")
    times = frame_times(start, end, fps)
    renderer = Renderer(timeline, camera, (width, height))
    try:
        with VideoWriter(out, fps, (width, height)) as video:
            for k, t_s in enumerate(times):
                video.append(renderer.frame(float(t_s)))
                if on_progress is not None:
                    on_progress(k + 1, len(times))
    except BaseException:
        out.unlink(missing_ok=True)     # no half-written video
        raise
    finally:
        renderer.close()
    return out
