#!/usr/bin/env python3
"""The page of motion serve in headless Chromium (tests/browser/viewer_page.mjs, puppeteer-core).

usage: viewer_browser_tests.py MOTION EXTENSION ARTIFACT_DIR

On the demo library: the page loads with no console error; the list shows every clip;
after a click the page plays the preview, then the full clip, and the joint positions it
draws at frames f equal motion_positions at f within 1e-4 of the height; the preview's
positions request carries fewer bytes than the full one; the screenshot (kept as
ARTIFACT_DIR/viewer.png) is not blank. The server runs with --compare, a lossless library
of the same clips: the page shows the clip's lossless original beside it at once, draws its
joints at motion_positions of the original, and shows the per-frame error /api/error
gives. Content search: "similar poses" (other clips only) lists the rows motion_nearest
gives for the frame shown, and clicking the first opens that clip at that frame (its joints
drawn there equal motion_positions); the box form (Head at a height or more) lists the
frames motion_search gives, and clicking the first run opens its clip at its first frame.
Prints the time from the click to the first frame (by the driver's clock, and the page's
own steps: clip facts, preview positions, drawn, painted at the next frame, full, refined).

With MOTION_BROWSER_LIBRARY=DB (for example a library of the bandai1 corpus) it also clicks
the clips named by MOTION_BROWSER_CLIPS (comma-separated; default the first, the longest and
the shortest) of DB in turn and prints the times from each click to its first frame and to
its full clip (no threshold: docs/viewer.md keeps the figures).
Skips (77) without Chromium or puppeteer-core (bash scripts/setup installs both); fails
instead under CI.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

MOTION, EXTENSION, ARTIFACTS = sys.argv[1], sys.argv[2], sys.argv[3]
HERE = os.path.dirname(os.path.abspath(__file__))
BROWSER_DIR = os.path.join(HERE, "..", "browser")

sys.path.insert(0, os.path.join(HERE, "..", "support"))
from checks import Checks, in_ci  # noqa: E402
from motion_server import MotionServer  # noqa: E402
from motion_sql import connect  # noqa: E402
from png_read import read_png, stats  # noqa: E402

checks = Checks()
check = checks.check


def drive(server, *args, timeout=300):
    """Runs viewer_page.mjs on the server's page with `args`, then stops the server; what the
    page saw (None when the driver failed), its console errors checked."""
    try:
        p = subprocess.run(["node", os.path.join(BROWSER_DIR, "viewer_page.mjs"), server.url + "/", *args],
                           capture_output=True, text=True, timeout=timeout)
    finally:
        server.stop()
    check(p.returncode == 0, f"viewer_page.mjs {args[0]}: exit {p.returncode}: {p.stderr[-2000:]}")
    if p.returncode != 0:
        return None
    seen = json.loads(p.stdout.strip().splitlines()[-1])
    check(not seen["consoleErrors"], f"console errors: {seen['consoleErrors']}")
    return seen


def drawn_check(sql, what, opened, height):
    """The joints the page draws after opening a result equal motion_positions of its clip at its frame."""
    ref = [v for row in sql.execute("SELECT x, y, z FROM motion_positions((SELECT motion FROM library WHERE name = ?),"
                                    " ?, ?)", (opened["name"], opened["frame"], opened["frame"])) for v in row]
    drawn = opened["drawn"]
    worst = max(abs(a - b) for a, b in zip(drawn, ref)) if len(drawn) == len(ref) and ref else float("inf")
    check(opened["timeline"] == opened["frame"] and worst <= 1e-4 * height,
          f"{what}: {opened['name']} opened at timeline {opened['timeline']}, want frame {opened['frame']}; drawn "
          f"joints off motion_positions by {worst}")


def search_checks(sql, seen, clip, mid, height):
    s = seen.get("similar") or {}
    asked = s.get("asked") or {}
    want = [list(r) for r in sql.execute("SELECT name, frame FROM motion_nearest('library', ?, ?, 10, 'clip')"
                                         " ORDER BY distance", (clip, mid))]
    got = [[r["name"], r["frame"]] for r in asked.get("rows", [])]
    check(asked.get("name") == clip and asked.get("frame") == mid and asked.get("exclude") == "clip" and
          got == want and s.get("shown") == want and want,
          f"similar poses of {clip} frame {mid}: asked {asked.get('name')} {asked.get('frame')}, listed "
          f"{s.get('shown')}, motion_nearest gives {want}")
    if s.get("opened"):
        check([s["opened"]["name"], s["opened"]["frame"]] == want[0], f"similar: opened {s['opened']['name']}")
        drawn_check(sql, "similar poses", s["opened"], height)
    f = seen.get("found") or {}
    want = [list(r) for r in sql.execute("SELECT name, frame FROM motion_search('library', ?) WHERE y >= ? LIMIT 5000",
                                         (f.get("joint"), f.get("y0")))]
    check(f.get("rows") == want and want and f.get("truncated") is False and f.get("links", 0) >= 1,
          f"the box form ({f.get('joint')} y >= {f.get('y0')}): {len(f.get('rows') or [])} frames listed, "
          f"motion_search gives {len(want)}")
    if f.get("opened"):
        check([f["opened"]["name"], f["opened"]["frame"]] == want[0], f"box: opened {f['opened']['name']}")
        drawn_check(sql, "the box form", f["opened"], height)


def timing_run():
    """MOTION_BROWSER_LIBRARY: clicks on clips of that library, timed."""
    db = os.environ.get("MOTION_BROWSER_LIBRARY")
    if not db:
        return
    sql = connect(EXTENSION, db)
    names = os.environ.get("MOTION_BROWSER_CLIPS", "")
    if names:
        clips = names.split(",")
    else:
        clips = [r[0] for r in sql.execute("SELECT name FROM (SELECT name FROM library ORDER BY name LIMIT 1) UNION ALL "
                                           "SELECT name FROM (SELECT name FROM library ORDER BY frames DESC LIMIT 1) "
                                           "UNION ALL SELECT name FROM (SELECT name FROM library ORDER BY frames LIMIT 1)")]
    seen = drive(MotionServer(MOTION, db), "--timing", ",".join(clips), timeout=600)
    for t in seen["timing"] if seen else []:
        print(f"{os.path.basename(db)} {t['name']} ({t['frames']} frames): click to first frame "
              f"{t['clickToFirstFrameMs']} ms (page: {t['firstFrameMs']:.0f} ms), click to full clip "
              f"{t['clickToFullMs']} ms (page: {t['fullMs']:.0f} ms); page's steps (ms): "
              f"{ {k: round(v) for k, v in t['marks'].items()} }; stream bytes {t['bytes']}")


def main():
    missing = [p for p in ("/usr/bin/chromium", os.path.join(BROWSER_DIR, "node_modules", "puppeteer-core"))
               if not os.path.exists(p)]
    if missing:
        print(f"missing {missing} (bash scripts/setup installs them)")
        sys.exit(1 if in_ci() else 77)
    os.makedirs(ARTIFACTS, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="viewer-browser-")
    try:
        demo = os.path.join(tmp, "demo")
        check(checks.run(MOTION, "demo", demo, timeout=300).returncode == 0, "motion demo")
        db = os.path.join(demo, "library.db")
        sql = connect(EXTENSION, db)
        clips = [r[0] for r in sql.execute("SELECT name FROM library ORDER BY name")]
        clip = clips[0]
        frames_total = sql.execute("SELECT frames FROM library WHERE name = ?", (clip,)).fetchone()[0]
        frames = sorted({0, 1, 7, frames_total // 2, frames_total - 1})
        bvhs = sorted(os.path.join(demo, f) for f in os.listdir(demo) if f.endswith(".bvh"))
        lossless = os.path.join(demo, "lossless.db")
        check(checks.run(MOTION, "import", lossless, *bvhs, "--lossless", "-q", timeout=300).returncode == 0,
              "import of the demo clips, lossless")
        heads = sorted(r[0] for r in sql.execute("SELECT y FROM motion_search('library', 'Head')"))
        head_y = heads[len(heads) * 9 // 10]
        server = MotionServer(MOTION, db, "--compare", lossless)
        _, _, body = server.get(f"/api/error?name={clip}")
        want_error = json.loads(body)
        shot = os.path.join(ARTIFACTS, "viewer.png")
        seen = drive(server, clip, ",".join(map(str, frames)), shot, "compare", f"search=Head:{head_y!r}")
        if not seen:
            return
        check(sorted(seen["listed"]) == sorted(clips), f"listed {seen['listed']}, want {clips}")
        check(seen["state"]["playing"] == "full", f"plays {seen['state']['playing']} at the end, want full")
        want = sql.execute("SELECT frame, x, y, z FROM motion_positions((SELECT motion FROM library WHERE name = ?))",
                           (clip,)).fetchall()
        ys = [w[2] for w in want]
        height = max(ys) - min(ys)
        by_frame = {}
        for f, x, y, z in want:
            by_frame.setdefault(f, []).extend((x, y, z))
        for f in frames:
            drawn = seen["drawn"][str(f)]
            ref = by_frame[f]
            worst = max(abs(a - b) for a, b in zip(drawn, ref)) if len(drawn) == len(ref) else float("inf")
            check(worst <= 1e-4 * height, f"frame {f}: drawn joints off motion_positions by {worst} (height {height})")
        sql.execute("ATTACH ? AS original", (lossless,))
        original = {}
        for f, x, y, z in sql.execute("SELECT frame, x, y, z FROM motion_positions((SELECT motion FROM "
                                      "original.library WHERE name = ?))", (clip,)):
            original.setdefault(f, []).extend((x, y, z))
        c = seen.get("compare") or {}
        check(c.get("name") == clip and c.get("source") == "compare" and c.get("selected") == clip and
              c.get("graphShown") and not c.get("problem"),
              f"side by side: the page shows {c.get('name')} from {c.get('source')} ({c.get('problem')}), want "
              f"{clip} from the --compare library with the error graph")
        for f in frames:
            got = (c.get("frames") or {}).get(str(f)) or {}
            drawn = got.get("drawn") or []
            ref = original[f]
            worst = max(abs(a - b) for a, b in zip(drawn, ref)) if len(drawn) == len(ref) else float("inf")
            check(worst <= 1e-4 * height, f"side by side, frame {f}: the original drawn off motion_positions by {worst}")
            check(got.get("max") == want_error["frame_max_position_error"][f] and "error at this frame" in got.get("text", ""),
                  f"side by side, frame {f}: the page shows error {got.get('max')} ({got.get('text')!r}), /api/error "
                  f"gives {want_error['frame_max_position_error'][f]}")
        req = seen["requests"]
        levels = sorted(req, key=int)
        check(len(levels) == 2 and req[levels[-1]] < req["0"],
              f"positions request bytes by level {req}: the preview should carry fewer than the full clip")
        search_checks(sql, seen, clip, frames_total // 2, height)
        img = read_png(shot)
        s = stats(img)
        check(s["stddev"] > 5 and s["non_background"] > 0.05, f"screenshot blank: {s}")
        print(f"click to first frame {seen['clickToFirstFrameMs']} ms (page: {seen['state']['firstFrameMs']:.0f} ms), "
              f"click to full clip {seen['clickToFullMs']} ms; page's steps from the click (ms): "
              f"{ {k: round(v) for k, v in seen['state']['marks'].items()} }; positions bytes {req}; {seen['state']['status']}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    timing_run()


main()
sys.exit(checks.summary())
