"""`ismpc video LOG`: a video of a run from its log (MP4, or GIF), rendered headless.

Exit codes: 0 video written; 1 the log holds nothing to show; 2 the file is missing or not a
valid MCAP log, or an argument is invalid.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give the frame size as WIDTHxHEIGHT, e.g. 640x480")
    return width, height


CAMERAS = ("follow", "side", "front")   # ismpc.orchestrator.video.camera.CAMERAS (not imported: PyBullet)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("log", type=Path, help="run log, e.g. runs/<name>/log.mcap")
    parser.add_argument("--out", type=Path, default=None,
                        help="video file, .mp4 or .gif (default: video.mp4 beside the log)")
    parser.add_argument("--fps", type=float, default=25.0, help="frames per second of simulated time (default 25)")
    parser.add_argument("--camera", choices=CAMERAS, default="follow",
                        help="follow (three-quarter view, default), side or front; each tracks the robot")
    parser.add_argument("--size", type=_size, default=(640, 480), metavar="WxH",
                        help="frame size in pixels (default 640x480; even numbers for an MP4)")
    parser.add_argument("--start", type=float, default=None, metavar="S", help="first frame's time (s)")
    parser.add_argument("--end", type=float, default=None, metavar="S", help="last frame's time at most (s)")
    parser.add_argument("--recover", action="store_true",
                        help="read a log whose writer was killed (no footer) up to its last complete chunk")


def run(args: argparse.Namespace) -> int:
    from ismpc.orchestrator.log.mcap_log import LogError
    from ismpc.orchestrator.video import NothingToShow, VideoError, make_video

    t0 = time.perf_counter()
    shown = [0]

    def progress(done: int, total: int) -> None:
        if done == total or done - shown[0] >= max(1, total // 10):
            shown[0] = done
            print(f"ismpc video: frame {done}/{total}", file=sys.stderr, flush=True)

    try:
        path = make_video(args.log, args.out, fps=args.fps, camera=args.camera, size=args.size,
                          start_s=args.start, end_s=args.end, recover=args.recover,
                          on_note=lambda note: print(f"ismpc video: {note}", file=sys.stderr),
                          on_progress=progress)
    except LogError as exc:
        print(f"ismpc video: {exc}", file=sys.stderr)
        return 2
    except VideoError as exc:
        print(f"ismpc video: {exc}", file=sys.stderr)
        return 1 if isinstance(exc, NothingToShow) else 2
    print(path)
    print(f"ismpc video: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0
