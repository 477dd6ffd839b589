"""What a decode returns (format.md 13).

API
  class Unsupported(Exception)                       no registered decoder for the stream's codec/mode
  allowed_levels(stream) -> range
  decode(stream, first=0, last=None, level=0, layer=None) -> list of rows (C floats each)
                                                     layer: quality layer (15.3), None or beyond the
                                                     last = full quality, negative: FormatError
  trajectory(stream, node, first=0, last=None) -> list of [x, y, z]
  golden_node(skel) -> node index   first end effector's first End-Site child (or itself)
"""
from . import codecs, layers
from .kinematics import node_position
from .container import FormatError, Unsupported  # noqa: F401  (Unsupported: re-exported)


def _get(stream, key):
    try:
        fn = codecs.lookup(stream.codec, stream.mode, key)
    except ImportError as ex:
        raise Unsupported("codec %d mode %d: %s" % (stream.codec, stream.mode, ex))
    return fn


def allowed_levels(stream):
    if codecs.is_progressive(stream):
        return range(0, stream.levels + 1)
    l = 0                                   # floor(log2 frames): largest l with 2^l <= frames
    while l < 30 and 2 ** (l + 1) <= stream.frames:
        l += 1
    return range(0, l + 1)


def decode(stream, first=0, last=None, level=0, layer=None):
    if last is None:
        last = stream.frames - 1
    if not (0 <= first <= last < stream.frames):
        raise FormatError("bad frame range")
    if level not in allowed_levels(stream):
        raise FormatError("level %d not allowed" % level)
    layer = layers.decode_layer(stream, layer)
    step = 1 << level
    if -(-first // step) * step > last:
        raise FormatError("frames %d..%d hold no frame of level %d" % (first, last, level))
    out = []
    if codecs.is_progressive(stream):
        fn = _get(stream, "progressive")
        if fn is None:
            raise Unsupported("codec %d mode %d" % (stream.codec, stream.mode))
        S = stream.segment_frames
        Sg = -(-stream.frames // S)
        step = 1 << level
        for s in range(first // S, min(Sg - 1, last // S) + 1):
            rows = fn(stream, s, level, layer)
            for k, row in enumerate(rows):
                fr = s * S + k * step
                if first <= fr <= last:
                    out.append(row)
        return out
    fn = _get(stream, "segment")
    if fn is None:
        raise Unsupported("codec %d mode %d" % (stream.codec, stream.mode))
    step = 1 << level
    for i, e in enumerate(stream.chunks):
        if e.level != 0 or e.first_frame + e.frames <= first or e.first_frame > last:
            continue
        rows = fn(stream, i)
        if len(rows) != e.frames:
            raise FormatError("segment decoder returned %d rows, expected %d" % (len(rows), e.frames))
        for k, row in enumerate(rows):
            fr = e.first_frame + k
            if first <= fr <= last and fr % step == 0:
                out.append(row)
    return out


def trajectory(stream, node, first=0, last=None):
    if last is None:
        last = stream.frames - 1
    fn = _get(stream, "trajectory")
    if fn is not None:
        t = fn(stream, node, first, last)
        if t is not None:
            return [list(p) for p in t]
    rows = decode(stream, first, last, 0)
    skel = stream.skeleton
    return [node_position(skel, row, stream.position_rule, node) for row in rows]


def golden_node(skel):
    ee = skel.end_effectors[0]
    for c in skel.nodes[ee].children:
        if skel.nodes[c].is_end:
            return c
    return ee
