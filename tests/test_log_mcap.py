"""McapLog: a synthetic run written and read back with the mcap reader; schemas; errors."""
from __future__ import annotations

import json
import math
import os
import signal
import threading
import time

import numpy as np
import pytest
from mcap.reader import make_reader

from ismpc.orchestrator.log import synthetic as syn
from ismpc.orchestrator.log.mcap_log import LogError, McapLog, read_log, series
from ismpc.orchestrator.log.topics import TOPIC_SCHEMAS, footstep_payload, validation_errors

DELTA_S = 0.01
DURATION_S = 3.0


@pytest.fixture(scope="module")
def synthetic_log(tmp_path_factory):
    path = tmp_path_factory.mktemp("log") / "log.mcap"
    count = syn.write_synthetic_log(path, DURATION_S, DELTA_S)
    return path, count


def test_reader_sees_every_message_with_summary_and_footer(synthetic_log):
    path, count = synthetic_log
    with open(path, "rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        assert summary.statistics.message_count == count
        assert len(summary.chunk_indexes) > 1  # small chunks: written as the run went
        messages = list(reader.iter_messages())
    assert len(messages) == count
    ticks = int(round(DURATION_S / DELTA_S)) + 1
    per_topic = {}
    for _, channel, _ in messages:
        per_topic[channel.topic] = per_topic.get(channel.topic, 0) + 1
    for topic in ("/mpc/output", "/planner/plan", "/plant/state", "/kinematics/command"):
        assert per_topic[topic] == ticks
    assert per_topic["/run/info"] == 1


def test_channels_carry_the_json_schemas(synthetic_log):
    path, _ = synthetic_log
    with open(path, "rb") as stream:
        summary = make_reader(stream).get_summary()
    topics = {channel.topic: channel for channel in summary.channels.values()}
    assert set(topics) == set(TOPIC_SCHEMAS)
    for topic, channel in topics.items():
        assert channel.message_encoding == "json"
        schema = summary.schemas[channel.schema_id]
        assert schema.encoding == "jsonschema"
        assert json.loads(schema.data) == TOPIC_SCHEMAS[topic]
        assert json.loads(schema.data)["additionalProperties"] is True


def test_values_and_times_round_trip(synthetic_log):
    path, _ = synthetic_log
    data = read_log(path)
    mpc = data["/mpc/output"]
    for k, (t_s, payload) in enumerate(mpc):
        assert t_s == pytest.approx(k * DELTA_S, abs=1e-9)
        assert payload["t_s"] == k * DELTA_S
        position, velocity, acceleration = syn.com_state(k * DELTA_S)
        assert payload["com_position_m"] == position  # JSON keeps doubles exactly
        assert payload["com_velocity_mps"] == velocity
        assert payload["com_acceleration_mps2"] == acceleration
    # the sinusoidal CoM height read back: mean 0.75 m, amplitude 0.01 m
    _, z = series(data, "/mpc/output", "com_position_m", 2)
    assert np.mean(z) == pytest.approx(0.75, abs=1e-3)
    assert max(z) - min(z) == pytest.approx(0.02, abs=1e-4)
    # f_z = m (g + z'') in support, 0 in flight
    for _, payload in mpc:
        expected = 0.0 if payload["phase"] == "flight" else \
            syn.MASS_KG * (syn.GRAVITY_MPS2 + payload["com_acceleration_mps2"][2])
        assert payload["f_z_N"] == pytest.approx(expected, rel=1e-12)
    # log_time stamps equal t_s in ns
    with open(path, "rb") as stream:
        for _, channel, message in make_reader(stream).iter_messages(topics=["/plant/state"]):
            assert message.log_time == message.publish_time == round(json.loads(message.data)["t_s"] * 1e9)
    events = [p for _, p in data["/events"] if p["kind"] == "push"]
    assert len(events) == 1 and events[0]["data"]["force_N"] == [50.0, 75.0, 0.0]


def test_synthetic_payloads_satisfy_their_schemas(synthetic_log):
    pytest.importorskip("jsonschema")
    data = read_log(synthetic_log[0])
    for topic, items in data.items():
        for _, payload in items[:60]:
            assert validation_errors(topic, payload) == []


def test_schemas_reject_wrong_payloads_and_accept_extra_fields():
    pytest.importorskip("jsonschema")
    _, t_s, good = syn.tick_messages(3, DELTA_S)[0]
    assert validation_errors("/mpc/output", {**good, "t_s": t_s, "extra_signal": 1.0}) == []
    bad = {**good, "t_s": t_s, "phase": "hover", "zmp_m": [0.0, 0.0]}
    errors = validation_errors("/mpc/output", bad)
    assert any("phase" in e for e in errors) and any("zmp_m" in e for e in errors)
    missing = {k: v for k, v in good.items() if k != "f_z_N"}
    assert any("f_z_N" in e for e in validation_errors("/mpc/output", {**missing, "t_s": t_s}))


def test_footstep_payload_matches_the_schema():
    pytest.importorskip("jsonschema")
    from ismpc.fmus.common.plan import Footstep
    step = Footstep(0.3, -0.1, 0.0, 0.2, 1.0, 0.4, 0.1, "walk", 0.75, "right")
    item = footstep_payload(step)
    assert item["x_m"] == 0.3 and item["side"] == "right" and "region" not in item
    plan = {"t_s": 0.0, "footsteps": [item], "commanded_vx_mps": 0.3, "commanded_vy_mps": 0.0,
            "commanded_yaw_rate_radps": 0.0}
    assert validation_errors("/planner/plan", plan) == []


def test_numpy_values_and_non_finite_numbers(tmp_path):
    path = tmp_path / "log.mcap"
    with McapLog(path) as log:
        log.write("/events", 0.5, {"kind": "error", "detail": "x",
                                   "data": {"v": np.array([1.0, np.nan]), "n": np.int64(3),
                                            "f": np.float32(0.25), "inf": math.inf}})
    (_, payload), = read_log(path)["/events"]
    assert payload["data"] == {"v": [1.0, None], "n": 3, "f": 0.25, "inf": None}


def test_file_is_written_as_the_run_goes(tmp_path):
    path = tmp_path / "log.mcap"
    with McapLog(path, chunk_size_bytes=4096) as log:
        for k in range(300):
            log.write(*syn.tick_messages(k, DELTA_S)[2])
        # still open: complete chunks are already on disk and readable
        partial = read_log(path, recover=True)["/plant/state"]
        assert 0 < len(partial) < 300
        assert [t for t, _ in partial] == pytest.approx([k * DELTA_S for k in range(len(partial))])
        with pytest.raises(LogError, match="recover=True"):
            read_log(path)
    assert len(read_log(path)["/plant/state"]) == 300


def test_truncated_file_is_rejected_unless_recovered(synthetic_log, tmp_path):
    path, _ = synthetic_log
    raw = path.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(raw[: len(raw) // 2])
    with pytest.raises(LogError, match="not a complete MCAP log"):
        read_log(cut)
    recovered = read_log(cut, recover=True)["/mpc/output"]
    full = read_log(path)["/mpc/output"]
    assert 0 < len(recovered) < len(full)
    assert recovered == full[: len(recovered)]


def test_errors_say_what_is_wrong(tmp_path):
    with pytest.raises(LogError, match="no such log file"):
        read_log(tmp_path / "absent.mcap")
    (tmp_path / "text.mcap").write_text("hello")
    with pytest.raises(LogError, match="not an MCAP file"):
        read_log(tmp_path / "text.mcap")
    log = McapLog(tmp_path / "log.mcap")
    with pytest.raises(LogError, match=r"no schema for topic '/mpc/outptu'.*/mpc/output"):
        log.write("/mpc/outptu", 0.0, {})
    with pytest.raises(LogError, match="finite number >= 0"):
        log.write("/events", -0.01, {"kind": "error", "detail": ""})
    log.register_topic("/custom", {"type": "object"})
    log.write("/custom", 0.0, {"a": 1})
    with pytest.raises(LogError, match="already has a channel"):
        log.register_topic("/custom", {"type": "object"})
    log.close()
    log.close()  # idempotent
    with pytest.raises(LogError, match="is closed"):
        log.write("/custom", 0.1, {"a": 2})
    assert read_log(tmp_path / "log.mcap")["/custom"] == [(0.0, {"t_s": 0.0, "a": 1})]


def test_signal_handlers_are_restored_and_only_set_in_the_main_thread(tmp_path):
    before = signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)
    with McapLog(tmp_path / "a.mcap") as log:
        assert signal.getsignal(signal.SIGTERM) == log._on_signal
    assert (signal.getsignal(signal.SIGTERM), signal.getsignal(signal.SIGINT)) == before

    def open_in_thread():
        with McapLog(tmp_path / "b.mcap"):
            assert signal.getsignal(signal.SIGTERM) == before[0]
    thread = threading.Thread(target=open_in_thread)
    thread.start()
    thread.join()


def test_signal_during_a_write_waits_for_the_write(tmp_path):
    """A SIGINT arriving inside add_message is acted on after the message is complete."""
    path = tmp_path / "log.mcap"
    # Python's own SIGINT handler before the log opens (a background job inherits SIGINT ignored,
    # which the log then honours: nothing would be raised)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt):
            with McapLog(path) as log:
                real_add = log._writer.add_message

                def add_and_get_interrupted(**kwargs):
                    os.kill(os.getpid(), signal.SIGINT)
                    deadline = time.monotonic() + 10.0   # the handler runs between bytecodes, soon
                    while log._pending is None and time.monotonic() < deadline:
                        pass
                    assert log._pending == signal.SIGINT   # held back, not acted on inside the write
                    real_add(**kwargs)
                log._writer.add_message = add_and_get_interrupted
                log.write("/events", 0.25, {"kind": "push", "detail": "during write"})
                pytest.fail("the held-back KeyboardInterrupt was not raised")
    finally:
        signal.signal(signal.SIGINT, previous)
    assert read_log(path)["/events"] == [(0.25, {"t_s": 0.25, "kind": "push", "detail": "during write"})]


# -- Foxglove channels (orchestrator/log/foxglove.py) ------------------------------------------

def _stairs():
    from ismpc.fmus.common.terrain import Patch, Ramp, Terrain

    return Terrain(patches=(Patch((-1.0, 0.6), (-1.0, 1.0), 0.0), Patch((0.6, 3.0), (-1.0, 1.0), 0.1)),
                   ramps=(Ramp((3.0, 4.0), (-1.0, 1.0), 0.1, 5.0),))


@pytest.fixture(scope="module")
def foxglove_log(tmp_path_factory):
    """The synthetic run observed by a FoxgloveMirror with the link frames of HRP-4 standing in
    PyBullet (no controllers), a terrain of two patches and a ramp, and the URDF:
    (path, the link frames, the terrain boxes, the URDF text)."""
    from ismpc.orchestrator.log.foxglove import FoxgloveMirror
    from ismpc.orchestrator.log.topics import terrain_payload
    from ismpc.orchestrator.plant.plant import PybulletPlant
    from ismpc.orchestrator.plant.world import terrain_boxes
    from ismpc.robots import load_robot

    spec, terrain = load_robot("hrp4"), _stairs()
    urdf = spec.urdf_path.read_text()
    plant = PybulletPlant(spec, terrain)
    try:
        frames = plant.link_frames()
        boxes = terrain_boxes(terrain)
        path = tmp_path_factory.mktemp("fox") / "log.mcap"
        with McapLog(path) as log:
            log.observe(FoxgloveMirror(urdf, plant.link_frames, boxes, (spec.foot_length_m, spec.foot_width_m)))
            info = {**syn.run_info(), "terrain": terrain_payload(terrain)}
            for topic, t_s, payload in syn.synthetic_messages(1.5, DELTA_S, info):
                log.write(topic, t_s, payload)
    finally:
        plant.close()
    return path, frames, boxes, urdf


def _decoded(path, topic):
    from mcap_protobuf.decoder import DecoderFactory

    with open(path, "rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        return [(m.log_time, d) for _, _, m, d in reader.iter_decoded_messages(topics=[topic])]


def test_foxglove_log_passes_doctor_level_checks(foxglove_log):
    from mcap_doctor import doctor

    assert doctor(foxglove_log[0]) == []


def test_foxglove_channels_carry_foxglove_s_published_schemas(foxglove_log):
    import foxglove.messages as fm
    from mcap_doctor import published_schema_matches

    from ismpc.orchestrator.log.topics import FOXGLOVE_TOPICS

    with open(foxglove_log[0], "rb") as stream:
        summary = make_reader(stream).get_summary()
    channels = {c.topic: c for c in summary.channels.values()}
    for topic, name in FOXGLOVE_TOPICS.items():
        channel, schema = channels[topic], summary.schemas[channels[topic].schema_id]
        assert (channel.message_encoding, schema.encoding, schema.name) == ("protobuf", "protobuf", name)
        assert schema.data == getattr(fm, name.split(".")[1]).get_schema().data      # foxglove-sdk's
        assert published_schema_matches(name, schema.data)                       # foxglove-schemas-protobuf's
    description = channels["/robot_description"]
    schema = summary.schemas[description.schema_id]
    assert (description.message_encoding, schema.encoding, schema.name) == ("json", "jsonschema", "std_msgs/String")
    # read_log reads the JSON channels only
    assert set(read_log(foxglove_log[0])) == set(TOPIC_SCHEMAS) | {"/robot_description"}


def test_foxglove_messages_follow_the_run(foxglove_log):
    from ismpc.orchestrator.log.foxglove import urdf_parents

    path, frames, boxes, urdf = foxglove_log
    data = read_log(path)
    assert data["/robot_description"] == [(0.0, {"t_s": 0.0, "data": urdf})]
    tf = _decoded(path, "/tf")
    assert [t for t, _ in tf] == [round(t * 1e9) for t, _ in data["/plant/state"]]
    log_time, last = tf[-1]
    names = set(frames[0])
    assert {t.child_frame_id for t in last.transforms} == names and len(last.transforms) == len(names)
    assert all(t.timestamp.ToNanoseconds() == log_time for t in last.transforms)
    parents = urdf_parents(urdf)
    for t in last.transforms:
        assert t.parent_frame_id == parents.get(t.child_frame_id, "world")
    assert len(_decoded(path, "/scene/gait")) == len(data["/plant/state"])
    footsteps = _decoded(path, "/scene/footsteps")
    assert len(footsteps) == len(data["/planner/plan"])
    plan = {e.id: e for e in footsteps[-1][1].entities}["plan"]
    window = [s for s in data["/planner/plan"][-1][1]["footsteps"] if s["side"] != "both"]
    assert [(c.pose.position.x, c.pose.position.y) for c in plan.cubes] == [(s["x_m"], s["y_m"]) for s in window]
    (_, terrain), = _decoded(path, "/scene/terrain")
    assert len(terrain.entities[0].cubes) == len(boxes) == 3
    gait = _decoded(path, "/scene/gait")[-1][1].entities[0]
    zmp = data["/mpc/output"][-1][1]["zmp_m"]
    assert any((s.pose.position.x, s.pose.position.y, s.pose.position.z) == tuple(zmp) for s in gait.spheres)
    push = [e for t, u in _decoded(path, "/scene/gait") for e in u.entities if e.arrows]
    assert push and all(1.0 - 1e-9 <= e.timestamp.ToNanoseconds() / 1e9 <= 1.1 + 1e-9 for e in push)


def _compose(transforms):
    """World poses {frame: (position, rotation matrix)} from parent -> child transforms."""
    from scipy.spatial.transform import Rotation

    by_child = {t.child_frame_id: t for t in transforms}
    poses = {"world": (np.zeros(3), np.eye(3))}

    def pose(frame):
        if frame not in poses:
            t = by_child[frame]
            p, r = pose(t.parent_frame_id)
            q = t.rotation
            local = Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix()
            poses[frame] = (p + r @ [t.translation.x, t.translation.y, t.translation.z], r @ local)
        return poses[frame]

    return {f: pose(f) for f in by_child}


def test_link_transforms_compose_to_the_plant_s_link_frames(foxglove_log):
    from scipy.spatial.transform import Rotation

    path, (names, positions, quats), _, _ = foxglove_log
    world = _compose(_decoded(path, "/tf")[-1][1].transforms)
    for name, p, q in zip(names, positions, quats):
        assert world[name][0] == pytest.approx(p, abs=1e-7)
        assert world[name][1] == pytest.approx(Rotation.from_quat(q).as_matrix(), abs=1e-7)
    for sole in ("l_sole", "r_sole"):            # HRP-4 stands on the ground
        assert abs(world[sole][0][2]) < 5e-3


def test_relative_transforms_invert_world_poses():
    from scipy.spatial.transform import Rotation

    from ismpc.orchestrator.log.foxglove import relative_transforms

    rng = np.random.default_rng(3)
    names = ("a", "b", "c", "d")
    parents = {"b": "a", "c": "b", "d": "a"}
    positions, quats = rng.normal(size=(4, 3)), Rotation.random(4, random_state=4).as_quat()
    rows = relative_transforms(names, positions, quats, parents)
    assert [(p, c) for p, c, _, _ in rows] == [("world", "a"), ("a", "b"), ("b", "c"), ("a", "d")]
    index = dict(zip(names, range(4)))
    for parent, child, t, q in rows:
        if parent == "world":
            continue
        rp = Rotation.from_quat(quats[index[parent]])
        assert positions[index[parent]] + rp.apply(t) == pytest.approx(positions[index[child]])
        assert (rp * Rotation.from_quat(q)).as_matrix() == pytest.approx(Rotation.from_quat(quats[index[child]]).as_matrix())


def test_a_failing_observer_is_dropped_and_the_log_says_so(tmp_path):
    calls = []

    def broken(log, topic, t_s, message):
        calls.append(topic)
        raise RuntimeError("boom")

    path = tmp_path / "log.mcap"
    with McapLog(path) as log:
        log.observe(broken)
        log.write(*syn.tick_messages(0, DELTA_S)[0])
        log.write(*syn.tick_messages(1, DELTA_S)[0])
    assert calls == ["/mpc/output"]
    (_, event), = read_log(path)["/events"]
    assert event["kind"] == "error" and "boom" in event["detail"]
    with McapLog(tmp_path / "b.mcap") as log:
        with pytest.raises(LogError, match="JSON schema"):
            log.write_encoded("/mpc/output", 0.0, b"", "x", "protobuf", b"", "protobuf")


def test_run_info_carries_the_terrain():
    pytest.importorskip("jsonschema")
    from ismpc.orchestrator.log.topics import terrain_from_payload, terrain_payload

    terrain = _stairs()
    payload = json.loads(json.dumps(terrain_payload(terrain)))
    assert terrain_from_payload(payload) == terrain
    assert terrain_from_payload(None).patches == ()
    assert validation_errors("/run/info", {**syn.run_info(), "t_s": 0.0, "terrain": payload}) == []


def test_the_foxglove_layout_file_is_generated_and_names_real_channels():
    from pathlib import Path

    from ismpc.orchestrator.log.foxglove_layout import layout, layout_json
    from ismpc.orchestrator.log.topics import FOXGLOVE_JSON_SCHEMAS, FOXGLOVE_TOPICS
    from ismpc.robots import ROBOT_NAMES, load_robot

    stored = Path(__file__).resolve().parents[1] / "docs" / "foxglove" / "ismpc_layout.json"
    assert stored.read_text() == layout_json(), "regenerate: python -m ismpc.orchestrator.log.foxglove_layout"
    config = layout()["configById"]
    three_d = config.pop("3D!ismpc")
    assert set(three_d["topics"]) <= set(FOXGLOVE_TOPICS) | set(FOXGLOVE_JSON_SCHEMAS)
    assert all(load_robot(r).base_link == three_d["followTf"] for r in ROBOT_NAMES)
    assert len(config) == 4
    import re

    for panel in config.values():
        for entry in panel["paths"]:
            for path in filter(None, (entry["value"], entry.get("xValuePath"))):
                topic, field, index = re.fullmatch(r"(/[a-z_/]+)\.([a-z_A-Z0-9]+)(?:\[(\d)\])?", path).groups()
                schema = TOPIC_SCHEMAS[topic]["properties"][field]
                assert (schema["type"] in ("array", ["array", "null"])) == (index is not None), path
