#!/usr/bin/python3
"""How far the SQL surface's views of one lossy stream lie from each other and
from the source (docs/sql.md, "What agrees with what"), measured on clips.

  /usr/bin/python3 tools/experiments/sql_agreement.py EXTENSION BVH... [--codecs ikbp,ibkf,...]
      [--levels 1,2,3]

For each clip and codec (the default max-error mode), per level L:
  bound     the stream's max_error
  src:pos   the stream's own frames (motion_positions(m, NULL, NULL, L)) against the
            source's frames k x 2^L
  src:prev  motion_preview(m, L) against the source
  pos:prev  motion_preview(m, L) against motion_positions(m, NULL, NULL, L)
  prev B    the preview's bytes
and for the library (motion_library with the same options), the `bvh` column
against motion_decode(clip) of the same row, for the level and for the range
frames 10..(frames / 2):
  lib:lvl / lib:rng   the largest position difference (joints and End Sites).
Distances are the largest Euclidean distance of any joint or End Site, in file
units. Prints one row per clip, codec and level.
"""
import argparse
import math
import sqlite3
import sys


def connect(extension):
    db = sqlite3.connect(":memory:")
    db.enable_load_extension(True)
    db.load_extension(extension)
    return db


def positions(db, m, *args):
    """{(frame, joint): (x, y, z)} of motion_positions(m, args...)."""
    marks = ", ".join("?" for _ in range(1 + len(args)))
    rows = db.execute(f"SELECT frame, joint, x, y, z FROM motion_positions({marks})", (m, *args))
    return {(f, j): (x, y, z) for f, j, x, y, z in rows}


def renumbered(p, stride, first=0):
    """Positions of a stream whose frame k is frame first + k x stride of the clip."""
    return {(first + f * stride, j): v for (f, j), v in p.items()}


def farthest(a, b):
    """The largest distance between the same (frame, joint) of a and b (which must match)."""
    assert a.keys() == b.keys(), (len(a), len(b))
    return max(math.dist(a[k], b[k]) for k in a)


def bvh_positions(db, bvh):
    return positions(db, db.execute("SELECT motion_encode(?, '{\"lossless\":true}')", (bvh,)).fetchone()[0])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("extension")
    ap.add_argument("clips", nargs="+")
    ap.add_argument("--codecs", default="ikbp,ibkf,spblf,fkbc,dwt")
    ap.add_argument("--levels", default="1,2,3")
    a = ap.parse_args()
    db = connect(a.extension)
    levels = [int(x) for x in a.levels.split(",")]
    print("clip codec L bound src:pos src:prev pos:prev prev_B lib:lvl lib:rng")
    for path in a.clips:
        bvh = open(path, encoding="utf-8", errors="surrogateescape").read()
        source = db.execute("SELECT motion_encode(?, '{\"lossless\":true}')", (bvh,)).fetchone()[0]
        exact = positions(db, source)
        name = path.rsplit("/", 1)[-1]
        for codec in a.codecs.split(","):
            options = f'{{"codec":"{codec}"}}'
            m = db.execute("SELECT motion_encode(?, ?)", (bvh, options)).fetchone()[0]
            bound = db.execute("SELECT json_extract(motion_info(?), '$.max_error')", (m,)).fetchone()[0]
            frames = db.execute("SELECT motion_frames(?)", (m,)).fetchone()[0]
            db.execute("DROP TABLE IF EXISTS lib")
            db.execute(f"CREATE VIRTUAL TABLE lib USING motion_library(name, options='{options}')")
            db.execute("INSERT INTO lib(name, motion) VALUES ('c', ?)", (m,))
            to = frames // 2
            bvh_r, clip_r = db.execute("SELECT bvh, clip FROM lib WHERE from_frame = 10 AND to_frame = ?",
                                       (to,)).fetchone()
            lib_range = farthest(renumbered(bvh_positions(db, bvh_r), 1, 10), renumbered(positions(db, clip_r), 1, 10))
            for level in levels:
                stride = 1 << level
                own = positions(db, m, None, None, level)
                source_l = {k: v for k, v in exact.items() if k[0] % stride == 0}
                preview = db.execute("SELECT motion_preview(?, ?)", (m, level)).fetchone()[0]
                prev = renumbered(positions(db, preview), stride)
                bvh_l, clip_l = db.execute("SELECT bvh, clip FROM lib WHERE level = ?", (level,)).fetchone()
                lib_level = farthest(bvh_positions(db, bvh_l), positions(db, clip_l))
                print(f"{name} {codec} {level} {bound:.4g} {farthest(own, source_l):.4g} "
                      f"{farthest(prev, source_l):.4g} {farthest(prev, own):.4g} {len(preview)} "
                      f"{lib_level:.4g} {lib_range:.4g}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
