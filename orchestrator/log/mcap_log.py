"""MCAP run log: JSON messages on named channels with JSON schemas (Foxglove can plot them).

The file is written as the run goes, in small compressed chunks pushed to the
operating system as soon as each is complete, and it is finished (data end,
summary with schemas, channels, statistics and chunk indexes, footer) when the
log closes. Used as a context manager it closes when the block ends normally,
raises, or is interrupted: SIGINT raises KeyboardInterrupt as usual, and while
a log is open in the main thread SIGTERM raises `Terminated` (a
KeyboardInterrupt), so both unwind through `with` and leave a valid file. A
signal that arrives while a message or the summary is being written is held
back until that write is complete, so a record is never cut in half.

Timestamps: log_time = publish_time = t_s in integer nanoseconds; every
payload also carries `t_s` (s).

Besides the JSON channels, `write_encoded` logs messages already encoded with a
schema of their own (Foxglove's protobuf messages); `read_log` reads the JSON
channels only. Observers (`observe`) see every JSON message after it is written,
to derive messages of their own (orchestrator/log/foxglove.py does).
"""
from __future__ import annotations

import json
import math
import signal
import threading
from pathlib import Path
from typing import Any

from mcap.reader import NonSeekingReader, make_reader
from mcap.writer import CompressionType, Writer

from ismpc.fmus.common.errors import IsmpcError
from ismpc.orchestrator.log.topics import FOXGLOVE_JSON_SCHEMAS, TOPIC_SCHEMAS

MCAP_MAGIC = b"\x89MCAP0\r\n"
NS_PER_S = 1_000_000_000
LogData = dict[str, list[tuple[float, dict]]]


class LogError(IsmpcError):
    """A run log cannot be written or read."""


class Terminated(KeyboardInterrupt):
    """SIGTERM arrived while a log was open; unwinds like Ctrl-C so the log is closed."""

    def __init__(self, signum: int = signal.SIGTERM):
        super().__init__(f"terminated by signal {signal.Signals(signum).name}")
        self.signum = signum


class _FlushingStream:
    """File wrapper that hands every write (a whole chunk or summary) to the OS at once."""

    def __init__(self, path: Path):
        self._file = open(path, "wb")

    def write(self, data: bytes) -> int:
        n = self._file.write(data)
        self._file.flush()
        return n

    def tell(self) -> int:
        return self._file.tell()

    def close(self) -> None:
        self._file.close()


def _to_json(value: Any) -> Any:
    """json.dumps fallback: numpy arrays and scalars, tuples of them."""
    if hasattr(value, "tolist"):
        return value.tolist()
    if hasattr(value, "item"):
        return value.item()
    raise TypeError(f"cannot log a value of type {type(value).__name__}: use numbers, strings, lists, dicts")


def _finite(value: Any) -> Any:
    """Copy of `value` with NaN and infinities as None (JSON has no NaN)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    if hasattr(value, "tolist"):
        return _finite(value.tolist())
    return value


def encode_payload(payload: dict) -> bytes:
    """Compact JSON bytes of a payload; non-finite numbers become null."""
    try:
        text = json.dumps(payload, separators=(",", ":"), allow_nan=False, default=_to_json)
    except ValueError:
        text = json.dumps(_finite(payload), separators=(",", ":"), allow_nan=False, default=_to_json)
    return text.encode()


class McapLog:
    """A run log in MCAP: `with McapLog(path) as log: log.write("/mpc/output", t_s, {...})`.

    path: file to create (parent folders are made). schemas: topic -> JSON
    schema (default: topics.TOPIC_SCHEMAS and FOXGLOVE_JSON_SCHEMAS); a channel is registered the
    first time its topic is written. chunk_size_bytes: uncompressed size at
    which a chunk is closed and written out (small: the file follows the run).
    handle_signals: hold back SIGINT/SIGTERM during writes and turn SIGTERM
    into `Terminated` while open (main thread only).
    """

    def __init__(self, path: str | Path, schemas: dict[str, dict] | None = None,
                 chunk_size_bytes: int = 32 * 1024, handle_signals: bool = True):
        self.path = Path(path)
        self._schemas = dict({**TOPIC_SCHEMAS, **FOXGLOVE_JSON_SCHEMAS} if schemas is None else schemas)
        self._channels: dict[str, int] = {}
        self._observers: list = []
        self.message_count = 0
        self._busy = False          # inside a write: signals wait
        self._pending: int | None = None
        self._previous: dict[int, Any] = {}
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._stream = _FlushingStream(self.path)
        except OSError as exc:
            raise LogError(f"cannot create the log {self.path}: {exc}; check the folder is writable") from exc
        self._writer = Writer(self._stream, chunk_size=chunk_size_bytes, compression=CompressionType.ZSTD)
        self._writer.start(profile="", library="ismpc")
        self.closed = False
        if handle_signals and threading.current_thread() is threading.main_thread():
            for signum in (signal.SIGINT, signal.SIGTERM):
                self._previous[signum] = signal.getsignal(signum)
                signal.signal(signum, self._on_signal)

    # -- signals -------------------------------------------------------------------------
    def _on_signal(self, signum: int, frame: Any) -> None:
        if self._busy:
            self._pending = signum
            return
        self._dispatch(signum)

    def _dispatch(self, signum: int) -> None:
        """Act on a signal as the handler in place before the log opened would, SIGTERM raising."""
        previous = self._previous.get(signum, signal.SIG_DFL)
        if previous == signal.SIG_IGN:
            return
        if callable(previous) and previous is not signal.default_int_handler:
            previous(signum, None)
            return
        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        raise Terminated(signum)

    def _release(self) -> None:
        """End a held-back section; act on a signal that arrived meanwhile."""
        self._busy = False
        if self._pending is not None:
            signum, self._pending = self._pending, None
            self._dispatch(signum)

    # -- writing -------------------------------------------------------------------------
    def register_topic(self, topic: str, schema: dict) -> None:
        """Add (or replace, before its first message) the JSON schema of a topic."""
        if topic in self._channels:
            raise LogError(f"topic {topic} already has a channel: register its schema before writing to it")
        self._schemas[topic] = schema

    def _channel(self, topic: str) -> int:
        if topic not in self._schemas:
            raise LogError(
                f"no schema for topic {topic!r}; known topics: {', '.join(sorted(self._schemas))}. "
                "Add it to ismpc.orchestrator.log.topics.TOPIC_SCHEMAS or call register_topic()")
        schema = self._schemas[topic]
        schema_id = self._writer.register_schema(
            name=schema.get("title", topic), encoding="jsonschema", data=json.dumps(schema).encode())
        channel_id = self._writer.register_channel(topic=topic, message_encoding="json", schema_id=schema_id)
        self._channels[topic] = channel_id
        return channel_id

    def _check_time(self, topic: str, t_s: float) -> int:
        if self.closed:
            raise LogError(f"the log {self.path} is closed: write before leaving its `with` block")
        if not (isinstance(t_s, (int, float)) and math.isfinite(t_s) and t_s >= 0.0):
            raise LogError(f"{topic}: time t_s must be a finite number >= 0 s, got {t_s!r}")
        return int(round(t_s * NS_PER_S))

    def _add(self, channel_id: int, time_ns: int, data: bytes) -> None:
        self._writer.add_message(channel_id=channel_id, log_time=time_ns, data=data,
                                 publish_time=time_ns, sequence=self.message_count)
        self.message_count += 1

    def write(self, topic: str, t_s: float, payload: dict) -> None:
        """Log `payload` (JSON-able dict; numpy values allowed) on `topic` at simulated time t_s (s)."""
        time_ns = self._check_time(topic, t_s)
        message = {"t_s": float(t_s), **{k: v for k, v in payload.items() if k != "t_s"}}
        data = encode_payload(message)
        self._busy = True
        try:
            self._add(self._channels.get(topic) or self._channel(topic), time_ns, data)
        finally:
            self._release()
        if self._observers:
            self._notify(topic, float(t_s), data)

    def _notify(self, topic: str, t_s: float, data: bytes) -> None:
        """Hand a message, as a reader will see it (plain JSON values), to the observers of its topic."""
        message = None
        for observer in list(self._observers):
            topics = getattr(observer, "topics", None)
            if topics is not None and topic not in topics:
                continue
            if message is None:
                message = json.loads(data)
            try:
                observer(self, topic, t_s, message)
            except Exception as exc:   # a derived channel must never cost the run its log
                self._observers.remove(observer)
                name = getattr(observer, "__qualname__", type(observer).__name__)
                self.write("/events", t_s, {"kind": "error",
                                            "detail": f"{name} stopped: {type(exc).__name__}: {exc}"})

    def write_encoded(self, topic: str, t_s: float, data: bytes, schema_name: str, schema_encoding: str,
                      schema_data: bytes, message_encoding: str) -> None:
        """Log a message already encoded (e.g. protobuf) on `topic`, whose channel carries the
        given schema (registered with its first message), at simulated time t_s (s)."""
        time_ns = self._check_time(topic, t_s)
        self._busy = True
        try:
            channel_id = self._channels.get(topic)
            if channel_id is None:
                if topic in self._schemas:
                    raise LogError(f"topic {topic} has a JSON schema: write it with write()")
                schema_id = self._writer.register_schema(name=schema_name, encoding=schema_encoding,
                                                         data=schema_data)
                channel_id = self._writer.register_channel(topic=topic, message_encoding=message_encoding,
                                                           schema_id=schema_id)
                self._channels[topic] = channel_id
            self._add(channel_id, time_ns, data)
        finally:
            self._release()

    def observe(self, observer) -> None:
        """Call observer(log, topic, t_s, message) after each JSON message is written (message as
        read back: plain JSON values), on the topics of its `topics` attribute if it has one (a
        collection of topic names; without it, every topic); an observer that raises is dropped
        and an /events error says so."""
        self._observers.append(observer)

    def close(self) -> None:
        """Finish the file (summary and footer) and restore the signal handlers; idempotent."""
        if self.closed:
            return
        self.closed = True
        self._busy = True
        try:
            self._writer.finish()
        finally:
            self._stream.close()
            for signum, handler in self._previous.items():
                signal.signal(signum, handler)
            self._release()

    def __enter__(self) -> "McapLog":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        self.close()


def _messages(stream, recover: bool):
    reader = NonSeekingReader(stream) if recover else make_reader(stream)
    iterator = reader.iter_messages(log_time_order=not recover)
    while True:
        try:
            yield next(iterator)
        except StopIteration:
            return
        except Exception:
            if recover:
                return  # a truncated file: keep what was complete
            raise


def read_log(path: str | Path, recover: bool = False, topics: list[str] | None = None) -> LogData:
    """Messages of a log's JSON channels: {topic: [(t_s, payload), ...]} in time order.

    recover: read a file without footer (a process killed with SIGKILL) up to
    its last complete chunk instead of raising LogError.
    """
    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: no such log file; give the path of a runs/<name>/log.mcap")
    data: LogData = {}
    with open(path, "rb") as stream:
        if stream.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
            raise LogError(f"{path}: not an MCAP file (wrong magic bytes)")
        stream.seek(0)
        try:
            if not recover:
                make_reader(stream).get_summary()
                stream.seek(0)
            for _, channel, message in _messages(stream, recover):
                if (topics is not None and channel.topic not in topics) or channel.message_encoding != "json":
                    continue
                payload = json.loads(message.data)
                data.setdefault(channel.topic, []).append((message.log_time / NS_PER_S, payload))
        except LogError:
            raise
        except Exception as exc:
            raise LogError(
                f"{path}: not a complete MCAP log ({type(exc).__name__}: {exc}); a run killed before "
                "closing its log leaves no footer: read it with recover=True (ismpc plot --recover)") from exc
    if recover:
        for items in data.values():
            items.sort(key=lambda item: item[0])
    return data


def series(data: LogData, topic: str, field: str, index: int | None = None) -> tuple[list[float], list[Any]]:
    """(times_s, values) of one field of a topic; index picks a vector element; None -> NaN."""
    times, values = [], []
    for t_s, payload in data.get(topic, []):
        value = payload.get(field)
        if index is not None:
            value = value[index] if isinstance(value, list) and len(value) > index else None
        times.append(t_s)
        values.append(math.nan if value is None else value)
    return times, values

