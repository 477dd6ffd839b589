#!/usr/bin/env python3
"""Determinism across builds (docs/reliability.md, "Determinism").

    cross_build.py CORPUS REFERENCE MOTION...

REFERENCE is the `motion` of the g++ -O2 build (the sanitizer build), MOTION...
the others (the release build at -O3, clang at -O0). For every input (the
bundled synthetic clips, excerpts of corpus clips cut here in a temporary
folder) and every codec and mode:
  - every build encodes the input to the same bytes as REFERENCE;
  - every build decodes REFERENCE's stream to the same BVH text (whole, a
    frame range, and a wavelet level), and the same trajectory CSV.
Then, with the first of MOTION: `motion import --jobs 1` and `--jobs 2` into
two databases store the same stream for every clip, equal to what `motion
encode` writes for the file alone.
"""
import os
import shutil
import sqlite3
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import Checks, in_ci  # noqa: E402

CONFIGS = [
    ("spblf_lossless", ["--codec", "spblf", "--lossless"]),
    ("spblf_step", ["--codec", "spblf", "--step", "0.5"]),
    ("ikbp_lossless", ["--codec", "ikbp", "--lossless"]),
    ("ikbp_max_error", ["--codec", "ikbp", "--max-error", "0.2"]),
    ("ikbp_step", ["--codec", "ikbp", "--step", "0.5", "--lambda", "3"]),
    ("fkbc_max_error", ["--codec", "fkbc", "--max-error", "0.2", "--levels", "3"]),
    ("fkbc_step_roi", ["--codec", "fkbc", "--step", "0.5", "--roi-frames", "10-30", "--segment", "64"]),
    ("ibkf_step", ["--codec", "ibkf", "--step", "0.5"]),
    ("dwt_step", ["--codec", "dwt", "--step", "0.5", "--levels", "2"]),
    # Format version 2: every wavelet chunk by coder 1 (static-table rANS).
    ("fkbc_max_error_rans", ["--codec", "fkbc", "--max-error", "0.2", "--levels", "3", "--favour-speed"]),
    ("dwt_step_rans", ["--codec", "dwt", "--step", "0.5", "--levels", "2", "--favour-speed"]),
    # Every lossless chunk by coder 1 (docs/format.md 15.4); spblf_lossless above mixes both coders.
    ("spblf_lossless_rans", ["--codec", "spblf", "--lossless", "--favour-speed"]),
]
PROGRESSIVE = ("fkbc_", "dwt_")


def excerpt(src, dst, frames):
    """The first `frames` frames of a BVH file (the header's Frames: line rewritten)."""
    with open(src, newline="") as f:
        lines = f.read().splitlines(keepends=True)
    at = next(i for i, line in enumerate(lines) if line.strip().lower().startswith("frames:"))
    total = int(lines[at].split(":")[1])
    frames = min(frames, total)
    out = lines[:at] + [f"Frames: {frames}\n"] + lines[at + 1:at + 2] + lines[at + 2:at + 2 + frames]
    with open(dst, "w", newline="") as f:
        f.write("".join(out))


def read(path):
    with open(path, "rb") as f:
        return f.read()


def tip_joint(conn, stream):
    """An end effector's End Site (IKBP's tip when its OFFSET is non-zero), else the last end effector."""
    rows = conn.execute("SELECT j.name, j.offset_x, j.offset_y, j.offset_z FROM motion_joints(?1) j "
                        "JOIN motion_joints(?1) e ON j.parent = e.id WHERE e.is_end_effector ORDER BY j.id",
                        (stream,)).fetchall()
    for name, x, y, z in rows:
        if x or y or z:
            return name
    rows = conn.execute("SELECT name FROM motion_joints(?1) WHERE is_end_effector ORDER BY id DESC", (stream,)).fetchall()
    return rows[0][0] if rows else None


def main():
    corpus, reference, others = sys.argv[1], sys.argv[2], sys.argv[3:]
    checks = Checks(echo=True)
    check = checks.check
    tmp = tempfile.mkdtemp(prefix="motion-determinism-")
    extension_of = others[0] if others else reference
    # Copies of the programs, so that a rebuild during the run cannot swap them.
    builds = []
    for k, motion in enumerate([reference] + others):
        copy = os.path.join(tmp, f"build{k}-motion")
        shutil.copy2(motion, copy)
        builds.append(copy)
    print("builds:", ", ".join(f"build{k} = {m}" for k, m in enumerate([reference] + others)))
    reference, others = builds[0], builds[1:]
    conn = sqlite3.connect(":memory:")
    conn.enable_load_extension(True)
    if not load(conn, extension_of):
        check(False, "the extension loads")
        return checks.summary()
    inputs = []
    # demo and import load the extension beside the program: they run from the build itself.
    p = checks.run(extension_of, "demo", os.path.join(tmp, "demo"), timeout=600)
    check(p.returncode == 0, f"motion demo: {p.stderr}")
    # Short clips (at most 100 frames): the sanitizer and -O0 builds are slow, and
    # the arithmetic is the same on every frame.
    cuts = [(os.path.join(tmp, "demo", name), 64) for name in ("dance_bandai.bvh", "walk_cmu.bvh")]
    cuts += [(os.path.join(corpus, rel), 64) for rel in
             ("cmu/01_01.bvh", "exporters/freebvh.bvh", "bandai1/dataset-1_kick_normal_001.bvh")]
    for src, frames in cuts:
        if os.path.exists(src):
            dst = os.path.join(tmp, os.path.basename(src))
            excerpt(src, dst, frames)
            inputs.append(dst)
        else:
            check(not in_ci(), f"corpus file {src} is missing")

    for bvh in inputs:
        base = os.path.splitext(os.path.basename(bvh))[0]
        for cname, args in CONFIGS:
            what = f"{base} {cname}"
            streams = []
            for k, motion in enumerate(builds):
                out = os.path.join(tmp, f"{base}.{cname}.{k}.mot")
                p = checks.run(motion, "encode", bvh, out, *args, timeout=900)
                streams.append(read(out) if p.returncode == 0 and os.path.exists(out) else None)
                check(p.returncode == 0, f"{what}: encode with {motion}: {p.stderr.strip()}")
            if streams[0] is None:
                continue
            for k in range(1, len(builds)):
                check(streams[k] == streams[0], f"{what}: {builds[k]} encodes other bytes than {reference}")
            ref = os.path.join(tmp, f"{base}.{cname}.0.mot")
            decodes = [("whole", []), ("range", ["--from", "5", "--to", "47"])]
            if cname.startswith(PROGRESSIVE):
                decodes.append(("level", ["--level", "2"]))
            for dname, dargs in decodes:
                texts = []
                for k, motion in enumerate(builds):
                    out = os.path.join(tmp, f"{base}.{cname}.{dname}.{k}.bvh")
                    p = checks.run(motion, "decode", ref, out, *dargs, timeout=600)
                    check(p.returncode == 0, f"{what}: decode {dname} with {motion}: {p.stderr.strip()}")
                    texts.append(read(out) if p.returncode == 0 else None)
                for k in range(1, len(builds)):
                    check(texts[k] is not None and texts[k] == texts[0],
                          f"{what}: {builds[k]} decodes ({dname}) other values than {reference}")
            joint = tip_joint(conn, streams[0])
            if joint:
                csvs = [checks.run(m, "trajectory", ref, joint, "--from", "3", "--to", "40").stdout for m in builds]
                for k in range(1, len(builds)):
                    check(csvs[k] == csvs[0] and csvs[0].count("\n") == 39,
                          f"{what}: {builds[k]} gives another trajectory of {joint}")
            print(f"{what}: {len(builds)} builds agree" if not checks.failures else f"{what}: done", flush=True)

    # Thread counts: the same streams from 1 and 2 encoder threads, and from `motion encode`.
    motion = extension_of
    folder = os.path.join(tmp, "import")
    os.makedirs(folder)
    for bvh in inputs:
        os.symlink(bvh, os.path.join(folder, os.path.basename(bvh)))
    stored = []
    for jobs in ("1", "2"):
        db = os.path.join(tmp, f"jobs{jobs}.db")
        p = checks.run(motion, "import", db, folder, "--codec", "ikbp", "--max-error", "0.2", "--jobs", jobs, timeout=900)
        check(p.returncode == 0, f"import --jobs {jobs}: {p.stderr.strip()}")
        conn.execute("ATTACH ?1 AS j", (db,))
        stored.append(dict(conn.execute("SELECT name, motion FROM j.library").fetchall()))
        conn.execute("DETACH j")
    check(len(stored[0]) == len(inputs), f"import stored {len(stored[0])} clips of {len(inputs)}")
    check(stored[0] == stored[1], "import --jobs 1 and --jobs 2 store different streams")
    for bvh in inputs:
        name = os.path.splitext(os.path.basename(bvh))[0]
        out = os.path.join(tmp, f"{name}.alone.mot")
        checks.run(motion, "encode", bvh, out, "--codec", "ikbp", "--max-error", "0.2")
        check(os.path.exists(out) and stored[0].get(name) == read(out), f"{name}: the library's stream differs from motion encode's")
    return checks.summary()


def load(conn, motion):
    """Loads the extension beside `motion` (bin/motion -> lib/motion.so)."""
    lib = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(motion))), "lib", "motion")
    try:
        conn.load_extension(lib)
        return True
    except sqlite3.Error as e:
        print("cannot load", lib, e)
        return False


if __name__ == "__main__":
    sys.exit(main())
