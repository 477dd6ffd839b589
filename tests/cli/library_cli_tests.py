#!/usr/bin/env python3
"""Command-line tests of the library commands: motion import, ls, export.

usage: library_cli_tests.py MOTION CORPUS_DIR

Uses the builtin clips (motion demo) and a bad file written here; the motion
binary loads build/lib/motion.so beside it. CORPUS_DIR is not needed (the
corpus import is a benchmark: motion bench library).
"""
import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile

MOTION = sys.argv[1]

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import Checks  # noqa: E402
from sanitizer_runtimes import is_sanitized, runtime_preload  # noqa: E402

checks = Checks()
check = checks.check


def run(*args, timeout=300):
    return checks.run(MOTION, *args, timeout=timeout)

BAD = "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1\n"




def ls_rows(db, *extra):
    p = run("ls", db, *extra)
    check(p.returncode == 0, f"ls: exit {p.returncode}: {p.stderr}")
    lines = p.stdout.splitlines()
    check(lines[:1] == ["name,frames,frame_time,codec,mode,levels,bytes"], f"ls header: {lines[:1]}")
    return [line.split(",") for line in lines[1:]]


def import_cases(tmp):
    demo = os.path.join(tmp, "demo")
    check(run("demo", demo).returncode == 0, "demo failed")
    src = os.path.join(tmp, "src")
    os.makedirs(os.path.join(src, "sub"))
    for name in ("walk_cmu", "walk_bandai", "dance_bandai"):
        shutil.copy(os.path.join(demo, name + ".bvh"), src)
    shutil.copy(os.path.join(demo, "kick_bandai.bvh"), os.path.join(src, "sub", "Kick.BVH"))
    with open(os.path.join(src, "sub", "bad.bvh"), "w") as f:
        f.write(BAD)
    with open(os.path.join(src, "notes.txt"), "w") as f:
        f.write("not a clip")
    db = os.path.join(tmp, "lib.db")

    # One bad file: reported with its line and column, the others imported, exit 1.
    p = run("import", db, src, "--lossless", "--jobs", "2")
    check(p.returncode == 1, f"import with a bad file: exit {p.returncode}, want 1")
    bad = os.path.join(src, "sub", "bad.bvh")
    check(f"motion: {bad}:11:1: " in p.stderr, f"import: bad file not reported: {p.stderr!r}")
    summary = json.loads(p.stdout) if p.stdout.startswith("{") else {}
    check({k: summary.get(k) for k in ("files", "imported", "skipped", "failed")} ==
          {"files": 5, "imported": 4, "skipped": 0, "failed": 1}, f"import summary: {summary}")
    check(summary.get("database_bytes") == os.path.getsize(db), f"import database_bytes: {summary}")
    # Not a terminal: no bar, no carriage returns.
    check("\r" not in p.stderr, "import wrote a progress bar to a pipe")
    rows = ls_rows(db)
    check([r[0] for r in rows] == ["dance_bandai", "sub/Kick", "walk_bandai", "walk_cmu"], f"ls names: {rows}")
    check(all(r[3] == "ikbp" and r[4] == "lossless" for r in rows), f"ls codec/mode: {rows}")
    check([r[1] for r in rows] == ["300", "66", "120", "480"], f"ls frames: {rows}")

    # Re-import: everything present is skipped (content hash), the bad file fails again.
    p = run("import", db, src, "--jobs", "1")
    summary = json.loads(p.stdout) if p.stdout.startswith("{") else {}
    check(p.returncode == 1 and summary.get("skipped") == 4 and summary.get("imported") == 0,
          f"re-import: exit {p.returncode}, {summary}, {p.stderr}")
    os.remove(bad)
    p = run("import", db, src, os.path.join(demo, "walk_cmu.bvh"))
    summary = json.loads(p.stdout) if p.stdout.startswith("{") else {}
    check(p.returncode == 0 and summary.get("skipped") == 5 and summary.get("failed") == 0,
          f"re-import of good files: exit {p.returncode}, {summary}, {p.stderr}")
    # Same name, other content: that file fails, nothing else changes.
    other = os.path.join(tmp, "other")
    os.makedirs(other)
    with open(os.path.join(other, "walk_cmu.bvh"), "w") as f:
        f.write(open(os.path.join(demo, "kick_bandai.bvh")).read() + "\n")  # new content (an equal hash is skipped)
    p = run("import", db, other)
    check(p.returncode == 1 and "a clip named 'walk_cmu' is already in library" in p.stderr,
          f"name clash: exit {p.returncode}, {p.stderr}")
    check(len(ls_rows(db)) == 4, "name clash changed the library")
    # A missing path is reported and counted; the rest goes on.
    p = run("import", db, os.path.join(tmp, "nope"), os.path.join(demo, "kick_bandai.bvh"))
    check(p.returncode == 1 and "nope: no such file or folder" in p.stderr, f"missing path: {p.returncode} {p.stderr}")

    # The shadow tables are ordinary SQLite tables: the file passes integrity_check.
    con = sqlite3.connect(db)
    check(con.execute("PRAGMA integrity_check").fetchone()[0] == "ok", "integrity_check")
    tables = sorted(r[0] for r in con.execute("SELECT name FROM sqlite_schema WHERE type = 'table'"))
    # The stream rows, the shared skeletons, the spatial index (R*Tree and its own tables) and the pose features.
    check(tables == ["library", "library_bbox", "library_bbox_node", "library_bbox_parent", "library_bbox_rowid",
                     "library_boxclip", "library_chunk", "library_clip", "library_model", "library_pose",
                     "library_skeleton"],
          f"tables: {tables}")
    con.close()
    return db, demo


def export_cases(tmp, db, demo):
    out = os.path.join(tmp, "out.bvh")
    p = run("export", db, "walk_cmu", out)
    check(p.returncode == 0, f"export: {p.stderr}")
    check(open(out).read() == open(os.path.join(demo, "walk_cmu.bvh")).read(), "lossless export differs from the source")
    p = run("export", db, "walk_cmu", "-")
    check(p.returncode == 0 and p.stdout == open(out).read(), f"export to '-': {p.stderr}")
    p = run("export", db, "walk_cmu", out)
    check(p.returncode == 1 and "already exists; -f overwrites it" in p.stderr, f"export over a file: {p.stderr!r}")
    p = run("export", db, "walk_cmu", "-", "--precision", "2", "--from", "5", "--to", "9")
    rows = p.stdout.split("Frame Time:", 1)[-1].split("\n")[1:-1]
    check(p.returncode == 0 and len(rows) == 5 and all(len(t.split(".")[1]) <= 2 for r in rows for t in r.split() if "." in t)
          and any("." in t and len(t.split(".")[1]) == 2 for r in rows for t in r.split()), f"export --precision 2: {p.stderr}")
    p = run("export", db, "sub/Kick", out, "--from", "10", "--to", "19", "-f")
    info = json.loads(run("info", out).stdout) if p.returncode == 0 else {}
    check(info.get("frames") == 10, f"export --from/--to: {p.stderr} {info}")
    p = run("export", db, "walk_cmu", out, "--level", "2", "-f")
    info = json.loads(run("info", out).stdout) if p.returncode == 0 else {}
    check(info.get("frames") == 120, f"export --level 2: {p.stderr} {info}")
    p = run("export", db, "nope", out, "-f")
    check(p.returncode == 1 and p.stderr == f"motion: {db}: no clip named 'nope' in library\n", f"export unknown: {p.stderr!r}")
    p = run("export", db, "walk_cmu", out, "--from", "400", "--to", "480", "-f")
    check(p.returncode == 1 and "outside the clip's frames 0..479" in p.stderr and not p.stderr.startswith("motion: motion:"),
          f"export bad range: {p.stderr!r}")
    p = run("ls", os.path.join(tmp, "none.db"))
    check(p.returncode == 1 and "no such database" in p.stderr, f"ls missing db: {p.stderr!r}")
    con = sqlite3.connect(db)
    con.execute("CREATE TABLE plain(x)")
    con.commit()
    con.close()
    for args in (["ls", db, "--table", "plain"], ["import", db, demo, "--table", "plain"]):
        p = run(*args)
        check(p.returncode == 1 and "table 'plain' is not a motion_library table" in p.stderr, f"{args}: {p.stderr!r}")
    p = run("ls", db, "--table", "other")
    check(p.returncode == 1 and "no table 'other'" in p.stderr, f"ls missing table: {p.stderr!r}")
    for args in (["import", db], ["ls"], ["export", db, "x"], ["import", db, "x", "--jobs"]):
        p = run(*args)
        check(p.returncode == 2 and "usage: motion" in p.stderr, f"motion {' '.join(args)}: exit {p.returncode}")
    p = run("import", db, demo, "--jobs", "0")
    check(p.returncode == 2 and "--jobs" in p.stderr, f"--jobs 0: {p.returncode} {p.stderr}")
    p = run("import", db, demo, "--lossless", "--step", "1")
    check(p.returncode == 2 and "at most one" in p.stderr, f"two modes: {p.returncode} {p.stderr}")


def search_nearest_cases(db):
    """motion search and motion nearest: the rows of motion_search / motion_nearest, as a table or JSON."""
    shell = shutil.which("sqlite3")
    extension = os.path.join(os.path.dirname(MOTION), "..", "lib", "motion")

    # A sanitized extension (the asan stage) needs the ASan and UBSan runtimes loaded first in the shell.
    env = None
    if is_sanitized(extension + ".so"):
        env = dict(os.environ, LD_PRELOAD=runtime_preload(), ASAN_OPTIONS="detect_leaks=0:abort_on_error=1")

    def sql(query):
        """The rows of `query` through the sqlite3 shell with the extension (None without a shell)."""
        if not shell:
            return None
        p = subprocess.run([shell, "-json", db, ".load " + extension, query], capture_output=True, text=True, env=env)
        check(p.returncode == 0, f"sqlite3 {query}: {p.stderr}")
        return [tuple(r.values()) for r in json.loads(p.stdout or "[]")]

    def same(got, want):
        """Rows equal, numbers to 1e-12 (the shell prints 15 digits)."""
        if want is None:
            return True
        return len(got) == len(want) and all(
            len(a) == len(b) and all(abs(x - y) <= 1e-12 * max(1.0, abs(y)) if isinstance(y, float) else x == y
                                     for x, y in zip(a, b)) for a, b in zip(got, want))

    want = sql("SELECT name, frame, x, y, z FROM motion_search('library', 'Hips') "
               "WHERE y >= 90 AND frame BETWEEN 10 AND 60 ORDER BY name, frame")
    p = run("search", db, "Hips", "--y", "90..", "--frame", "10..60", "--json")
    got = json.loads(p.stdout) if p.returncode == 0 else []
    check(p.returncode == 0 and got and same([tuple(r.values()) for r in got], want), f"search --json: {p.stderr} {got[:2]}")
    check(all(list(r) == ["name", "frame", "x", "y", "z"] for r in got), f"search --json keys: {got[:1]}")
    p = run("search", db, "Hips", "--y", "90..", "--frame", "10..60")
    lines = p.stdout.splitlines()
    check(p.returncode == 0 and lines[0].split() == ["name", "frame", "x", "y", "z"] and len(lines) == len(got) + 1
          and [ln.split()[:2] for ln in lines[1:]] == [[r["name"], str(r["frame"])] for r in got], f"search table: {lines[:3]}")
    p = run("search", db, "0", "--clip", "walk_cmu", "--frame", "3")
    check(p.returncode == 0 and len(p.stdout.splitlines()) == 2, f"search by node index: {p.stdout!r} {p.stderr}")
    want = sql("SELECT name, frame, distance FROM motion_nearest('library', 'walk_cmu', 40, 5, 'clip')")
    p = run("nearest", db, "walk_cmu", "40", "-k", "5", "--exclude", "clip", "--json")
    got = json.loads(p.stdout) if p.returncode == 0 else []
    check(p.returncode == 0 and len(got) == 5 and same([tuple(r.values()) for r in got], want)
          and all(r["name"] != "walk_cmu" for r in got), f"nearest --json: {p.stderr} {got}")
    p = run("nearest", db, "walk_cmu", "40")
    lines = p.stdout.splitlines()
    check(p.returncode == 0 and lines[0].split() == ["name", "frame", "distance"] and len(lines) == 11
          and lines[1].split() == ["walk_cmu", "40", "0"], f"nearest table: {lines[:3]} {p.stderr}")
    p = run("nearest", db, "walk_cmu", "40", "--exclude", "3", "--json")
    got = json.loads(p.stdout) if p.returncode == 0 else []
    check(p.returncode == 0 and not any(r["name"] == "walk_cmu" and abs(r["frame"] - 40) <= 3 for r in got),
          f"nearest --exclude 3: {got}")
    for args, message in (
            (["nearest", db, "nope", "4"], "motion_nearest: clip: no clip named 'nope' in library"),
            (["nearest", db, "walk_cmu", "4000"], "motion_nearest: frame 4000 is out of range"),
            (["nearest", db, "walk_cmu", "4", "-k", "1001"], "motion_nearest: k must be 1..1000, not 1001"),
            (["search", db, "Nojoint"], "motion_search: joint: no clip of library has a joint named 'Nojoint'"),
            (["search", db, "Hips", "--table", "other"], "no table 'other'")):
        p = run(*args)
        check(p.returncode == 1 and message in p.stderr and p.stdout == "", f"{args}: {p.returncode} {p.stderr!r}")
    for args in (["search", db, "Hips", "--y", "abc"], ["nearest", db, "walk_cmu", "x"], ["nearest", db, "walk_cmu"],
                 ["nearest", db, "walk_cmu", "3", "--exclude", "own"], ["search", db, "Hips", "--x", ".."]):
        p = run(*args)
        check(p.returncode in (1, 2) and p.stderr.startswith("motion: ") and p.stdout == "", f"{args}: {p.returncode} {p.stderr!r}")


def table_name_cases(tmp, demo):
    db = os.path.join(tmp, "named.db")
    p = run("import", db, os.path.join(demo, "walk_bandai.bvh"), "--table", "my lib", "--codec", "spblf", "--step", "0.5")
    check(p.returncode == 0, f"import --table: {p.stderr}")
    rows = ls_rows(db, "--table", "my lib")
    check([r[:2] + r[3:5] for r in rows] == [["walk_bandai", "120", "spblf", "step"]], f"ls --table: {rows}")
    # The extension can be named explicitly.
    env = dict(os.environ, MOTION_EXTENSION="/nonexistent/motion.so")
    p = subprocess.run([MOTION, "ls", db, "--table", "my lib"], capture_output=True, text=True, env=env)
    check(p.returncode == 1 and "cannot load the SQLite extension /nonexistent/motion.so" in p.stderr,
          f"MOTION_EXTENSION: {p.stderr!r}")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        db, demo = import_cases(tmp)
        export_cases(tmp, db, demo)
        search_nearest_cases(db)
        table_name_cases(tmp, demo)
    return checks.summary()


if __name__ == "__main__":
    sys.exit(main())
