"""McapLog: a synthetic run written and read back with the mcap reader; schemas; errors."""
from __future__ import annotations

import json
import math
import os
import signal
import threading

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
    with pytest.raises(KeyboardInterrupt):
        with McapLog(path) as log:
            real_add = log._writer.add_message

            def add_and_get_interrupted(**kwargs):
                os.kill(os.getpid(), signal.SIGINT)
                for _ in range(1000):  # bytecodes run here: the handler has had its chance
                    pass
                real_add(**kwargs)
            log._writer.add_message = add_and_get_interrupted
            log.write("/events", 0.25, {"kind": "push", "detail": "during write"})
            pytest.fail("the held-back KeyboardInterrupt was not raised")
    assert read_log(path)["/events"] == [(0.25, {"t_s": 0.25, "kind": "push", "detail": "during write"})]
