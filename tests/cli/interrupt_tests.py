#!/usr/bin/env python3
"""Ctrl-C for the command line (issue 19; docs/reliability.md, "What interrupts what"):
SIGINT stops `motion decode`, `motion encode` and `motion import` within a few seconds with
exit status 130; decode and encode leave no output file; import keeps the clips it
finished (the library passes PRAGMA integrity_check), and the same import run again adds
the rest, each clip once. Before commit d8bcb89 SIGINT killed the process (status -2).

usage: interrupt_tests.py MOTION CORPUS_DIR

The long clip is generated (tests/support/long_clip.py). CORPUS_DIR is ../shared/corpus:
the encode of cmu/01_01.bvh (FKBC at --max-error 0.1, about 2 s of CPU) and the import of
bandai1 clips run when it is there, and fail under CI (CI set to anything) when it is not.
Prints "N passed, N failed" and exits 1 on any failure.
"""
import json
import os
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

MOTION = os.path.abspath(sys.argv[1])
CORPUS = os.path.abspath(sys.argv[2])
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "support"))
sys.path.insert(0, os.path.join(HERE, "..", "data", "hostile"))
from checks import Checks, in_ci  # noqa: E402
from long_clip import ENCODE, long_clip  # noqa: E402
from make_wide_skeleton import wide_skeleton  # noqa: E402

STOP = 1.0  # seconds from SIGINT to the exit
# IKBP's encoder converts the angles and computes the world transforms of every frame before
# its first segment without polling (1.5 s of the long clip on a shared core); an import
# commits on the way out.
SLOW_STOP = 5.0
UNPOLLED = None  # a stop that is printed, not asserted
# The larger third of bandai1 (250 KB and up; FKBC's encoder takes 0.1-0.3 s of CPU each
# since it aims link directions once per segment, so 1 s into the import most are still to do).
IMPORT_FILES = 58

checks = Checks(echo=True)
check = checks.check


def interrupt(what, argv, after, stop):
    """Runs argv, sends SIGINT after `after` seconds; checks exit 130 within `stop` seconds
    (UNPOLLED: not the time). Returns the stderr."""
    p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(after)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
    took = time.monotonic() - sent
    check(p.returncode == 130, f"{what}: exit {p.returncode}, want 130 (stderr {err.strip()!r})")
    check("interrupted" in err, f"{what}: stderr {err.strip()!r} does not say interrupted")
    check(stop is UNPOLLED or took < stop, f"{what}: exited {took:.2f} s after SIGINT, want < {stop} s")
    print(f"{what}: exit {p.returncode} {took:.3f} s after SIGINT: {err.strip()}")
    if took > STOP:
        print(f"TODO {what}: {took:.2f} s from SIGINT to the exit: work that does not poll")
    return err


def ls_names(db):
    p = subprocess.run([MOTION, "ls", db], capture_output=True, text=True, timeout=60)
    check(p.returncode == 0, f"ls {db}: exit {p.returncode}: {p.stderr}")
    return [line.split(",")[0] for line in p.stdout.splitlines()[1:]]


def integrity(db):
    con = sqlite3.connect(db)
    result = con.execute("PRAGMA integrity_check").fetchall()
    con.close()
    return result


def import_cases(folder, corpus_dir):
    """A tiny clip first (finished and inserted at once), then bandai1 clips that take seconds each."""
    tiny = os.path.join(folder, "tiny.bvh")
    with open(tiny, "w") as f:
        f.write(wide_skeleton(5, 10))
    clips = sorted((os.path.join(corpus_dir, n) for n in os.listdir(corpus_dir) if n.endswith(".bvh")),
                   key=os.path.getsize)
    clips = clips[2 * len(clips) // 3:][:IMPORT_FILES]
    files = [tiny] + clips
    db = os.path.join(folder, "lib.db")
    argv = [MOTION, "import", db] + files + ["--codec", "fkbc", "--jobs", "2"]
    err = interrupt("import", argv, 1.0, SLOW_STOP)
    said = re.search(r"interrupted after (\d+) of (\d+) files", err)
    stored = int(said.group(1)) if said else -1
    names = ls_names(db)
    check(len(names) == stored, f"import: {len(names)} clips stored, the message says {stored}: {err.strip()}")
    check(stored >= 1, f"import: the tiny clip was not stored before SIGINT ({err.strip()})")
    check(integrity(db) == [("ok",)], f"import: integrity_check {integrity(db)}")
    p = subprocess.run(argv, capture_output=True, text=True, timeout=900)
    check(p.returncode == 0, f"import again: exit {p.returncode}: {p.stderr}")
    summary = json.loads(p.stdout) if p.stdout.startswith("{") else {}
    check((summary.get("skipped"), summary.get("imported")) == (stored, len(files) - stored),
          f"import again: {summary}, want {stored} skipped and {len(files) - stored} imported")
    names = ls_names(db)
    check(sorted(names) == sorted(set(names)) and len(names) == len(files), f"import again: clips {names}")
    check(integrity(db) == [("ok",)], f"import again: integrity_check {integrity(db)}")


def main():
    folder = tempfile.mkdtemp(prefix="motion-sigint-")
    try:
        bvh, mot = long_clip(MOTION, folder)
        out = os.path.join(folder, "out.bvh")
        interrupt("decode", [MOTION, "decode", mot, out], 0.3, STOP)
        check(not os.path.exists(out), "decode: an output file was left")
        out = os.path.join(folder, "out.mot")
        interrupt("encode", [MOTION, "encode", bvh, out] + ENCODE, 0.3, SLOW_STOP)
        check(not os.path.exists(out), "encode: an output file was left")

        cmu, bandai = os.path.join(CORPUS, "cmu", "01_01.bvh"), os.path.join(CORPUS, "bandai1")
        if os.path.isfile(cmu) and os.path.isdir(bandai):
            interrupt("encode fkbc", [MOTION, "encode", cmu, out, "--codec", "fkbc", "--max-error", "0.1"], 0.5,
                      SLOW_STOP)
            check(not os.path.exists(out), "encode fkbc: an output file was left")
            import_cases(folder, bandai)
        elif in_ci():
            check(False, f"{cmu} or {bandai} missing (CI)")
        else:
            print(f"skip: {cmu} or {bandai} missing: the corpus encode and import are not run")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return checks.summary()


if __name__ == "__main__":
    sys.exit(main())
