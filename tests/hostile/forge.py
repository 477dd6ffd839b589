"""Motion streams re-written with other counts and correct CRCs (docs/format.md, sections 1-4).

The streams are parsed by the reference decoder's container layer
(tools/reference/motion_ref/container.py); only the writing is here.

    parts(data) -> Parts             the header fields, skeleton section, params and chunks
    write(p) -> bytes                a stream of those parts (header CRC computed)
    lengthened(data, segments)       the segments repeated to `segments` segments
    claiming_frames(data, frames)    a one-segment stream whose index claims `frames` frames
    with_skeleton(data, section)     the stream with another skeleton section
    skeleton_section(nodes)          the section of nodes (name, parent, is_end, channels)
"""
import copy
import os
import struct
import sys

import zstandard

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "reference"))
from motion_ref import container  # noqa: E402
from motion_ref.container import ByteReader, crc32c  # noqa: E402


def varint(n):
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        out.append(b | (0x80 if n else 0))
        if not n:
            return bytes(out)


class Parts:
    """stream: the parsed container.Stream; section: the skeleton section's S bytes;
    chunks: [(first_frame, frames, level, bytes)] in index order."""


def parts(data):
    s = container.parse_stream(data)
    p = Parts()
    p.stream = s
    # The skeleton size follows the fixed fields and the two varints (section 2).
    at = 12 + 2 + 32 + len(varint(s.frames)) + 8 + len(varint(s.segment_frames)) + 1
    r = ByteReader(data, at)
    size = r.varint()
    p.section = r.take(size)
    p.chunks = [(e.first_frame, e.frames, e.level, s.chunk_bytes(i)) for i, e in enumerate(s.chunks)]
    # Version 2: each chunk's key (layer, coder id: section 15.1) goes with its bytes.
    p.keys = {s.chunk_bytes(i): e.layer | (e.coder << 4) for i, e in enumerate(s.chunks)}
    return p


def write(p):
    s = p.stream
    body = bytearray(struct.pack("<BBdddd", s.mode, s.position_rule, s.step, s.max_error, s.shell, s.lam))
    body += varint(s.frames) + struct.pack("<d", s.frame_time) + varint(s.segment_frames) + bytes([s.levels])
    body += varint(len(p.section)) + p.section + varint(len(s.params)) + s.params + varint(len(p.chunks))
    for first, frames, level, data in p.chunks:
        key = bytes([p.keys.get(data, 0)]) if s.version >= 2 else b""
        body += varint(first) + varint(frames) + bytes([level]) + key + varint(len(data)) + struct.pack("<I", crc32c(data))
    size = 12 + len(body) + 4
    head = b"MOTN" + bytes([s.version, s.codec]) + struct.pack("<HI", s.flags, size) + bytes(body)
    return head + struct.pack("<I", crc32c(head)) + b"".join(c[3] for c in p.chunks)


def _progressive(s):
    return s.codec in (container.FKBC, container.DWT) and s.mode != container.LOSSLESS


def _with_geometry(s, frames, segment_frames):
    """The progressive parameter block with N0 = frames and S0 = segment_frames (11.1; B = 0)."""
    r = ByteReader(s.params)
    base, _, _ = r.varint(), r.varint(), r.varint()
    assert base == 0, "a preview stream (B > 0) is not forged here"
    return varint(0) + varint(frames) + varint(segment_frames) + r.take(r.left())


def lengthened(data, segments):
    """A stream of full, identical segments (a static clip of whole segments) repeated to
    `segments` segments: what `motion encode` writes for the longer clip."""
    p = parts(data)
    s = copy.copy(p.stream)
    seg = s.segment_frames
    assert s.frames % seg == 0, "the segments must all be full"
    by_level = {}
    for first, frames, level, chunk in p.chunks:
        by_level.setdefault(level, set()).add(chunk)
    assert all(len(v) == 1 for v in by_level.values()), "the segments must all be identical"
    s.frames = segments * seg
    if _progressive(s):
        s.params = _with_geometry(s, s.frames, seg)
    order = sorted(by_level, reverse=True) if _progressive(s) else [0]
    p.chunks = [(k * seg, seg, level, next(iter(by_level[level]))) for level in order for k in range(segments)]
    p.stream = s
    return write(p)


def claiming_frames(data, frames):
    """A one-segment stream whose header and chunks claim `frames` frames over the same bytes."""
    p = parts(data)
    s = copy.copy(p.stream)
    assert len({c[0] for c in p.chunks}) == 1, "one segment only"
    s.frames = frames
    if _progressive(s):
        unit = 1 << s.levels
        s.segment_frames = -(-frames // unit) * unit
        s.params = _with_geometry(s, frames, s.segment_frames)
    else:
        s.segment_frames = frames
    p.chunks = [(0, frames, level, chunk) for _, _, level, chunk in p.chunks]
    p.stream = s
    return write(p)


def most_frames(data):
    """The most frames the index rule lets the stream's smallest chunk claim (section 4)."""
    p = parts(data)
    channels = max(1, p.stream.skeleton.C)
    return min((728 * len(c[3]) + 65536) // channels for c in p.chunks)


def with_skeleton(data, section):
    p = parts(data)
    p.section = section
    return write(p)


def skeleton_section(nodes):
    """nodes: [(name, parent index or -1, is_end, [channel ids 0..5])], offsets (0, 1, 0)."""
    raw = bytearray(varint(len(nodes)))
    for name, parent, is_end, channels in nodes:
        name = name.encode()
        raw += varint(len(name)) + name + varint(parent + 1) + bytes([1 if is_end else 0])
        raw += struct.pack("<ddd", 0, 1, 0) + bytes([len(channels)]) + bytes(channels)
    return varint(len(raw)) + zstandard.ZstdCompressor(level=3).compress(bytes(raw))
