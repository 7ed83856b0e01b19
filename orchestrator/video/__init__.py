"""Videos of a run from its log alone, rendered headless (`ismpc video`, `ismpc run --video`).

- timeline.py  the log as the state at any time: base pose and joints, CoM, ZMP, CoP, the plan
               and the footsteps taken, pushes acting, the fall
- scene.py     a PyBullet client of its own (DIRECT) with the scenario's terrain and the robot,
               posed from the log and rendered by the CPU TinyRenderer (no display needed)
- camera.py    the camera tracks (follow, side, front) and the view and projection matrices
- overlays.py  what tells the gait, drawn with PIL over each frame: footsteps planned, taken and
               adapted, the MPC's ZMP and CoM, the measured CoP, a push arrow, time and phase,
               the FALL marker
- encode.py    MP4 through imageio's ffmpeg (imageio-ffmpeg), GIF (PIL) as the fallback
- render.py    make_video: a log in, a video file out

May import ismpc.fmus.common, ismpc.robots, orchestrator.log, orchestrator.quiet, and
orchestrator.plant.robot and orchestrator.plant.world (loading a robot and building a terrain in
a PyBullet client); never the controllers, the co-simulation or the runner: a video needs the
log only.
"""
from ismpc.orchestrator.video.render import CAMERAS, NothingToShow, VideoError, make_video

__all__ = ["CAMERAS", "NothingToShow", "VideoError", "make_video"]
