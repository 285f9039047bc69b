"""Reads viser's WebSocket frames (base64, one per line on stdin) and prints
the scene node names their messages carry, one per line. A frame is two
little-endian uint64 sizes, a zstd-compressed msgpack map with `messages`,
then raw buffers (viser 1.1.1's wire format, viser/infra/_infra.py)."""

import base64
import sys

import msgspec
import zstandard

names = set()
for line in sys.stdin:
    frame = base64.b64decode(line.strip())
    if len(frame) < 16:
        continue
    size = int.from_bytes(frame[0:8], "little")
    compressed = int.from_bytes(frame[8:16], "little")
    inner = zstandard.ZstdDecompressor().decompress(frame[16 : 16 + compressed], max_output_size=size)
    for message in msgspec.msgpack.decode(inner).get("messages", []):
        if isinstance(message, dict) and isinstance(message.get("name"), str):
            names.add(message["name"])
print("\n".join(sorted(names)))
