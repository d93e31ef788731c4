#!/usr/bin/env python3
"""Checks a `safenav simulate --live` server with a plain WebSocket client (PyPI `websockets`,
subprotocol foxglove.sdk.v1, formerly foxglove.websocket.v1): it must send serverInfo and advertise every documented
channel; after a subscription to /robot/pose it must send pose messages that decode as
foxglove.PoseInFrame (with the advertised protobuf schema). Then stops the server by PID.

Usage: check_live.py ws://HOST:PORT --pid PID [--messages N] [--timeout S]
"""
import argparse
import asyncio
import base64
import json
import os
import signal
import struct
import sys

import websockets
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

# The Foxglove WebSocket protocol's subprotocol: `foxglove.websocket.v1` is its historical name,
# `foxglove.sdk.v1` the one the foxglove crate's server (0.30) negotiates; same messages. We offer
# both and accept either (not v1.1, whose advertisements reference a schema table).
SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]
DOCUMENTED = {
    "/map", "/map/clearance", "/nav/global_path", "/nav/key_nodes", "/log", "/tf", "/robot/pose",
    "/robot/footprint", "/nav/local_goal", "/nav/trajectory", "/nav/samples", "/obstacles/moving",
    "/map/sensed", "/nav/cycle",
}


def message_class(schema_name, schema_b64):
    fds = descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(schema_b64))
    pool = descriptor_pool.DescriptorPool()
    for fd in fds.file:
        pool.Add(fd)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema_name))


async def check(url, want_messages):
    async with websockets.connect(url, subprotocols=SUBPROTOCOLS, max_size=None) as ws:
        if ws.subprotocol not in SUBPROTOCOLS:
            raise AssertionError(f"server chose subprotocol {ws.subprotocol!r}")
        server_info = None
        channels = {}
        while server_info is None or not DOCUMENTED <= {c["topic"] for c in channels.values()}:
            frame = await ws.recv()
            if isinstance(frame, bytes):
                continue
            msg = json.loads(frame)
            if msg["op"] == "serverInfo":
                server_info = msg
            elif msg["op"] == "advertise":
                for c in msg["channels"]:
                    channels[c["id"]] = c
        topics = {c["topic"] for c in channels.values()}
        if topics != DOCUMENTED:
            raise AssertionError(f"advertised {sorted(topics)} != documented {sorted(DOCUMENTED)}")
        pose = next(c for c in channels.values() if c["topic"] == "/robot/pose")
        if pose["encoding"] != "protobuf" or pose["schemaName"] != "foxglove.PoseInFrame":
            raise AssertionError(f"/robot/pose advertised as {pose['encoding']} {pose['schemaName']}")
        PoseInFrame = message_class(pose["schemaName"], pose["schema"])
        await ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 7, "channelId": pose["id"]}]}))
        got = []
        while len(got) < want_messages:
            frame = await ws.recv()
            if not isinstance(frame, bytes) or frame[0] != 0x01:
                continue
            sub_id, log_time = struct.unpack_from("<IQ", frame, 1)
            if sub_id != 7:
                raise AssertionError(f"message for subscription {sub_id}")
            p = PoseInFrame.FromString(frame[13:])
            if p.frame_id != "map":
                raise AssertionError(f"pose frame {p.frame_id!r}")
            got.append((log_time, p.pose.position.x, p.pose.position.y))
        times = [t for t, _, _ in got]
        if times != sorted(times):
            raise AssertionError(f"pose times go backwards: {times}")
        return f"{server_info['name']} ({ws.subprotocol})", len(channels), got


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("url")
    ap.add_argument("--pid", type=int, required=True)
    ap.add_argument("--messages", type=int, default=5)
    ap.add_argument("--timeout", type=float, default=60.0)
    args = ap.parse_args()
    try:
        name, n, got = asyncio.run(asyncio.wait_for(check(args.url, args.messages), args.timeout))
        print(f"check_live: server {name!r}, {n} channels advertised, {len(got)} poses received, "
              f"first at ({got[0][1]:.3f}, {got[0][2]:.3f})")
        code = 0
    except Exception as e:  # noqa: BLE001 - any failure is a test failure, with its reason
        print(f"check_live: {type(e).__name__}: {e}", file=sys.stderr)
        code = 1
    finally:
        # Stop the server we were given, by its PID.
        try:
            os.kill(args.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
    return code


if __name__ == "__main__":
    sys.exit(main())
