#!/usr/bin/env python3
"""Checks a safenav MCAP recording with readers nobody in safenav wrote: the PyPI `mcap`
reader and `mcap-protobuf-support` for the protobuf-encoded foxglove.* schemas.

Checks: every message of every channel decodes with its schema; the channel list is the
documented one (README "Recordings and Foxglove"); per-cycle channels hold exactly one message
per control cycle; log times never go backwards; the last pose is within the goal tolerance when
the outcome is "reached"; the safenav.run metadata agrees.

Usage: check_mcap.py FILE --cycles N --outcome NAME --goal X,Y --tolerance M [--no-samples]
Exit code 0 when every check passes; otherwise one line per failure on stderr and exit 1.
"""
import argparse
import json
import math
import sys
from collections import Counter

from mcap.decoder import DecoderFactory as BaseDecoderFactory
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoderFactory

# The documented channel list: topic -> (schema, cadence). Keep in step with
# crates/safenav-io/src/record/topics.rs and the README.
ONCE, PER_CYCLE, PER_CYCLE_PLUS_FINAL, ON_CHANGE, EVENTS = range(5)
TOPICS = {
    "/map": ("foxglove.Grid", ONCE),
    "/map/clearance": ("foxglove.Grid", ONCE),
    "/nav/global_path": ("foxglove.PosesInFrame", ON_CHANGE),
    "/nav/key_nodes": ("foxglove.SceneUpdate", ON_CHANGE),
    "/log": ("foxglove.Log", EVENTS),
    "/tf": ("foxglove.FrameTransform", PER_CYCLE_PLUS_FINAL),
    "/robot/pose": ("foxglove.PoseInFrame", PER_CYCLE_PLUS_FINAL),
    "/robot/footprint": ("foxglove.SceneUpdate", PER_CYCLE),
    "/nav/local_goal": ("foxglove.SceneUpdate", PER_CYCLE),
    "/nav/trajectory": ("foxglove.PosesInFrame", PER_CYCLE),
    "/nav/samples": ("foxglove.SceneUpdate", PER_CYCLE),
    "/obstacles/moving": ("foxglove.SceneUpdate", PER_CYCLE),
    "/map/sensed": ("foxglove.SceneUpdate", PER_CYCLE),
    "/nav/cycle": ("safenav.Cycle", PER_CYCLE),
}

JSON_TYPES = {
    "number": (int, float),
    "integer": (int,),
    "string": (str,),
    "boolean": (bool,),
    "null": (type(None),),
}


class JsonSchemaDecoderFactory(BaseDecoderFactory):
    """Decodes `json` messages and checks them against their `jsonschema` (types of every
    declared property, all present)."""

    def decoder_for(self, message_encoding, schema):
        if message_encoding != "json" or schema is None or schema.encoding != "jsonschema":
            return None
        props = json.loads(schema.data)["properties"]

        def decode(data):
            obj = json.loads(data)
            for name, spec in props.items():
                if name not in obj:
                    raise ValueError(f"{schema.name}: field {name} missing")
                kinds = spec["type"] if isinstance(spec["type"], list) else [spec["type"]]
                value = obj[name]
                ok = any(
                    isinstance(value, JSON_TYPES[k]) and not (k in ("number", "integer") and isinstance(value, bool))
                    for k in kinds
                )
                if not ok:
                    raise ValueError(f"{schema.name}: field {name} = {value!r} is not {kinds}")
            return obj

        return decode


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("file")
    ap.add_argument("--cycles", type=int, required=True)
    ap.add_argument("--outcome", required=True)
    ap.add_argument("--goal", required=True)
    ap.add_argument("--tolerance", type=float, required=True)
    ap.add_argument("--no-samples", action="store_true")
    args = ap.parse_args()
    gx, gy = (float(v) for v in args.goal.split(","))
    expected = {t: s for t, s in TOPICS.items() if not (args.no_samples and t == "/nav/samples")}

    failures = []
    fail = failures.append
    counts = Counter()
    last_time = -1
    last_pose = None
    last_log = None
    cycle_indices = []
    total = 0
    with open(args.file, "rb") as f:
        reader = make_reader(f, decoder_factories=[ProtobufDecoderFactory(), JsonSchemaDecoderFactory()])
        summary = reader.get_summary()
        if summary is None:
            fail("no summary section: the file was not finalised")
            summary_topics = {}
        else:
            summary_topics = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        if set(summary_topics) != set(expected):
            fail(f"channels {sorted(summary_topics)} != documented {sorted(expected)}")
        for topic, schema in summary_topics.items():
            if topic in expected and expected[topic][0] != schema:
                fail(f"{topic}: schema {schema}, documented {expected[topic][0]}")
        # File order (not sorted by time): times must already be non-decreasing.
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            total += 1
            counts[channel.topic] += 1
            if message.log_time < last_time:
                fail(f"{channel.topic}: log time {message.log_time} < previous {last_time}")
            last_time = message.log_time
            if message.publish_time != message.log_time:
                fail(f"{channel.topic}: publish time != log time")
            stamp = getattr(decoded, "timestamp", None)
            if stamp is not None and hasattr(stamp, "seconds"):
                ns = stamp.seconds * 1_000_000_000 + stamp.nanos
                if ns != message.log_time:
                    fail(f"{channel.topic}: header stamp {ns} != log time {message.log_time}")
            if channel.topic == "/robot/pose":
                if decoded.frame_id != "map":
                    fail(f"/robot/pose frame {decoded.frame_id!r}")
                last_pose = (decoded.pose.position.x, decoded.pose.position.y)
            elif channel.topic == "/log":
                last_log = decoded.message
            elif channel.topic == "/nav/cycle":
                cycle_indices.append(decoded["cycle"])
                for key in ("v_m_s", "omega_rad_s", "clearance_walls_m", "t_s"):
                    if not math.isfinite(decoded[key]):
                        fail(f"/nav/cycle.{key} not finite")
            elif channel.topic in ("/map", "/map/clearance"):
                rows = len(decoded.data) // max(decoded.row_stride, 1)
                if rows * decoded.row_stride != len(decoded.data) or decoded.row_stride != decoded.column_count * decoded.cell_stride:
                    fail(f"{channel.topic}: data of {len(decoded.data)} bytes does not fit the strides")
        if summary is not None and summary.statistics.message_count != total:
            fail(f"statistics say {summary.statistics.message_count} messages, read {total}")
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}

    for topic, (_, cadence) in expected.items():
        n = counts[topic]
        want = {ONCE: 1, PER_CYCLE: args.cycles, PER_CYCLE_PLUS_FINAL: args.cycles + 1}.get(cadence)
        if want is not None and n != want:
            fail(f"{topic}: {n} messages, expected {want} ({args.cycles} control cycles)")
        if cadence in (ON_CHANGE, EVENTS) and n < 1:
            fail(f"{topic}: no message")
    if cycle_indices != list(range(args.cycles)):
        fail("/nav/cycle: cycle indices are not 0..N-1 in order")
    if last_log is None or not last_log.startswith(f"outcome: {args.outcome} "):
        fail(f"last /log message {last_log!r} does not give the outcome {args.outcome}")
    run = metadata.get("safenav.run")
    if run is None:
        fail("no safenav.run metadata")
    else:
        if run.get("outcome") != args.outcome:
            fail(f"metadata outcome {run.get('outcome')} != {args.outcome}")
        if run.get("control_cycles") != str(args.cycles):
            fail(f"metadata control_cycles {run.get('control_cycles')} != {args.cycles}")
    if args.outcome == "reached":
        if last_pose is None:
            fail("no pose")
        else:
            d = math.hypot(last_pose[0] - gx, last_pose[1] - gy)
            if d > args.tolerance + 1e-9:
                fail(f"last pose {last_pose} is {d:.3f} m from the goal ({gx}, {gy}), tolerance {args.tolerance}")

    for f_ in failures:
        print(f"check_mcap: {f_}", file=sys.stderr)
    print(f"check_mcap: {args.file}: {total} messages on {len(counts)} channels, {args.cycles} cycles, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
