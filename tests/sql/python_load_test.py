#!/usr/bin/env python3
"""The extension loaded into Python's sqlite3: every function and table function
against properties, on the project's synthetic clips and on a corpus clip.

usage: python_load_test.py EXTENSION MOTION CORPUS_DIR

EXTENSION is build/lib/motion.so, MOTION the `motion` command (its `demo`
writes the synthetic clips), CORPUS_DIR ../shared/corpus: its checks run when
cmu/01_01.bvh exists and fail under CI (CI set to anything) when it does not.
The sqlite3 shell (for sql/examples/clips.sql) and nm (for the exported symbols)
are required: without them the test fails, it does not leave their checks out.
Prints "N passed, N failed" and exits 1 on any failure.
"""
import math
import os
import random
import shutil
import sqlite3
import subprocess
import sys
import tempfile

EXTENSION, MOTION, CORPUS = (os.path.abspath(a) for a in sys.argv[1:4])
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import Checks, in_ci  # noqa: E402

checks = Checks(echo=True)
check = checks.check


def connect():
    db = sqlite3.connect(":memory:")
    db.enable_load_extension(True)
    db.load_extension(EXTENSION)
    db.enable_load_extension(False)
    return db


def error_of(db, sql, args=()):
    """The error message of running `sql`, or None when it succeeds."""
    try:
        db.execute(sql, args).fetchall()
    except sqlite3.Error as e:
        return str(e)
    return None


def bvh_values(text):
    """(frames, frame_time, rows of floats) of BVH text."""
    motion = text[text.index("MOTION"):].split("\n")
    frames = int(motion[1].split(":")[1])
    frame_time = float(motion[2].split(":")[1])
    rows = [[float(v) for v in line.split()] for line in motion[3:] if line.strip()]
    return frames, frame_time, rows


def channel_rows(db, m, *rng):
    """motion_channels as a list of per-frame value lists."""
    args = ", ".join("?" for _ in range(1 + len(rng)))
    out = {}
    for frame, value in db.execute(f"SELECT frame, value FROM motion_channels({args})", (m, *rng)):
        out.setdefault(frame, []).append(value)
    return [out[f] for f in sorted(out)]


def positions(db, m, *rng):
    """{(frame, joint): (x, y, z)} from motion_positions."""
    args = ", ".join("?" for _ in range(1 + len(rng)))
    return {(f, j): (x, y, z) for f, j, x, y, z in db.execute(f"SELECT * FROM motion_positions({args})", (m, *rng))}


def distance(a, b):
    return math.sqrt(sum((p - q) ** 2 for p, q in zip(a, b)))


def check_surface(db):
    want = {("motion_version", 0), ("motion_encode", 1), ("motion_encode", 2), ("motion_decode", 1),
            ("motion_decode", 2), ("motion_decode", 3), ("motion_preview", 2), ("motion_preview", 3), ("motion_info", 1),
            ("motion_frames", 1), ("motion_frame_time", 1), ("motion_duration", 1), ("motion_joint_count", 1),
            ("motion_codec", 1)}
    rows = db.execute("SELECT name, narg, flags FROM pragma_function_list WHERE name LIKE 'motion%'").fetchall()
    have = {(n, a) for n, a, _ in rows}
    check(want <= have, f"function list: missing {sorted(want - have)}")
    pure = 0x800 | 0x200000  # SQLITE_DETERMINISTIC | SQLITE_INNOCUOUS
    for name, narg, flags in rows:
        if (name, narg) in want:
            check(flags & pure == pure, f"{name}/{narg}: flags {flags:#x} lack deterministic|innocuous")
    modules = {r[0] for r in db.execute("SELECT name FROM pragma_module_list")}
    for m in ("motion_trajectory", "motion_positions", "motion_joints", "motion_channels"):
        check(m in modules, f"module {m} registered")
    nm = subprocess.run(["nm", "-D", "--defined-only", EXTENSION], capture_output=True, text=True)
    check(nm.returncode == 0, f"nm -D {EXTENSION}: exit {nm.returncode}: {nm.stderr}")
    exported = [line.split()[-1] for line in nm.stdout.splitlines() if " T " in line]
    check(exported == ["sqlite3_motion_init"], f"exported functions: {exported}")


def check_lossless(db, name, bvh):
    frames, frame_time, rows = bvh_values(bvh)
    m = db.execute("SELECT motion_encode(?, '{\"codec\":\"spblf\",\"lossless\":true}')", (bvh,)).fetchone()[0]
    again = db.execute("SELECT motion_encode(?, '{\"codec\":\"spblf\",\"lossless\":true}')", (bvh,)).fetchone()[0]
    check(m == again, f"{name}: encoding is deterministic")
    decoded = db.execute("SELECT motion_decode(?)", (m,)).fetchone()[0]
    check(decoded == bvh, f"{name}: motion_decode of the lossless stream is the BVH text written by the codec")
    f2, t2, rows2 = bvh_values(decoded)
    check((f2, t2) == (frames, frame_time) and rows2 == rows, f"{name}: lossless values equal the input")
    check(channel_rows(db, m) == rows, f"{name}: motion_channels equals the input values")
    info = db.execute("SELECT motion_frames(?1), motion_frame_time(?1), motion_duration(?1), motion_codec(?1),"
                      " json_extract(motion_info(?1), '$.frames')", (m,)).fetchone()
    check(info == (frames, frame_time, frames * frame_time, "spblf", frames), f"{name}: header functions {info}")
    # A range decodes to the same values as the slice of the whole.
    a, b = frames // 3, frames // 3 + frames // 4
    part = bvh_values(db.execute("SELECT motion_decode(?, ?, ?)", (m, a, b)).fetchone()[0])
    check(part[0] == b - a + 1 and part[2] == rows[a:b + 1], f"{name}: motion_decode range {a}..{b}")
    check(channel_rows(db, m, a, b) == rows[a:b + 1], f"{name}: motion_channels range {a}..{b}")
    # Level-L positions: frames k x 2^L in the clip's numbering, equal to level 0's.
    full = positions(db, m)
    for level in (1, 3):
        sub = positions(db, m, a, b, level)
        want_frames = [f for f in range(a, b + 1) if f % (1 << level) == 0]
        check(sorted({f for f, _ in sub}) == want_frames, f"{name}: level {level} frames")
        check(all(full[k] == v for k, v in sub.items()), f"{name}: level {level} positions equal level 0's")
    # A preview stream works with every other function and holds frames k x 2^L.
    p = db.execute("SELECT motion_preview(?, 2)", (m,)).fetchone()[0]
    pf, pt = db.execute("SELECT motion_frames(?1), motion_frame_time(?1)", (p,)).fetchone()
    check(pf == (frames + 3) // 4 and abs(pt - 4 * frame_time) < 1e-12, f"{name}: preview frames {pf}, time {pt}")
    check(channel_rows(db, p) == rows[::4], f"{name}: lossless preview values are every 4th frame")
    return m, full


def check_lossy(db, name, bvh, exact_positions, bound):
    m = db.execute("SELECT motion_encode(?, json_object('codec', 'ikbp', 'max_error', ?))", (bvh, bound)).fetchone()[0]
    check(db.execute("SELECT motion_codec(?)", (m,)).fetchone()[0] == "ikbp", f"{name}: ikbp stream")
    lossy = positions(db, m)
    worst = max(distance(lossy[k], exact_positions[k]) for k in exact_positions)
    check(worst <= bound * (1 + 1e-9), f"{name}: positions within the bound {bound}: {worst}")
    ends = db.execute("SELECT id, name FROM motion_joints(?) WHERE is_end_effector OR is_end_site", (m,)).fetchall()
    check(len(ends) > 0, f"{name}: end effectors listed")
    frames = db.execute("SELECT motion_frames(?)", (m,)).fetchone()[0]
    a, b = frames // 5, frames - 1
    for node, joint in ends:
        by_id = db.execute("SELECT frame, x, y, z FROM motion_trajectory(?, ?, ?, ?)", (m, node, a, b)).fetchall()
        by_name = db.execute("SELECT frame, x, y, z FROM motion_trajectory(?, ?, ?, ?)", (m, joint, a, b)).fetchall()
        check(by_id == by_name, f"{name}: trajectory of {joint} by id equals by name")
        check([r[0] for r in by_id] == list(range(a, b + 1)), f"{name}: trajectory frames of {joint}")
        gap = max(distance(r[1:], lossy[(r[0], joint)]) for r in by_id)
        check(gap <= 2 * bound * (1 + 1e-9), f"{name}: trajectory of {joint} vs motion_positions: {gap} > 2 x {bound}")
        truth = max(distance(r[1:], exact_positions[(r[0], joint)]) for r in by_id)
        check(truth <= bound * (1 + 1e-9), f"{name}: trajectory of {joint} within the bound: {truth}")
    return m


def check_errors(db, m):
    bad = {
        "random bytes": bytes(random.Random(5).randrange(256) for _ in range(64)),
        "truncated": m[:40],
        "corrupted chunk": m[:-10] + bytes([m[-10] ^ 0x40]) + m[-9:],
        "corrupted header": m[:20] + bytes([m[20] ^ 0x01]) + m[21:],
    }
    for what, blob in bad.items():
        for sql in ("SELECT motion_decode(?)", "SELECT count(*) FROM motion_positions(?)",
                    "SELECT count(*) FROM motion_channels(?)", "SELECT count(*) FROM motion_trajectory(?, 0)"):
            e = error_of(db, sql, (blob,))
            check(e is not None and e.startswith("motion: "), f"{what}: {sql}: {e}")
            if what != "random bytes":
                check(e is not None and "stream offset" in e, f"{what}: {sql}: no stream offset in {e!r}")
    frames = db.execute("SELECT motion_frames(?)", (m,)).fetchone()[0]
    for rng in ((5, 2), (0, frames), (-1, 3)):
        for sql in ("SELECT motion_decode(?, ?, ?)", "SELECT count(*) FROM motion_positions(?, ?, ?)",
                    "SELECT count(*) FROM motion_channels(?, ?, ?)"):
            e = error_of(db, sql, (m, *rng))
            check(e is not None and f"frame range {rng[0]}..{rng[1]}" in e, f"range {rng}: {sql}: {e}")
    e = error_of(db, "SELECT * FROM motion_trajectory(?, 'NoSuchJoint')", (m,))
    check(e == "motion: motion_trajectory: no joint named 'NoSuchJoint'", f"bad joint: {e}")
    e = error_of(db, "SELECT * FROM motion_trajectory(?)", (m,))
    check(e is not None and "missing argument joint" in e, f"missing joint: {e}")
    e = error_of(db, "SELECT motion_preview(?, 40)", (m,))
    check(e is not None and "level 40 is outside" in e, f"bad level: {e}")
    e = error_of(db, "SELECT motion_encode('HIERARCHY\nROOT')")
    check(e is not None and e.startswith("motion: bvh:2:"), f"bad BVH names the line: {e}")
    e = error_of(db, "SELECT motion_encode('x', '{\"codec\":1}')")
    check(e is not None and "options" in e, f"bad options: {e}")
    # Option messages quote whole characters (Python decodes them: a cut one raised
    # UnicodeDecodeError) and show a key's every character (a NUL cut the message).
    for options, want in (("é", "last read: 'é'"), ('{"é":1}', 'unknown key "é" (known: codec,'),
                          ('{"a\\u0000b":1}', 'unknown key "a\\u0000b" (known: codec,')):
        try:
            e = error_of(db, "SELECT motion_encode('x', ?)", (options,))
        except UnicodeDecodeError as u:
            e = f"not UTF-8: {u}"
        check(e is not None and want in e, f"options {options!r}: {e}")
    # SQLITE_LIMIT_LENGTH: a result over it fails with SQLITE_TOOBIG, not a larger value.
    limited = connect()
    limited.setlimit(sqlite3.SQLITE_LIMIT_LENGTH, len(m) + 100)
    check(limited.execute("SELECT motion_frames(?)", (m,)).fetchone()[0] == frames, "header read under a length limit")
    try:
        limited.execute("SELECT motion_decode(?)", (m,)).fetchall()
        check(False, "a decode over the length limit fails")
    except sqlite3.Error as e:
        check(e.sqlite_errorcode == sqlite3.SQLITE_TOOBIG and "SQLITE_LIMIT_LENGTH" in str(e),
              f"SQLITE_TOOBIG for a decode over the length limit: {e.sqlite_errorcode}: {e}")
    check(limited.execute("SELECT length(motion_decode(?, 0, 0))", (m,)).fetchone()[0] < len(m) + 100,
          "a decode within the limit still works")
    limited.close()


def check_example(root):
    """sql/examples/clips.sql runs in the sqlite3 shell from a folder holding build/demo."""
    shell = shutil.which("sqlite3")
    check(shell is not None, "a sqlite3 shell on PATH for sql/examples/clips.sql (scripts/setup installs it)")
    if shell is None:
        return
    example = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "sql", "examples", "clips.sql")
    with open(example, encoding="utf-8") as f:
        script = f.read()
    p = subprocess.run([shell, "-bail", "-cmd", f".load {EXTENSION}", ":memory:"], input=script, capture_output=True,
                       text=True, cwd=root, timeout=300)
    check(p.returncode == 0 and p.stderr == "", f"sql/examples/clips.sql: exit {p.returncode}: {p.stderr}")
    for word in ("walk_cmu", "dance_bandai", "LeftHand", "Hand_R", "bits_per_value", "root_height", "bvh_bytes"):
        check(word in p.stdout, f"sql/examples/clips.sql prints {word}")


def main():
    db = connect()
    check_surface(db)
    with tempfile.TemporaryDirectory() as root:
        tmp = os.path.join(root, "build", "demo")  # where the README's main job writes them
        demo = subprocess.run([MOTION, "demo", tmp], capture_output=True, text=True, timeout=600)
        check(demo.returncode == 0, f"motion demo: {demo.stderr}")
        check_example(root)
        clips = sorted(f for f in os.listdir(tmp) if f.endswith(".bvh"))
        check(len(clips) >= 2, f"demo clips: {clips}")
        first = None
        for f in clips:
            with open(os.path.join(tmp, f), encoding="utf-8") as fh:
                bvh = fh.read()
            m, exact = check_lossless(db, f, bvh)
            height = db.execute("SELECT json_extract(motion_info(?), '$.height')", (bvh,)).fetchone()[0]
            check_lossy(db, f, bvh, exact, 0.002 * height)
            first = first or m
        check_errors(db, first)
    corpus_clip = os.path.join(CORPUS, "cmu", "01_01.bvh")
    if os.path.exists(corpus_clip):
        with open(corpus_clip, "rb") as fh:
            raw = fh.read()
        m = db.execute("SELECT motion_encode(?, '{\"codec\":\"spblf\",\"lossless\":true}')", (raw,)).fetchone()[0]
        frames, _, rows = bvh_values(raw.decode("utf-8", "replace"))
        check(channel_rows(db, m) == rows, "01_01: lossless values equal the file's")
        check(db.execute("SELECT motion_frames(?)", (m,)).fetchone()[0] == frames, "01_01: frames")
        exact = positions(db, m)
        height = db.execute("SELECT json_extract(motion_info(?), '$.height')", (raw,)).fetchone()[0]
        lossy = check_lossy(db, "01_01", raw, exact, 0.001 * height)
        check(len(lossy) < len(m) / 3, f"01_01: IKBP stream {len(lossy)} bytes vs lossless {len(m)}")
        check(db.execute("SELECT count(*) FROM motion_joints(?)", (m,)).fetchone()[0] == len({j for _, j in exact}),
              "01_01: motion_joints lists every node")
    elif in_ci():
        check(False, f"CI is set but the corpus clip {corpus_clip} is missing")
    else:
        print(f"skip: {corpus_clip} missing")
    return checks.summary()


if __name__ == "__main__":
    sys.exit(main())
