#!/usr/bin/python3
"""Second decoder of the sqlite-motion stream format (versions 1 and 2), written from docs/format.md.

Usage:
  decode.py --golden DIR        decode every stream of DIR/MANIFEST and compare the three hashes
                                (five for a layered stream: also its layer-0 decode, whole, level 1)
  decode.py FILE.mot [--level L] print header summary and the first rows
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from motion_ref import container, decoder  # noqa: E402
from motion_ref.container import doubles_bytes, fnv1a64, FormatError  # noqa: E402


def hashes(stream, layered=False):
    """Yield (name, hash-or-exception) of the three golden checks, and with `layered` the two of
    a layered stream's layer-0 decode (whole, level 1; format.md 15.3)."""
    def rows_hash(level=0, layer=None):
        return fnv1a64(doubles_bytes(v for row in decoder.decode(stream, level=level, layer=layer)
                                     for v in row))

    def whole():
        return rows_hash()

    def level1():
        return rows_hash(level=1)

    def traj():
        node = decoder.golden_node(stream.skeleton)
        return fnv1a64(doubles_bytes(v for p in decoder.trajectory(stream, node) for v in p))
    checks = [("whole", whole), ("level1", level1), ("trajectory", traj)]
    if layered:
        checks += [("layer0", lambda: rows_hash(layer=0)),
                   ("layer0-l1", lambda: rows_hash(level=1, layer=0))]
    for name, f in checks:
        try:
            yield name, f()
        except decoder.Unsupported as ex:
            yield name, ex
        except (FormatError, ValueError, IndexError, KeyError, ZeroDivisionError) as ex:
            yield name, ex


def run_golden(d):
    bad = 0
    t_all = time.time()
    with open(os.path.join(d, "MANIFEST")) as fh:
        lines = [l.split() for l in fh if l.strip() and not l.startswith("#")]
    for parts in lines:
        fname, frames = parts[0], int(parts[1])
        want = [int(h, 16) for h in parts[2:]]     # 3 hashes, 5 for a layered stream (15.3)
        t0 = time.time()
        with open(os.path.join(d, fname), "rb") as fh:
            data = fh.read()
        try:
            stream = container.parse_stream(data)
        except FormatError as ex:
            print("%-32s %-10s MISMATCH (parse: %s)" % (fname, "header", ex))
            bad += 1
            continue
        except container.Unsupported as ex:
            print("%-32s %-10s unsupported (%s)" % (fname, "header", ex))
            bad += 1
            continue
        if stream.frames != frames:
            print("%-32s %-10s MISMATCH (frames %d, manifest %d)" % (fname, "frames", stream.frames, frames))
            bad += 1
        if len(want) not in (3, 5):
            print("%-32s %-10s MISMATCH (manifest: %d hashes)" % (fname, "manifest", len(want)))
            bad += 1
            continue
        for (name, got), w in zip(hashes(stream, len(want) == 5), want):
            if isinstance(got, decoder.Unsupported):
                print("%-32s %-10s unsupported (%s)" % (fname, name, got))
                bad += 1
            elif isinstance(got, Exception):
                print("%-32s %-10s MISMATCH (%s: %s)" % (fname, name, type(got).__name__, got))
                bad += 1
            elif got != w:
                print("%-32s %-10s MISMATCH (got %x, want %x)" % (fname, name, got, w))
                bad += 1
            else:
                print("%-32s %-10s ok %x" % (fname, name, got))
        print("%-32s %.2f s" % (fname, time.time() - t0))
    print("total %.2f s, %d failing checks" % (time.time() - t_all, bad))
    return 1 if bad else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--golden", metavar="DIR")
    ap.add_argument("file", nargs="?")
    ap.add_argument("--level", type=int, default=0)
    ap.add_argument("--layer", type=int, default=None, help="quality layer (15.3); default: all")
    a = ap.parse_args()
    if a.golden:
        return run_golden(a.golden)
    if not a.file:
        ap.error("give --golden DIR or a FILE")
    with open(a.file, "rb") as fh:
        s = container.parse_stream(fh.read())
    print("codec %s mode %d frames %d C %d segment_frames %d levels %d layers %d chunks %d" % (
        container.CODEC_NAMES[s.codec], s.mode, s.frames, s.skeleton.C, s.segment_frames,
        s.levels, s.layers, len(s.chunks)))
    rows = decoder.decode(s, level=a.level, layer=a.layer)
    for row in rows[:3]:
        print(" ".join(repr(v) for v in row[:12]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
