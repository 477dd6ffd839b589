"""Codec registry: which function decodes the chunks of a lossy (mode 1, 2) stream.

Lossless streams (mode 0) of every codec id are decoded by the channel coder
(channels.decode_segment) and never consult this registry.

REGISTRY maps codec id -> dict with any of these keys, each value "module:function"
(module relative to motion_ref, imported lazily so a missing module only makes that codec
"unsupported"):

  "segment":     f(stream, chunk_index) -> rows          non-progressive codecs (SPBLF, IKBP, IBKF):
                 decode level-0 chunk `chunk_index` (one whole segment); rows = list of F lists of
                 C floats (frame-major). Must verify the chunk's value checksum (raise FormatError).
  "progressive": f(stream, segment, level, layer) -> rows progressive codecs (FKBC, DWT): decode
                 segment `segment` at level L from quality layers 0..layer (format 11.5, 15.3, rows
                 by 11.6/11.7); rows = the segment's
                 level-L frames (k = 0.., original frame s*segment_frames + k*2^L), C floats each.
  "trajectory":  f(stream, node, first, last) -> list of (x, y, z) or None   optional override of
                 the trajectory (format 13: lossy IKBP tips from the chunk heads); return None to
                 fall back to forward kinematics of the level-0 decode.

Part B: add your entries below (e.g. 2: {"segment": "ikbp:decode_segment",
"trajectory": "ikbp:trajectory"}).
"""
import importlib

REGISTRY = {
    1: {"segment": "channels:decode_segment"},          # SPBLF quantised (format 7.1)
    4: {"segment": "ibkf:decode_segment"},              # IBKF (format 12)
    2: {"segment": "ikbp:decode_segment", "trajectory": "ikbp:trajectory"},   # IKBP (format 10)
    3: {"progressive": "progressive:decode_level"},     # FKBC (format 11, 11.6)
    5: {"progressive": "progressive:decode_level"},     # DWT (format 11, 11.7)
}

LOSSLESS = {"segment": "channels:decode_segment"}


def lookup(codec, mode, key):
    """The callable for (codec, mode, key), or None if not registered / not importable."""
    entry = LOSSLESS if mode == 0 else REGISTRY.get(codec)
    if not entry or key not in entry:
        return None
    mod, fn = entry[key].split(":")
    m = importlib.import_module("motion_ref." + mod)
    return getattr(m, fn)


def is_progressive(stream):
    return stream.mode != 0 and stream.codec in (3, 5)
