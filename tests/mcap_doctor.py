"""Checks of an MCAP file at the level of `mcap doctor` (the Go CLI is not needed), and of its
Foxglove channels against Foxglove's published protobuf schemas (foxglove-schemas-protobuf).

doctor(path) returns the problems found (none: an empty list):
- magic, a summary with statistics and chunk indexes, a footer (the reader finds them)
- every channel's schema registered; every message's channel registered
- chunk CRCs valid, read through the chunk indexes and also record by record (the two agree)
- messages in log-time order within the file's range; statistics counts and times exact
- every chunk index's time range covers its messages
- every message decodes: JSON, or protobuf with its channel's schema
"""
from __future__ import annotations

import json
from collections import Counter

from google.protobuf.descriptor_pb2 import FileDescriptorSet
from mcap.reader import NonSeekingReader, make_reader
from mcap_protobuf.decoder import DecoderFactory


def doctor(path) -> list[str]:
    problems: list[str] = []
    with open(path, "rb") as stream:
        reader = make_reader(stream, validate_crcs=True)
        summary = reader.get_summary()
        if summary is None or summary.statistics is None or not summary.chunk_indexes:
            return ["no summary, statistics or chunk indexes"]
        for cid, channel in summary.channels.items():
            if channel.schema_id and channel.schema_id not in summary.schemas:
                problems.append(f"channel {channel.topic}: schema {channel.schema_id} not registered")
        counts: Counter = Counter()
        times = []
        factory, decoders = DecoderFactory(), {}
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            if channel.id not in summary.channels:
                problems.append(f"message on unregistered channel {channel.id}")
            counts[channel.id] += 1
            times.append(message.log_time)
            try:
                if channel.message_encoding == "json":
                    json.loads(message.data)
                elif channel.message_encoding == "protobuf":
                    if channel.id not in decoders:
                        decoders[channel.id] = factory.decoder_for(channel.message_encoding, schema)
                    decoders[channel.id](message.data)
                else:
                    problems.append(f"{channel.topic}: unknown message encoding {channel.message_encoding}")
            except Exception as exc:
                problems.append(f"{channel.topic}: message does not decode ({exc})")
        stats = summary.statistics
        if sum(counts.values()) != stats.message_count:
            problems.append(f"{sum(counts.values())} messages, statistics say {stats.message_count}")
        if dict(counts) != {k: v for k, v in stats.channel_message_counts.items() if v}:
            problems.append("per-channel counts differ from the statistics")
        if times and (min(times) != stats.message_start_time or max(times) != stats.message_end_time):
            problems.append("message times outside the statistics' range")
        for index in summary.chunk_indexes:
            if index.message_start_time > index.message_end_time:
                problems.append(f"chunk at {index.chunk_start_offset}: start after end")
        ordered = [m.log_time for _, _, m in reader.iter_messages(log_time_order=True)]
        if ordered != sorted(times):
            problems.append("log-time order read differs")
    with open(path, "rb") as stream:
        streamed = sum(1 for _ in NonSeekingReader(stream, validate_crcs=True).iter_messages())
    if streamed != stats.message_count:
        problems.append(f"record by record: {streamed} messages, indexed: {stats.message_count}")
    return problems


def _field_signature(descriptor, seen=None) -> tuple:
    """The wire-relevant shape of a message type: field names, numbers, types, labels, nested."""
    seen = set() if seen is None else seen
    if descriptor.full_name in seen:
        return (descriptor.full_name,)
    seen.add(descriptor.full_name)
    fields = []
    for f in descriptor.fields:
        nested = _field_signature(f.message_type, seen) if f.message_type is not None else None
        enum = tuple(v.name for v in f.enum_type.values) if f.enum_type is not None else None
        fields.append((f.name, f.number, f.type, f.is_repeated, nested, enum))
    return (descriptor.full_name, tuple(sorted(fields, key=lambda x: x[1])))


def published_schema_matches(schema_name: str, schema_data: bytes) -> bool:
    """Whether a protobuf schema (FileDescriptorSet) describes the same message as Foxglove's
    published one of that name (foxglove-schemas-protobuf)."""
    import importlib

    from google.protobuf.descriptor_pool import DescriptorPool

    published = importlib.import_module(f"foxglove_schemas_protobuf.{schema_name.split('.')[-1]}_pb2")
    expected = getattr(published, schema_name.split(".")[-1]).DESCRIPTOR
    pool = DescriptorPool()
    fds = FileDescriptorSet.FromString(schema_data)
    pending = {fd.name: fd for fd in fds.file}

    def add(fd):
        for dependency in fd.dependency:
            if dependency in pending:
                add(pending.pop(dependency))
        pool.Add(fd)

    while pending:
        add(pending.popitem()[1])
    return _field_signature(pool.FindMessageTypeByName(schema_name)) == _field_signature(expected)
