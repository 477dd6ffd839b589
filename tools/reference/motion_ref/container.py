"""Container layer of the motion stream format, versions 1 and 2 (format.md sections 0-4, 15.1).

API
  crc32c(data: bytes, crc: int = 0) -> int        CRC-32C (Castagnoli); crc32c(b'123456789') == 0xE3069283
                                                  pass a previous result as `crc` to continue a running CRC
  crc32c_doubles(values) -> int                    CRC-32C of the doubles' 8-byte LE encodings (0 if empty)
  doubles_bytes(values) -> bytes                   little-endian f64 encoding of an iterable of floats
  fnv1a64(data: bytes) -> int                      FNV-1a 64 (basis 0xcbf29ce484222325, prime 0x100000001b3)
  class FormatError(Exception)                     every decode failure (carries a message)
  class Unsupported(Exception)                     a feature this reader does not read
  class ByteReader(data, pos=0, end=None)          .u8() .i8() .u16() .u32() .f64() .varint() .take(n)
                                                   .left() .pos .end ; raises FormatError on overrun
                                                   .count(what): varint <= left(), else FormatError(what)
  class Node      fields: name(bytes) parent(int, -1 root) is_end(bool) offset(tuple of 3 floats)
                          channels(list of ids 0..5) first_channel(int) children(list of int)
                          joint_index(int layout index, -1 for End Sites)
  class Skeleton  fields: nodes(list[Node]) C(int channel count) joints(list of node idx, layout order)
                          end_effectors(list of node idx) channel_node(list: channel -> node idx)
                          channel_ids(list: channel -> id 0..5)
                          position_channels(list of (channel, node idx, axis), channel order)
                  methods: chain_to(n) -> list of node idx root first
                           rotation_channels(i) -> [(channel, axis)] of node i, channel order
                           is_position_channel(c) -> bool ; axis(c) -> int (id mod 3)
  parse_skeleton(raw: bytes) -> Skeleton           parse the decompressed R bytes (section 3)
  class ChunkEntry fields: first_frame frames level layer coder (15.1, 15.3; 0, 0 in version 1)
                          key_at (stream offset of the key byte, None in version 1) size crc
                          offset (absolute byte offset in the stream)
  class Stream    fields: data(bytes) version codec flags header_size mode position_rule step max_error
                          shell lam frames frame_time segment_frames levels skeleton(Skeleton)
                          layers layer_steps layer_errors (15.3, layers.py; 1, [1], None without)
                          params(bytes) chunks(list[ChunkEntry]) cache(dict, free for codecs to memoise
                          parsed params etc.)
                  methods: chunk_bytes(i) -> bytes (checked against the entry's CRC, FormatError if not)
                           cached(key, build) -> cache[key], computed by build(stream) on first use
  parse_stream(data: bytes) -> Stream              parse & validate prefix, header, skeleton, index
Codec ids: SPBLF=1 IKBP=2 FKBC=3 IBKF=4 DWT=5. Modes: LOSSLESS=0 STEP=1 MAX_ERROR=2.
"""
import math
import struct

import zstandard

from . import layers

SPBLF, IKBP, FKBC, IBKF, DWT = 1, 2, 3, 4, 5
LOSSLESS, STEP, MAX_ERROR = 0, 1, 2
CODEC_NAMES = {1: "SPBLF", 2: "IKBP", 3: "FKBC", 4: "IBKF", 5: "DWT"}


class FormatError(Exception):
    pass


class Unsupported(Exception):
    """A valid stream using a feature this reader does not read."""


# ---------------------------------------------------------------- CRC-32C
def _make_table():
    t = []
    for i in range(256):
        c = i
        for _ in range(8):
            c = (c >> 1) ^ 0x82F63B78 if c & 1 else c >> 1
        t.append(c)
    return t


_CRC_TABLE = _make_table()


def crc32c(data, crc=0):
    """CRC-32C of `data`; `crc` continues a previous result (0 to start)."""
    c = crc ^ 0xFFFFFFFF
    t = _CRC_TABLE
    for b in data:
        c = t[(c ^ b) & 0xFF] ^ (c >> 8)
    return c ^ 0xFFFFFFFF


def doubles_bytes(values):
    values = list(values)
    return struct.pack("<%dd" % len(values), *values)


def crc32c_doubles(values):
    return crc32c(doubles_bytes(values))


def fnv1a64(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


# ---------------------------------------------------------------- bytes
class ByteReader:
    def __init__(self, data, pos=0, end=None):
        self.data = data
        self.pos = pos
        self.end = len(data) if end is None else end

    def left(self):
        return self.end - self.pos

    def count(self, what):
        """A varint count of items of one byte or more: FormatError(what) if above left()."""
        n = self.varint()
        if n > self.left():
            raise FormatError(what)
        return n

    def take(self, n):
        if n < 0 or self.pos + n > self.end:
            raise FormatError("stream offset %d: truncated (%d bytes wanted)" % (self.pos, n))
        b = self.data[self.pos:self.pos + n]
        self.pos += n
        return bytes(b)

    def u8(self):
        return self.take(1)[0]

    def i8(self):
        v = self.u8()
        return v - 256 if v >= 128 else v

    def u16(self):
        return struct.unpack("<H", self.take(2))[0]

    def u32(self):
        return struct.unpack("<I", self.take(4))[0]

    def f64(self):
        return struct.unpack("<d", self.take(8))[0]

    def varint(self):
        start = self.pos
        v = 0
        for i in range(10):
            b = self.u8()
            if i == 9 and b > 1:
                raise FormatError("stream offset %d: varint too large" % start)
            v |= (b & 0x7F) << (7 * i)
            if not b & 0x80:
                return v
        raise FormatError("stream offset %d: varint too long" % start)


# ---------------------------------------------------------------- skeleton
class Node:
    __slots__ = ("name", "parent", "is_end", "offset", "channels", "first_channel",
                 "children", "joint_index")

    def __repr__(self):
        return "Node(%r, parent=%d, end=%s, ch=%s)" % (self.name, self.parent, self.is_end, self.channels)


class Skeleton:
    def __init__(self, nodes):
        self.nodes = nodes
        c = 0
        self.joints = []
        self.channel_node = []
        self.channel_ids = []
        for i, n in enumerate(nodes):
            n.children = []
            n.first_channel = c
            c += len(n.channels)
            for ch in n.channels:
                self.channel_node.append(i)
                self.channel_ids.append(ch)
            if n.is_end:
                n.joint_index = -1
            else:
                n.joint_index = len(self.joints)
                self.joints.append(i)
        self.C = c
        for i, n in enumerate(nodes):
            if n.parent >= 0:
                nodes[n.parent].children.append(i)
        self.end_effectors = [i for i, n in enumerate(nodes)
                              if not n.is_end and all(nodes[k].is_end for k in n.children)]
        self.position_channels = [(c, self.channel_node[c], ch)
                                  for c, ch in enumerate(self.channel_ids) if ch < 3]

    def chain_to(self, n):
        out = []
        while n >= 0:
            out.append(n)
            n = self.nodes[n].parent
        out.reverse()
        return out

    def rotation_channels(self, i):
        """[(channel index, axis)] of node i's rotation channels, channel order."""
        n = self.nodes[i]
        return [(n.first_channel + k, ch % 3) for k, ch in enumerate(n.channels) if ch >= 3]

    def is_position_channel(self, c):
        return self.channel_ids[c] < 3

    def axis(self, c):
        return self.channel_ids[c] % 3


def parse_skeleton(raw):
    r = ByteReader(raw)
    count = r.varint()
    if count > 100000:
        raise FormatError("skeleton: too many nodes")
    nodes = []
    for i in range(count):
        n = Node()
        ln = r.varint()
        if ln > 4096:
            raise FormatError("skeleton: name too long")
        n.name = r.take(ln)
        p1 = r.varint()
        if p1 > i:
            raise FormatError("skeleton: parent does not precede node")
        n.parent = p1 - 1
        if n.parent >= 0 and nodes[n.parent].is_end:
            raise FormatError("skeleton: parent is an End Site")
        n.is_end = r.u8() != 0
        n.offset = (r.f64(), r.f64(), r.f64())
        if not all(math.isfinite(v) for v in n.offset):
            raise FormatError("skeleton: OFFSET not finite")
        cc = r.u8()
        if cc > 6 or (n.is_end and cc != 0):
            raise FormatError("skeleton: bad channel count")
        n.channels = [r.u8() for _ in range(cc)]
        if any(ch > 5 for ch in n.channels):
            raise FormatError("skeleton: bad channel id")
        pos = [ch for ch in n.channels if ch < 3]
        if len(pos) != len(set(pos)):
            raise FormatError("skeleton: repeated position channel")
        nodes.append(n)
    if r.left():
        raise FormatError("skeleton: bytes after the last node")
    return Skeleton(nodes)


# ---------------------------------------------------------------- stream
class ChunkEntry:
    __slots__ = ("first_frame", "frames", "level", "layer", "coder", "key_at", "size", "crc", "offset")

    def __repr__(self):
        return "Chunk(first=%d, frames=%d, level=%d, size=%d, off=%d)" % (
            self.first_frame, self.frames, self.level, self.size, self.offset)


class Stream:
    def cached(self, key, build):
        """self.cache[key], computed by build(self) on first use."""
        v = self.cache.get(key)
        if v is None:
            v = build(self)
            self.cache[key] = v
        return v

    def chunk_bytes(self, i):
        e = self.chunks[i]
        if e.offset + e.size > len(self.data):
            raise FormatError("stream offset %d: chunk %d truncated" % (e.offset, i))
        b = bytes(self.data[e.offset:e.offset + e.size])
        if crc32c(b) != e.crc:
            raise FormatError("stream offset %d: chunk %d CRC mismatch" % (e.offset, i))
        return b


def _read_key(r, s, i):
    """The version-2 chunk key (15.1) of chunk i of stream s: (layer, coder id)."""
    at = r.pos
    key = r.u8()
    layer, coder = key & 0x0F, key >> 4
    if coder > 1:
        raise FormatError("stream offset %d: chunk %d: unknown coder id %d" % (at, i, coder))
    layers.check_key_layer(s, layer, at, i)
    return layer, coder


def parse_stream(data):
    data = bytes(data)
    if len(data) < 12 or data[0:4] != b"MOTN":
        raise FormatError("stream offset 0: bad magic")
    s = Stream()
    s.data = data
    s.cache = {}
    s.version = data[4]
    # Version 2 (format.md 15): the chunk key (15.1) here, coder 1 in rans.py, IKBP
    # revision 2 in ikbp_rev2.py; sections 1-14 otherwise.
    if s.version == 0 or s.version > 2:
        raise FormatError("stream offset 4: bad version")
    s.codec = data[5]
    if s.codec not in CODEC_NAMES:
        raise FormatError("stream offset 5: bad codec id")
    s.flags = struct.unpack("<H", data[6:8])[0]
    has_table = layers.check_flags(s.version, s.flags)
    H = struct.unpack("<I", data[8:12])[0]
    if H < 16 or H > len(data):
        raise FormatError("stream offset 8: bad header size")
    s.header_size = H
    (crc,) = struct.unpack("<I", data[H - 4:H])
    if crc32c(data[0:H - 4]) != crc:
        raise FormatError("stream offset %d: header CRC mismatch" % (H - 4))
    r = ByteReader(data, 12, H - 4)
    s.mode = r.u8()
    if s.mode > 2:
        raise FormatError("stream offset 12: bad mode")
    s.position_rule = r.u8()
    if s.position_rule > 1:
        raise FormatError("stream offset 13: bad position rule")
    s.step = r.f64()
    s.max_error = r.f64()
    s.shell = r.f64()
    s.lam = r.f64()
    for v in (s.step, s.max_error, s.shell, s.lam):
        if not (math.isfinite(v) and v >= 0):
            raise FormatError("header: bad double")
    s.frames = r.varint()
    if not (1 <= s.frames <= 2**31 - 1):
        raise FormatError("header: bad frame count")
    s.frame_time = r.f64()
    if not (math.isfinite(s.frame_time) and s.frame_time > 0):
        raise FormatError("header: bad frame time")
    s.segment_frames = r.varint()
    if s.segment_frames > 2**31 - 1:
        raise FormatError("header: bad segment frames")
    s.levels = r.u8()
    if has_table:                       # 15.3
        layers.check_codec(s)
        layers.read_table(r, s)
    else:
        layers.no_table(s)
    S = r.count("header: skeleton size")
    sk = ByteReader(data, r.pos, r.pos + S)
    r.pos += S
    R = sk.varint()
    comp = sk.take(sk.left())
    if R > 2**30 or R > 64 * len(comp) + 65536:
        raise FormatError("skeleton: raw size too large")
    params = zstandard.get_frame_parameters(comp)
    if params.content_size != R:
        raise FormatError("skeleton: zstd frame size mismatch")
    raw = zstandard.ZstdDecompressor().decompress(comp, max_output_size=R)
    if len(raw) != R:
        raise FormatError("skeleton: size mismatch")
    s.skeleton = parse_skeleton(raw)
    P = r.varint()
    if P > r.left() or P > 2**28:
        raise FormatError("header: params size")
    s.params = r.take(P)
    N = r.varint()
    if N > r.left() // 8:
        raise FormatError("header: chunk count")
    off = H
    s.chunks = []
    for _ in range(N):
        e = ChunkEntry()
        e.first_frame = r.varint()
        e.frames = r.varint()
        e.level = r.u8()
        e.key_at = r.pos if s.version >= 2 else None
        e.layer, e.coder = _read_key(r, s, len(s.chunks)) if s.version >= 2 else (0, 0)
        if e.coder == 1 and not (s.mode == LOSSLESS or s.codec in (FKBC, DWT)):
            raise FormatError("stream offset %d: chunk %d: coder 1 outside a lossless, FKBC or DWT "
                              "stream" % (e.key_at, len(s.chunks)))
        e.size = r.varint()
        e.crc = r.u32()
        if e.first_frame > 2**31 - 1 or e.frames < 1 or e.first_frame + e.frames > s.frames:
            raise FormatError("chunk index: bad frame range")
        if e.level > s.levels or e.size > 2**32 - 1:
            raise FormatError("chunk index: bad level or size")
        if e.frames * max(1, s.skeleton.C) > 728 * e.size + 65536:
            raise FormatError("chunk index: chunk too small for its frames")
        e.offset = off
        off += e.size
        s.chunks.append(e)
    if r.left():
        raise FormatError("header: bytes after the chunk index")
    # every (level, layer) pair's chunks contiguous from frame 0 to the last frame (4, 15.3)
    for lv in range(s.levels + 1):
        for q in range(s.layers):
            nxt = 0
            for e in s.chunks:
                if e.level == lv and e.layer == q:
                    if e.first_frame != nxt:
                        raise FormatError("chunk index: level %d, layer %d not contiguous" % (lv, q))
                    nxt = e.first_frame + e.frames
            if nxt != s.frames:
                raise FormatError("chunk index: the chunks of level %d, layer %d cover frames "
                                  "0..%d of %d" % (lv, q, nxt - 1, s.frames))
    return s
