#!/usr/bin/env python3
"""Tests of motion thumbnail and motion serve (docs/viewer.md) on the demo clips.

usage: viewer_tests.py MOTION EXTENSION ARTIFACT_DIR

Thumbnails: the PNG has the asked size, is not blank by pixel statistics, and every
joint the command reports drawing lies on a non-background pixel; bad options are
errors. Server: the clip list holds every clip of the demo library; positions equal
motion_positions of the stored stream; the preview carries fewer bytes than the full
clip; 1,000 malformed requests each get a 4xx (a JSON error from the API) and the
server keeps serving. The side-by-side mode (--compare, a lossless library of the same
clips): the per-frame error equals the largest node distance between the two streams'
motion_positions, within the stored clip's bound; bad comparisons are 4xx errors. The
thumbnails are kept in ARTIFACT_DIR. Content search: /api/search and /api/nearest give the
rows motion_search and motion_nearest give on the same library (bounds, limits, excludes),
and bad parameters are 4xx JSON errors naming them. Quality layers (a library imported with
--layers 3): positions at layer=Q equal motion_positions(m, from, to, level, Q), layer 0
differs from full quality, a layer past the last is full quality, and a negative or
non-integer layer is a 400 naming it.
"""
import json
import math
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile

MOTION, EXTENSION, ARTIFACTS = sys.argv[1], sys.argv[2], sys.argv[3]

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import Checks  # noqa: E402
from motion_sql import connect  # noqa: E402
from motion_server import MotionServer  # noqa: E402
from png_read import pixel, read_png, stats  # noqa: E402

checks = Checks()
check = checks.check


def run(*args, timeout=300):
    return checks.run(MOTION, *args, timeout=timeout)


def thumbnail_cases(demo, clips):
    stream = os.path.join(demo, "walk_cmu.mot")
    check(run("encode", os.path.join(demo, "walk_cmu.bvh"), stream, "--codec", "fkbc").returncode == 0, "encode")
    inputs = [os.path.join(demo, c + ".bvh") for c in clips] + [stream]
    for i, path in enumerate(inputs):
        out = os.path.join(ARTIFACTS, "thumbnail_" + os.path.basename(path).replace(".", "_") + ".png")
        view = ("front", "side", "top")[i % 3]
        p = run("thumbnail", path, out, "--poses", "5", "--width", "500", "--height", "120", "--view", view, "--joints",
                "-f")
        check(p.returncode == 0, f"thumbnail {path}: exit {p.returncode}: {p.stderr}")
        if p.returncode != 0:
            continue
        img = read_png(out)
        check(img[:2] == (500, 120), f"thumbnail {path}: size {img[:2]}, want 500 x 120")
        s = stats(img)
        check(s["stddev"] > 5 and 0.005 < s["non_background"] < 0.6, f"thumbnail {path}: blank or full: {s}")
        rows = [line.split(",") for line in p.stdout.splitlines()[1:]]
        check(len({r[0] for r in rows}) == 5, f"thumbnail {path}: poses drawn {len({r[0] for r in rows})}, want 5")
        off = [r for r in rows if pixel(img, min(int(float(r[3])), 499), min(int(float(r[4])), 119)) == (255, 255, 255)]
        check(rows and not off, f"thumbnail {path}: joints on background: {off[:3]}")
    # The level-2 preview of a stream draws too.
    out = os.path.join(ARTIFACTS, "thumbnail_level2.png")
    check(run("thumbnail", stream, out, "--level", "2", "-f").returncode == 0, "thumbnail --level 2")
    # "-" reads the BVH or the stream from stdin and writes the PNG to stdout: the same
    # image as from the file.
    for path in (os.path.join(demo, clips[0] + ".bvh"), stream):
        with open(path, "rb") as f:
            data = f.read()
        from_file = subprocess.run([MOTION, "thumbnail", path, "-", "--poses", "4"], capture_output=True, timeout=300)
        piped = subprocess.run([MOTION, "thumbnail", "-", "-", "--poses", "4"], input=data, capture_output=True,
                               timeout=300)
        check(piped.returncode == 0 and piped.stdout.startswith(b"\x89PNG") and piped.stdout == from_file.stdout,
              f"thumbnail - - of {os.path.basename(path)}: exit {piped.returncode}, {piped.stderr[-300:]!r}")
    piped = subprocess.run([MOTION, "thumbnail", "-", "-"], input=b"MOTN garbage", capture_output=True, timeout=60)
    check(piped.returncode == 1 and b"<stdin>" in piped.stderr,
          f"thumbnail of a damaged stream on stdin: exit {piped.returncode}, {piped.stderr!r}")
    for bad, what in ((["--poses", "0"], "poses must be"), (["--view", "up"], "--view must be"),
                      (["--width", "8"], "width and height")):
        p = run("thumbnail", stream, os.path.join(ARTIFACTS, "bad.png"), "-f", *bad)
        # A bad option value is a usage error (docs/cli.md): exit 2, before any work.
        check(p.returncode == 2 and what in p.stderr, f"thumbnail {bad}: exit {p.returncode}, {p.stderr!r}")
    # A damaged stream is reported as a stream, not parsed as BVH.
    damaged = os.path.join(demo, "damaged.mot")
    with open(stream, "rb") as f, open(damaged, "wb") as g:
        g.write(f.read()[:40])
    p = run("thumbnail", damaged, os.path.join(ARTIFACTS, "bad.png"), "-f")
    check(p.returncode == 1 and "damaged.mot" in p.stderr and "HIERARCHY" not in p.stderr,
          f"thumbnail of a damaged stream: exit {p.returncode}, {p.stderr!r}")
    p = run("thumbnail", os.path.join(demo, "missing.bvh"), os.path.join(ARTIFACTS, "bad.png"), "-f")
    check(p.returncode == 1 and "missing.bvh" in p.stderr, f"thumbnail of a missing file: {p.stderr!r}")


def api_cases(server, db, clips):
    st, _, body = server.get("/api/clips")
    listed = sorted(c["name"] for c in json.loads(body)["clips"])
    check(st == 200 and listed == sorted(clips), f"clip list {listed}, want {sorted(clips)}")
    st, _, body = server.get("/api/clips?q=BANDAI")
    found = [c["name"] for c in json.loads(body)["clips"]]
    check(st == 200 and found and all("bandai" in n for n in found), f"search bandai: {found}")
    sql = connect(EXTENSION, db)
    for name in clips[:2]:
        st, _, body = server.get(f"/api/clip?name={name}")
        clip = json.loads(body)
        check(st == 200 and clip["name"] == name and clip["joints"], f"clip {name}: {st}")
        st, h, full = server.get(f"/api/positions?name={name}&level=0")
        nodes = int(h["X-Motion-Nodes"])
        want = sql.execute("SELECT x, y, z FROM motion_positions((SELECT motion FROM library WHERE name = ?))",
                           (name,)).fetchall()
        got = struct.unpack(f"<{len(full) // 4}f", full)
        check(st == 200 and len(got) == 3 * len(want) and nodes == len(clip["joints"]), f"positions {name}: sizes")
        height = max(w[1] for w in want) - min(w[1] for w in want)
        worst = max(abs(got[3 * i + a] - want[i][a]) for i in range(len(want)) for a in range(3))
        check(worst <= 1e-4 * height, f"positions {name}: off by {worst} (height {height})")
        lv = clip["preview_level"]
        st, hp, prev = server.get(f"/api/positions?name={name}&level={lv}&from=1&to=40")
        step = 1 << lv
        check(st == 200 and int(hp["X-Motion-First-Frame"]) == step and int(hp["X-Motion-Frame-Step"]) == step,
              f"preview range {name}: {st} {hp}")
        check(int(hp["X-Motion-Stream-Bytes"]) < int(h["X-Motion-Stream-Bytes"]),
              f"preview {name}: {hp['X-Motion-Stream-Bytes']} bytes, full {h['X-Motion-Stream-Bytes']}")
        want_prev = sql.execute("SELECT x, y, z FROM motion_positions((SELECT motion FROM library WHERE name = ?),"
                                " 1, 40, ?)", (name, lv)).fetchall()
        gotp = struct.unpack(f"<{len(prev) // 4}f", prev)
        worst = max(abs(gotp[3 * i + a] - want_prev[i][a]) for i in range(len(want_prev)) for a in range(3))
        check(len(gotp) == 3 * len(want_prev) and worst <= 1e-4 * height, f"preview positions {name}: off {worst}")
        st, h, png = server.get(f"/api/thumbnail?name={name}&width=300&height=60")
        img = read_png(png)
        check(st == 200 and h["Content-Type"] == "image/png" and img[:2] == (300, 60) and stats(img)["stddev"] > 5,
              f"thumbnail {name}: {st}")
    for path, status, what in ((f"/api/error?name={clips[0]}", 400, "another clip"),
                               (f"/api/error?name={clips[0]}&source=compare", 400, "--compare"),
                               (f"/api/positions?name={clips[0]}&source=compare", 400, "--compare")):
        st, _, body = server.get(path)
        msg = json.loads(body).get("error", "")
        check(st == status and what in msg, f"{path}: {st} {msg!r}, want {status} naming {what!r}")
    search_cases(server, sql, clips)
    nearest_cases(server, sql, clips)
    st, h, page = server.get("/")
    check(st == 200 and b"viewer.js" in page, f"page: {st}")
    st, h, three = server.get("/three.module.js")
    check(st == 200 and b"WebGLRenderer" in three, f"three.module.js: {st} (scripts/setup installs it)")


def get_json(server, path):
    st, _, body = server.get(path)
    return st, json.loads(body)


def check_errors(server, cases):
    """Each (path, status, text): the answer is that status with a JSON error containing text."""
    for path, status, what in cases:
        st, body = get_json(server, path)
        msg = body.get("error", "") if isinstance(body, dict) else ""
        check(st == status and what in msg, f"{path}: {st} {msg!r}, want {status} naming {what!r}")


SEARCH_BOUNDS = (("x0", "x", ">="), ("x1", "x", "<="), ("y0", "y", ">="), ("y1", "y", "<="), ("z0", "z", ">="),
                 ("z1", "z", "<="), ("frame0", "frame", ">="), ("frame1", "frame", "<="))


def search_cases(server, sql, clips):
    """/api/search against motion_search with the same bounds, in its order, and the limit."""
    heads = [r[0] for r in sql.execute("SELECT y FROM motion_search('library', 'Head')")]
    mid = sorted(heads)[len(heads) // 2]
    cases = [({"joint": "Head", "y0": mid}, 20000), ({"joint": "Head", "y0": mid, "limit": 7}, 7),
             ({"joint": "Head_end", "y0": mid - 10, "y1": mid + 10, "x0": -1e3, "x1": 1e3, "frame1": 60}, 1000),
             ({"joint": "Hips", "name": clips[1], "frame0": 5, "frame1": 30}, 1000),
             ({"joint": "0", "z0": -1e9}, 50), ({"joint": "Head", "y0": 1e9}, 1000)]
    for params, limit in cases:
        query = "&".join(f"{k}={v}" for k, v in params.items())
        if "limit" not in params:
            query += f"&limit={min(limit, 10000)}"
        st, body = get_json(server, "/api/search?" + query)
        where = [f"{col} {op} ?" for k, col, op in SEARCH_BOUNDS if k in params]
        args = [params[k] for k, _, _ in SEARCH_BOUNDS if k in params]
        if "name" in params:
            where.append("name = ?")
            args.append(params["name"])
        joint = int(params["joint"]) if params["joint"].isdigit() else params["joint"]
        want = sql.execute("SELECT name, frame, x, y, z FROM motion_search('library', ?)" +
                           (" WHERE " + " AND ".join(where) if where else ""), [joint, *args]).fetchall()
        got = [(r["name"], r["frame"], r["x"], r["y"], r["z"]) for r in body.get("rows", [])]
        n = min(limit, 10000)
        check(st == 200 and got == want[:n] and body["truncated"] == (len(want) > n),
              f"search {query}: {st}, {len(got)} rows (truncated {body.get('truncated')}), motion_search gives "
              f"{len(want)}; the first {n} equal: {got == want[:n]}")
    check(len(heads) > 20, f"search: Head in {len(heads)} frames")
    check_errors(server, (("/api/search", 400, "joint is required"), ("/api/search?joint=Tail", 400, "Tail"),
                          ("/api/search?joint=Head&y0=abc", 400, "y0"), ("/api/search?joint=Head&x0=2&x1=1", 400, "x0"),
                          ("/api/search?joint=Head&z1=inf", 400, "z1"), ("/api/search?joint=Head&limit=0", 400, "limit"),
                          ("/api/search?joint=Head&frame0=-1", 400, "frame0"),
                          ("/api/search?joint=Head&frame0=9&frame1=3", 400, "frame1"),
                          ("/api/search?joint=Head&name=", 400, "name"),
                          ("/api/search?joint=Head&source=compare", 400, "--compare")))


def nearest_cases(server, sql, clips):
    """/api/nearest against motion_nearest, nearest first, with each kind of exclude."""
    frames = dict(sql.execute("SELECT name, frames FROM library"))
    for name, frame, k, exclude in ((clips[0], 0, None, None), (clips[1], frames[clips[1]] - 1, 5, "clip"),
                                    (clips[2], frames[clips[2]] // 2, 25, 10), (clips[0], 3, 1000, 0)):
        query = f"name={name}&frame={frame}" + (f"&k={k}" if k else "") + (f"&exclude={exclude}" if exclude is not None
                                                                          else "")
        st, body = get_json(server, "/api/nearest?" + query)
        want = sql.execute("SELECT name, frame, distance FROM motion_nearest('library', ?, ?, ?, ?) ORDER BY distance",
                           (name, frame, k or 10, exclude)).fetchall()
        got = [(r["name"], r["frame"], r["distance"]) for r in body.get("rows", [])]
        check(st == 200 and got == want and 0 < len(got) <= (k or 10) and body["exclude"] == exclude,
              f"nearest {query}: {st}, {len(got)} rows, motion_nearest gives {len(want)}; equal: {got == want}")
        if exclude == "clip":
            check(all(g[0] != name for g in got), f"nearest {query}: a frame of {name} though excluded")
    check_errors(server, (("/api/nearest?frame=1", 400, "name is required"),
                          (f"/api/nearest?name={clips[0]}", 400, "frame is required"),
                          (f"/api/nearest?name={clips[0]}&frame=-1", 400, "frame"),
                          (f"/api/nearest?name={clips[0]}&frame={frames[clips[0]]}", 400, "frame"),
                          (f"/api/nearest?name={clips[0]}&frame=1.5", 400, "frame"),
                          (f"/api/nearest?name={clips[0]}&frame=1&k=0", 400, "k must be"),
                          (f"/api/nearest?name={clips[0]}&frame=1&k=1001", 400, "k must be"),
                          (f"/api/nearest?name={clips[0]}&frame=1&exclude=all", 400, "exclude"),
                          (f"/api/nearest?name={clips[0]}&frame=1&exclude=-2", 400, "exclude"),
                          ("/api/nearest?name=nope&frame=1", 404, "no clip")))


def positions_against_sql(server, sql, name, level, lo, hi, layer=None):
    """/api/positions of frames lo..hi at `level` (and `layer`) against motion_positions(m, lo, hi,
    level, layer) of the stored stream: the answer's path, status, headers, floats, the largest
    difference and the height of the clip's positions there."""
    q = f"/api/positions?name={name}&level={level}&from={lo}&to={hi}" + ("" if layer is None else f"&layer={layer}")
    st, h, data = server.get(q)
    got = struct.unpack(f"<{len(data) // 4}f", data) if st == 200 else ()
    want = sql.execute("SELECT x, y, z FROM motion_positions((SELECT motion FROM library WHERE name = ?), ?, ?, ?, ?)",
                       (name, lo, hi, level, layer)).fetchall()
    height = max(w[1] for w in want) - min(w[1] for w in want)
    flat = [v for w in want for v in w]
    worst = max(abs(a - b) for a, b in zip(got, flat)) if len(got) == len(flat) else float("inf")
    return q, st, h, got, worst, height


def other_codec_cases(demo):
    """A library of the default codec (IKBP, not progressive: its previews are decoded and
    encoded again): positions at each level equal motion_positions at that level of the
    stored stream, read whole; the clip's skeleton and its filmstrip."""
    db = os.path.join(demo, "ikbp.db")
    bvhs = sorted(os.path.join(demo, f) for f in os.listdir(demo) if f.endswith(".bvh"))
    p = run("import", db, *bvhs, "-q")
    check(p.returncode == 0, f"import with the default codec: {p.returncode} {p.stderr}")
    sql = connect(EXTENSION, db)
    rows = sql.execute("SELECT name, frames, codec, bytes FROM library").fetchall()
    check(rows and all(r[2] == "ikbp" for r in rows), f"the default codec: {[r[2] for r in rows]}, want ikbp")
    server = MotionServer(MOTION, db)
    try:
        for name, frames, _, stored in rows[:2]:
            st, clip = get_json(server, f"/api/clip?name={name}")
            joints = sql.execute("SELECT count(*) FROM motion_joints((SELECT motion FROM library WHERE name = ?))",
                                 (name,)).fetchone()[0]
            check(st == 200 and len(clip["joints"]) == joints and clip["layers"] == 1, f"clip {name}: {st}")
            for level, lo, hi in ((0, 0, frames - 1), (clip["preview_level"], 0, frames - 1), (2, 3, 41), (3, 9, 9 + 8)):
                q, st, h, _, worst, height = positions_against_sql(server, sql, name, level, lo, hi)
                check(st == 200 and worst <= 1e-4 * height and int(h["X-Motion-Stream-Bytes"]) == stored,
                      f"{q}: {st}, off motion_positions by {worst}; stream bytes {h.get('X-Motion-Stream-Bytes')}, "
                      f"stored {stored}")
            st, h, png = server.get(f"/api/thumbnail?name={name}&width=200&height=50")
            check(st == 200 and read_png(png)[:2] == (200, 50) and stats(read_png(png))["stddev"] > 5,
                  f"thumbnail of {name}: {st}")
    finally:
        server.stop()


def unindexed_cases(tmp):
    """A library made before the spatial index (the golden tests/data/golden_library/library_v1.db):
    /api/search is a 409 that says how to make the index (a search would decode every clip under
    the server's lock); the clip list and positions still work."""
    db = os.path.join(tmp, "library_v1.db")
    here = os.path.dirname(os.path.abspath(__file__))
    shutil.copyfile(os.path.join(here, "..", "data", "golden_library", "library_v1.db"), db)
    server = MotionServer(MOTION, db, "--table", "lib")
    try:
        check_errors(server, [("/api/search?joint=Head&y0=0", 409, "VALUES('rebuild')")])
        st, clips = get_json(server, "/api/clips")
        check(st == 200 and len(clips["clips"]) == 8, f"clips of an unindexed library: {st}")
    finally:
        server.stop()


def layer_cases(demo):
    """motion serve of a library imported with --layers 3: positions at each layer."""
    layered = os.path.join(demo, "layered.db")
    bvhs = sorted(os.path.join(demo, f) for f in os.listdir(demo) if f.endswith(".bvh"))
    p = run("import", layered, *bvhs, "--codec", "fkbc", "--layers", "3", "-q")
    check(p.returncode == 0, f"import with --layers 3: {p.returncode} {p.stderr}")
    sql = connect(EXTENSION, layered)
    name = sql.execute("SELECT name FROM library ORDER BY frames DESC").fetchone()[0]
    server = MotionServer(MOTION, layered)
    try:
        st, clip = get_json(server, f"/api/clip?name={name}")
        check(st == 200 and clip["layers"] == 3, f"clip {name}: layers {clip.get('layers')}, want 3")
        full = None
        for level, lo, hi in ((0, 0, clip["frames"] - 1), (0, 7, 50), (2, 1, 40)):
            stream_bytes = []
            for layer in (0, 1, 2, 99, None):
                q, st, h, got, worst, height = positions_against_sql(server, sql, name, level, lo, hi, layer)
                check(st == 200 and worst <= 1e-4 * height, f"{q}: {st}, off motion_positions at layer {layer} by {worst}")
                check(h.get("X-Motion-Layer") == str(min(2 if layer is None else layer, 2)),
                      f"{q}: X-Motion-Layer {h.get('X-Motion-Layer')}")
                stream_bytes.append(int(h["X-Motion-Stream-Bytes"]))
                if layer == 0:
                    coarse = got
                if layer is None:
                    full = got
            apart = max(abs(a - b) for a, b in zip(coarse, full))
            check(apart > 1e-4 * height, f"level {level}: layer 0 equals full quality ({apart}): the layer is ignored")
            check(stream_bytes[0] < stream_bytes[1] < stream_bytes[2] == stream_bytes[3] == stream_bytes[4],
                  f"level {level}: stream bytes by layer {stream_bytes}, want growing to full at layer 2")
        st, h, png = server.get(f"/api/thumbnail?name={name}&layer=0&width=200&height=50")
        check(st == 200 and read_png(png)[:2] == (200, 50), f"thumbnail at layer 0: {st}")
        check_errors(server, ((f"/api/positions?name={name}&layer=-1", 400, "layer"),
                              (f"/api/positions?name={name}&layer=1.5", 400, "layer"),
                              (f"/api/positions?name={name}&layer=", 400, "layer"),
                              (f"/api/positions?name={name}&layer=abc", 400, "layer"),
                              (f"/api/thumbnail?name={name}&layer=-3", 400, "layer")))
    finally:
        server.stop()


def positions_by_frame(sql, table_ref, name):
    """{frame: [(x, y, z) per node]} of motion_positions of a clip of `table_ref`."""
    out = {}
    for f, x, y, z in sql.execute(f"SELECT frame, x, y, z FROM motion_positions((SELECT motion FROM {table_ref}"
                                  " WHERE name = ?))", (name,)):
        out.setdefault(f, []).append((x, y, z))
    return out


def compare_cases(demo, db, clips):
    """motion serve DB --compare LOSSLESS: each clip beside its lossless original."""
    bvhs = sorted(os.path.join(demo, f) for f in os.listdir(demo) if f.endswith(".bvh"))
    lossless = os.path.join(demo, "lossless.db")
    p = run("import", lossless, *bvhs, "--lossless", "-q")
    check(p.returncode == 0, f"import of the demo clips, lossless: {p.returncode} {p.stderr}")
    sql = connect(EXTENSION, db)
    sql.execute("ATTACH ? AS original", (lossless,))
    originals = sorted(r[0] for r in sql.execute("SELECT name FROM original.library"))
    check(originals == sorted(clips), f"the lossless library holds {originals}, want {sorted(clips)}")
    server = MotionServer(MOTION, db, "--compare", lossless)
    try:
        st, _, body = server.get("/api/clips?source=compare")
        listed = json.loads(body)
        check(st == 200 and listed["sources"] == {"self": "library.db", "compare": "lossless.db"} and
              sorted(c["name"] for c in listed["clips"]) == originals, f"compare clip list: {st} {body[:200]!r}")
        for name in clips:
            st, _, body = server.get(f"/api/error?name={name}")
            e = json.loads(body)
            if not check(st == 200, f"error of {name}: {st} {body[:200]!r}"):
                continue
            mine = positions_by_frame(sql, "main.library", name)
            ref = positions_by_frame(sql, "original.library", name)
            want = [max(math.dist(a, b) for a, b in zip(mine[f], ref[f])) for f in sorted(mine)]
            ys = [y for nodes in ref.values() for _, y, _ in nodes]
            height = max(ys) - min(ys)
            got = e["frame_max_position_error"]
            worst = max(abs(a - b) for a, b in zip(got, want)) if len(got) == len(want) else float("inf")
            check(e["frames"] == len(want) and worst <= 1e-9 * height,
                  f"error of {name}: per-frame maxima off motion_positions by {worst}")
            check(e["max_position_error"] == max(got) and got[e["max_frame"]] == max(got),
                  f"error of {name}: the maximum {e['max_position_error']} at frame {e['max_frame']} is not the "
                  f"largest per-frame value")
            bound = sql.execute("SELECT motion_info(motion) ->> '$.max_error' FROM library WHERE name = ?",
                                (name,)).fetchone()[0]
            check(bound is not None and 0 < e["max_position_error"] <= bound,
                  f"error of {name}: max {e['max_position_error']}, want in (0, bound {bound}]")
            means = e["frame_mean_position_error"]
            check(len(means) == len(got) and all(0 <= m <= x for m, x in zip(means, got)),
                  f"error of {name}: a per-frame mean above its maximum")
            st, h, full = server.get(f"/api/positions?name={name}&source=compare")
            flat = [v for f in sorted(ref) for node in ref[f] for v in node]
            got_pos = struct.unpack(f"<{len(full) // 4}f", full)
            off = max(abs(a - b) for a, b in zip(got_pos, flat)) if len(got_pos) == len(flat) else float("inf")
            check(st == 200 and off <= 1e-4 * height, f"compare positions of {name}: off by {off}")
        for path, status, what in (
                (f"/api/error?name={clips[0]}&with=nope", 404, "nope"),
                ("/api/error?name=nope", 404, "no clip"),
                (f"/api/error?name={clips[0]}&source=elsewhere", 400, "source must be"),
                (f"/api/error?name={clips[0]}&with={clips[1]}", None, "")):
            st, _, body = server.get(path)
            msg = json.loads(body).get("error", "")
            if status is None:  # another clip: a mismatch (skeleton or frames) or an answer
                check(st in (200, 409), f"{path}: {st} {msg}")
            else:
                check(st == status and what in msg, f"{path}: {st} {msg!r}, want {status} naming {what!r}")
    finally:
        server.stop()


def malformed(rng, name):
    """One malformed request: (raw bytes, True when it is an API call whose 4xx must carry JSON,
    True when it is not HTTP at all: sent and half-closed, it may be closed without an answer)."""
    long = "x" * rng.choice((1025, 5000))
    api = [
        "/api/positions", f"/api/positions?name={name}&level=-1", f"/api/positions?name={name}&level=abc",
        f"/api/positions?name={name}&from=50&to=10", f"/api/positions?name={name}&to=99999999",
        f"/api/positions?name={name}&level=31", f"/api/positions?name=../../etc/passwd",
        f"/api/positions?name={long}", f"/api/thumbnail?name={name}&width=100000", f"/api/thumbnail?name={name}&poses=0",
        f"/api/thumbnail?name={name}&view=%00", "/api/clip?name=", "/api/clip?name=%27%3B%20DROP%20TABLE%20library",
        f"/api/clips?limit=0", "/api/clips?limit=1e9", f"/api/clip?name={name}%00x",
        f"/api/positions?name={name}&from=%ff%fe", f"/api/error?name={name}", f"/api/error?name={long}",
        f"/api/error?name={name}&source=%00", f"/api/clips?source={long}",
        f"/api/positions?name={name}&layer=-1", f"/api/positions?name={name}&layer=0.5",
        f"/api/thumbnail?name={name}&layer=x", "/api/search", "/api/search?joint=%00", f"/api/search?joint={long}",
        "/api/search?joint=Head&y0=1e999", "/api/search?joint=Head&x0=nan", "/api/search?joint=Head&limit=99999",
        "/api/search?joint=Head&frame0=%ff", "/api/search?joint=Head&name=", "/api/search?joint=-1",
        "/api/search?joint=99999999999", "/api/search?joint=%27%29%3B%20DROP%20TABLE%20library%3B--",
        f"/api/nearest?name={name}", f"/api/nearest?name={name}&frame=-1", f"/api/nearest?name={name}&frame=1&k=0",
        f"/api/nearest?name={name}&frame=1&exclude=%00", f"/api/nearest?name={long}&frame=1",
        "/api/nearest?name=../../etc/passwd&frame=0", f"/api/nearest?name={name}&frame=99999999999999999999",
    ]
    other = ["/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/node_modules/three/package.json", "/viewer.js/..",
             "/index.html%00.js", "/" + long]
    k = rng.randrange(6)
    if k < 3:
        return f"GET {rng.choice(api)} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n".encode(), True, False
    if k == 3:
        return f"GET {rng.choice(other)} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n".encode(), False, False
    if k == 4:
        method = rng.choice(("POST", "PUT", "DELETE", "PATCH"))
        return (f"{method} /api/clips HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\nConnection: close\r\n\r\nhello"
                .encode(), True, False)
    junk = [b"\x00\xff" * rng.randrange(1, 200), b"GET\r\n\r\n", b"GET / HTTP/9.9\r\n\r\n",
            b"GET /" + b"a" * 10000 + b" HTTP/1.1\r\n\r\n", b"GET / HTTP/1.1\r\nHost: x\r\nX: " + b"y" * 9000 + b"\r\n\r\n",
            b"POST /api/clips HTTP/1.1\r\nContent-Length: 99999999999\r\n\r\nabc", b"\r\n\r\n"]
    return rng.choice(junk), False, True


def safety_cases(server, clips):
    rng = random.Random(16)
    bad_status, no_json = [], []
    unanswered = []
    for i in range(1000):
        data, api, junk = malformed(rng, clips[0])
        st, got = server.raw(data, half_close=junk)
        if st is None:
            if not junk:
                unanswered.append(data[:80])
            continue
        if not 400 <= st < 500:
            bad_status.append((data[:80], st))
        body = got.split(b"\r\n\r\n", 1)[-1]
        if api:
            try:
                ok = "error" in json.loads(body)
            except ValueError:
                ok = False
            if not ok:
                no_json.append((data[:80], body[:80]))
    check(not unanswered, f"malformed HTTP requests without an answer: {len(unanswered)}: {unanswered[:5]}")
    check(not bad_status, f"malformed requests without a 4xx: {bad_status[:5]}")
    check(not no_json, f"API errors without a JSON body: {no_json[:5]}")
    check(server.p.poll() is None, "the server died")
    st, _, body = server.get("/api/clips")
    check(st == 200 and len(json.loads(body)["clips"]) == len(clips), "the server serves after 1,000 bad requests")


def main():
    os.makedirs(ARTIFACTS, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="viewer-test-")
    try:
        demo = os.path.join(tmp, "demo")
        p = run("demo", demo)
        check(p.returncode == 0, f"demo: {p.returncode} {p.stderr}")
        check(f"motion serve {demo}/library.db" in p.stdout, "demo prints the command that browses its library")
        ls = run("ls", os.path.join(demo, "library.db")).stdout.splitlines()[1:]
        clips = [line.split(",")[0] for line in ls]
        check(len(clips) >= 3, f"demo library clips: {clips}")
        thumbnail_cases(demo, clips)
        server = MotionServer(MOTION, os.path.join(demo, "library.db"))
        check(server.first_line == f"motion serve: {server.url}/", f"serve's first line: {server.first_line!r}")
        try:
            api_cases(server, os.path.join(demo, "library.db"), clips)
            safety_cases(server, clips)
        finally:
            server.stop()
        compare_cases(demo, os.path.join(demo, "library.db"), clips)
        layer_cases(demo)
        other_codec_cases(demo)
        unindexed_cases(tmp)
        p = run("serve", os.path.join(demo, "missing.db"))
        check(p.returncode == 1 and "missing.db" in p.stderr, f"serve of a missing database: {p.stderr!r}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    sys.exit(checks.summary())


main()
