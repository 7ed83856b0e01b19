"""Videos from run logs (orchestrator/video, `ismpc video`, `ismpc run --video`).

One short PyBullet run (1 s, in-process controllers) feeds the tests of the real pipeline;
synthetic logs (orchestrator/log/synthetic.py) give known pushes and a fall. The reference
render tests/data/video_reference_hrp4.png is `python tests/test_video.py` (made by the
renderer; the silhouette test checks the same render against the robot's geometry).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import pytest
from PIL import Image

from ismpc.cli.main import main
from ismpc.fmus.common.terrain import Patch, Terrain
from ismpc.orchestrator.log import synthetic as syn
from ismpc.orchestrator.log.mcap_log import McapLog, read_log
from ismpc.orchestrator.video import NothingToShow, make_video
from ismpc.orchestrator.video import encode
from ismpc.orchestrator.video.camera import CAMERAS, Camera
from ismpc.orchestrator.video.overlays import PUSH_RGB, ZMP_RGB
from ismpc.orchestrator.video.render import Renderer, frame_times
from ismpc.orchestrator.video.scene import Scene
from ismpc.orchestrator.video.timeline import Timeline

REFERENCE = Path(__file__).parent / "data" / "video_reference_hrp4.png"
RUN_S = 1.0


@pytest.fixture(scope="module")
def physics_run(tmp_path_factory):
    """A 1 s HRP-4 walk in PyBullet through `ismpc run --video`: (summary, run folder)."""
    out = tmp_path_factory.mktemp("runs")
    code = main(["run", "--controllers", "inprocess", "--set", f"duration_s={RUN_S}", "--out", str(out),
                 "--no-plots", "--video", "--json"])
    assert code in (0, 1)      # a 1 s walk need not meet the default criteria
    summary = json.loads((out / "hrp4-walk-flat" / "summary.json").read_text())
    return summary, out / "hrp4-walk-flat"


def read_video(path: Path) -> list[np.ndarray]:
    with imageio.get_reader(path) as reader:
        return [np.asarray(frame) for frame in reader]


def test_run_video_makes_video_mp4_beside_the_log(physics_run):
    summary, run_dir = physics_run
    assert summary["status"] == "completed"
    frames = read_video(run_dir / "video.mp4")
    assert len(frames) == math.floor(RUN_S * 25) + 1           # default 25 fps, t = 0 .. 1 s
    assert all(f.shape == (480, 640, 3) and f.dtype == np.uint8 for f in frames)
    assert len({f.tobytes() for f in frames}) > 1               # the robot moves


def test_the_physics_run_log_has_the_foxglove_channels(physics_run):
    from mcap.reader import make_reader
    from mcap_doctor import doctor
    from mcap_protobuf.decoder import DecoderFactory

    _, run_dir = physics_run
    log = run_dir / "log.mcap"
    assert doctor(log) == []
    with open(log, "rb") as stream:
        summary = make_reader(stream).get_summary()
    counts = {c.topic: summary.statistics.channel_message_counts[i] for i, c in summary.channels.items()}
    n = counts["/plant/state"]
    assert n == round(RUN_S / 0.01) and counts["/tf"] == counts["/scene/gait"] == n
    assert counts["/robot_description"] == counts["/scene/terrain"] == 1
    assert counts["/scene/footsteps"] == counts["/planner/plan"]
    data = read_log(log)
    assert data["/run/info"][0][1]["terrain"] == {"patches": [], "ramps": [], "overhangs": []}
    with open(log, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        _, _, message, tf = next(reader.iter_decoded_messages(topics=["/tf"]))
    base = next(t for t in tf.transforms if t.child_frame_id == "base_link")
    t_s, state = data["/plant/state"][0]
    assert message.log_time == round(t_s * 1e9) and base.parent_frame_id == "world"
    assert [base.translation.x, base.translation.y, base.translation.z] == pytest.approx(state["base_position_m"])


def test_frame_count_size_and_decodable(physics_run, tmp_path):
    _, run_dir = physics_run
    path = make_video(run_dir / "log.mcap", tmp_path / "v.mp4", fps=10, size=(160, 120), camera="side")
    frames = read_video(path)
    assert len(frames) == 11 and all(f.shape == (120, 160, 3) for f in frames)
    with imageio.get_reader(path) as reader:
        meta = reader.get_meta_data()
    assert meta["fps"] == 10 and meta["codec"] == "h264"
    # a window of the run: frames at 0.5, 0.6, ..., 1.0 s
    path = make_video(run_dir / "log.mcap", tmp_path / "w.mp4", fps=10, size=(96, 72), start_s=0.5, end_s=1.0)
    assert len(read_video(path)) == 6


def test_gif_and_the_gif_fallback_without_ffmpeg(physics_run, tmp_path, monkeypatch):
    _, run_dir = physics_run
    gif = make_video(run_dir / "log.mcap", tmp_path / "v.gif", fps=5, size=(96, 72))
    with Image.open(gif) as image:
        assert image.n_frames == 6 and image.size == (96, 72)
    notes = []
    monkeypatch.setattr("ismpc.orchestrator.video.render.ffmpeg_available", lambda: False)
    path = make_video(run_dir / "log.mcap", tmp_path / "x.mp4", fps=5, size=(96, 72), on_note=notes.append)
    assert path == tmp_path / "x.gif" and path.is_file() and "GIF" in notes[0]


def test_frame_times():
    assert len(frame_times(0.0, 1.0, 25)) == 26
    assert frame_times(0.5, 0.99, 10).tolist() == pytest.approx([0.5, 0.6, 0.7, 0.8, 0.9])
    assert len(frame_times(0.0, 0.0, 10)) == 1


def reference_scene_and_camera(size=(128, 96)):
    """HRP-4 in its initial posture standing at the origin, seen from 3 m ahead."""
    from ismpc.orchestrator.plant.robot import place_standing

    scene = Scene("hrp4", Terrain(), ((-0.5, 0.5), (-0.5, 0.5)))
    place_standing(scene.client, scene.robot, scene.spec, 0.0, 0.0, 0.0, 0.0)
    camera = Camera(np.array([3.0, 0.0, 0.8]), np.array([0.0, 0.0, 0.72]), *size)
    return scene, camera


def test_a_known_pose_matches_the_reference_render():
    scene, camera = reference_scene_and_camera()
    with scene:
        rgb, _ = scene.render(camera)
        again, _ = scene.render(camera)
    assert np.array_equal(rgb, again)                 # the CPU renderer is deterministic
    reference = np.asarray(Image.open(REFERENCE).convert("RGB"))
    diff = np.abs(rgb.astype(int) - reference.astype(int))
    assert diff.mean() < 2.0
    assert (diff.max(axis=2) <= 16).mean() > 0.99


def test_the_robot_silhouette_is_where_its_geometry_projects():
    scene, camera = reference_scene_and_camera((160, 120))
    with scene:
        _, seg = scene.render(camera)
        robot = (seg & 0xFFFFFF) == scene.robot_id
        c = scene.client
        base = np.array(c.getBasePositionAndOrientation(scene.robot.body_id)[0])
        head_top = np.array([base[0], base[1], scene.spec.head_height_m])
    rows, cols = np.nonzero(robot)
    assert robot.sum() > 500
    (base_px, top_px, foot_px), front = camera.project([base, head_top, [base[0], base[1], 0.0]])
    assert front.all()
    # seen from straight ahead the robot is left-right symmetric about its base
    assert abs(cols.mean() - base_px[0]) < 1.5
    assert abs(rows.min() - top_px[1]) < 3 and abs(rows.max() - foot_px[1]) < 3
    assert cols.min() < base_px[0] < cols.max()


def synthetic_log(path: Path, fall_at_s: float | None = None) -> Path:
    """A synthetic run (a push at 1.0 s for 0.1 s), with a fall event if asked."""
    with McapLog(path) as log:
        for topic, t_s, payload in syn.synthetic_messages(duration_s=2.0):
            log.write(topic, t_s, payload)
            if fall_at_s is not None and topic == "/plant/state" and abs(t_s - fall_at_s) < 1e-9:
                log.write("/events", t_s, {"kind": "fall", "detail": "link r_shank touched the ground"})
    return path


def test_a_push_is_an_arrow_and_a_fall_is_marked(tmp_path):
    timeline = Timeline(read_log(synthetic_log(tmp_path / "log.mcap", fall_at_s=1.5)))
    assert timeline.fall == (1.5, "link r_shank touched the ground")
    renderer = Renderer(timeline, "follow", (320, 240))
    try:
        before, pushed, fallen = (renderer.frame(t) for t in (0.9, 1.05, 1.6))
    finally:
        renderer.close()

    def red(frame):
        return (np.abs(frame.astype(int) - PUSH_RGB).max(axis=2) < 15).sum()

    assert red(before) < 20
    assert red(pushed) > red(before) + 30             # the arrow while the push acts
    assert red(fallen) > red(pushed) + 1000           # the FALL banner and frame
    assert red(fallen[:2, :]) > 0.9 * 2 * 320         # the red frame along the top edge
    assert timeline.at(1.2).pushes == [] and timeline.at(1.05).pushes[0].force_N == (50.0, 75.0, 0.0)


def test_the_zmp_is_drawn_where_it_projects(physics_run):
    _, run_dir = physics_run
    timeline = Timeline(read_log(run_dir / "log.mcap"))
    renderer = Renderer(timeline, "follow", (320, 240))
    try:
        frame = renderer.frame(0.8)
        camera = renderer.track.at(0.8)
    finally:
        renderer.close()
    (px,), (front,) = camera.project(timeline.at(0.8).zmp_m)
    x, y = int(round(px[0])), int(round(px[1]))
    assert front and 0 <= x < 320 and 0 <= y < 240
    patch = frame[y - 1:y + 2, x - 1:x + 2].reshape(-1, 3).astype(int)
    assert (np.abs(patch - ZMP_RGB).max(axis=1) < 40).any()


def test_stairs_terrain_is_rendered(tmp_path):
    terrain = Terrain(patches=(Patch((-1.0, 0.5), (-1.0, 1.0), 0.0), Patch((0.5, 2.0), (-1.0, 1.0), 0.15)))
    with Scene(None, terrain) as scene:
        camera = Camera(np.array([0.5, -3.0, 1.0]), np.array([0.5, 0.0, 0.0]), 96, 72)
        _, seg = scene.render(camera)
    assert len(set(np.unique(seg)) - {-1}) == 2      # both patches seen


def test_a_model_plant_log_has_a_video_without_the_robot(tmp_path, capfd):
    run = tmp_path / "runs"
    assert main(["run", "--plant", "model", "--set", "duration_s=0.5", "--out", str(run), "--no-plots",
                 "--video", "--json"]) in (0, 1)
    (summary,) = json.loads(capfd.readouterr().out)     # PyBullet's prints stay off stdout
    assert summary["video"] == str(run / "hrp4-walk-flat" / "video.mp4")
    assert len(read_video(Path(summary["video"]))) == math.floor(0.5 * 25) + 1
    log = run / "hrp4-walk-flat" / "log.mcap"
    assert main(["video", str(log), "--out", str(tmp_path / "m.gif"), "--fps", "4", "--size", "64x48"]) == 0
    captured = capfd.readouterr()
    assert captured.out == f"{tmp_path / 'm.gif'}\n" and "overlays only" in captured.err
    with Image.open(tmp_path / "m.gif") as image:
        assert image.n_frames == 3


def test_cli_exit_codes(tmp_path, capsys):
    assert main(["video", str(tmp_path / "missing.mcap")]) == 2
    assert "no such log file" in capsys.readouterr().err
    empty = tmp_path / "empty.mcap"
    with McapLog(empty) as log:
        log.write("/run/info", 0.0, syn.run_info())
    assert main(["video", str(empty)]) == 1
    with pytest.raises(NothingToShow):
        make_video(empty)
    log = synthetic_log(tmp_path / "log.mcap")
    assert main(["video", str(log), "--size", "65x48"]) == 2        # an MP4 needs even sizes
    assert "even" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["video", str(log), "--size", "64"])
    from ismpc.cli.video import CAMERAS as CLI_CAMERAS

    assert set(CLI_CAMERAS) == set(CAMERAS)


def test_encoder_checks_sizes(tmp_path):
    with pytest.raises(ValueError, match="even"):
        encode.VideoWriter(tmp_path / "a.mp4", 10, (31, 20))
    with encode.VideoWriter(tmp_path / "a.mp4", 10, (32, 20)) as video:
        with pytest.raises(ValueError, match="frame of"):
            video.append(np.zeros((10, 10, 3), np.uint8))
        video.append(np.zeros((20, 32, 3), np.uint8))
    assert len(read_video(tmp_path / "a.mp4")) == 1


if __name__ == "__main__":      # regenerate the reference render
    scene, camera = reference_scene_and_camera()
    with scene:
        rgb, _ = scene.render(camera)
    Image.fromarray(rgb).save(REFERENCE)
    print(REFERENCE)


def test_a_failed_video_keeps_the_run_s_summary_and_log(tmp_path, monkeypatch, capsys):
    from ismpc.orchestrator import video
    from ismpc.orchestrator.batch import RunRequest, run_one
    from ismpc.orchestrator.scenario.default import DEFAULT_SCENARIO_YAML
    from ismpc.orchestrator.scenario.load import parse_scenario

    def broken(*args, **kwargs):
        raise RuntimeError("no encoder today")

    monkeypatch.setattr(video, "make_video", broken)
    scenario = parse_scenario(DEFAULT_SCENARIO_YAML, "<default>", ["duration_s=0.3", "name=walk"])
    summary = run_one(RunRequest(scenario, str(tmp_path), "model", None, False, "inprocess", video=True))
    assert summary["video_error"] == "RuntimeError: no encoder today" and "video" not in summary
    assert "walk: no video: RuntimeError: no encoder today" in capsys.readouterr().err
    assert json.loads((tmp_path / "walk" / "summary.json").read_text())["status"] == "completed"
    assert len(read_log(tmp_path / "walk" / "log.mcap")["/mpc/output"]) == 30
    assert not (tmp_path / "walk" / "video.mp4").exists()
