"""Quality layers of format version 2 (format.md 15.3): the layer table, the key's layer,
the layer-major chunk order, the layer to decode, and the coefficients from layers 0..q.

API
  LAYER_FLAG = 1                                    prefix flag bit 0: the header has a layer table
  check_flags(version, flags) -> bool               validate the prefix flags; True if a table follows
  check_codec(stream)                               the flag only on lossy FKBC / DWT (FormatError)
  read_table(r, stream)                             after `levels`: sets stream.layers (Q),
                                                    .layer_steps (R_0..R_(Q-1)), .layer_errors
                                                    ((levels + 1) x Q x [max, mean] floats)
  no_table(stream)                                  Q = 1, steps [1], no error table
  check_key_layer(stream, layer, at, i)             a layer >= Q is corrupt (FormatError)
  chunk_index(stream, Sg, layer, level, segment)    the chunk of (layer, level, segment)
  decode_layer(stream, layer) -> int                the last layer read: None or beyond the last =
                                                    the last; negative: FormatError
  add_layer(cum, d, R, start, size)                cum[i] += d[i] * R over one band (exact ints)
"""
import math
import struct

from . import container

LAYER_FLAG = 1
MAX_LAYERS = 16
MAX_STEP = 1 << 16
LIMIT = 1 << 50


def check_flags(version, flags):
    if version >= 2 and flags & ~LAYER_FLAG == 0:
        return bool(flags & LAYER_FLAG)
    if flags != 0:
        raise container.FormatError("stream offset 6: flags must be 0")
    return False


def check_codec(stream):
    if not (stream.mode != 0 and stream.codec in (3, 5)):
        raise container.FormatError("stream offset 6: quality layers are used only by lossy FKBC and DWT "
                          "streams")


def no_table(stream):
    stream.layers = 1
    stream.layer_steps = [1]
    stream.layer_errors = None


def read_table(r, stream):
    at = r.pos
    Q = r.u8()
    if not 1 <= Q <= MAX_LAYERS:
        raise container.FormatError("stream offset %d: layer count %d not in 1..%d" % (at, Q, MAX_LAYERS))
    steps = []
    for q in range(Q):
        at = r.pos
        R = r.varint()
        if not 1 <= R <= MAX_STEP or (steps and R >= steps[-1]):
            raise container.FormatError("stream offset %d: layer %d step %d (steps decrease from <= 2^16 "
                              "to >= 1)" % (at, q, R))
        steps.append(R)
    errors = []
    for _ in range((stream.levels + 1) * Q):
        pair = struct.unpack("<2f", r.take(8))
        if not all(math.isfinite(v) and v >= 0 for v in pair):
            raise container.FormatError("stream offset %d: layer error not finite and >= 0" % (r.pos - 8))
        errors.append(list(pair))
    stream.layers = Q
    stream.layer_steps = steps
    stream.layer_errors = errors


def check_key_layer(stream, layer, at, i):
    if layer >= stream.layers:
        raise container.FormatError("stream offset %d: chunk %d: layer %d is beyond the stream's %d layers"
                          % (at, i, layer, stream.layers))


def chunk_index(stream, Sg, layer, level, segment):
    K = stream.levels
    return layer * (K + 1) * Sg + (K - level) * Sg + segment


def decode_layer(stream, layer):
    if layer is None:
        return stream.layers - 1
    if layer < 0:
        raise container.FormatError("layer %d is negative" % layer)
    return min(layer, stream.layers - 1)


def add_layer(cum, d, R, start, size):
    """cum[i] += d[i] * R for i in start..start + size - 1; |d[i] x R| <= 2^50 is the caller's."""
    for i in range(start, start + size):
        cum[i] += d[i] * R
