#!/usr/bin/python3
"""sqlite3_interrupt stops the extension's long calls (issue 19; docs/reliability.md,
"What interrupts what"): a decode, a trajectory, an encode, motion_channels, the library's
INSERT and its bvh column, each on a clip that takes seconds, interrupted from a timer
thread (Python's Connection.interrupt()) after 0.3 s, fail with SQLITE_INTERRUPT within
a second of it (the encode within 5 s: see ENCODE_STOP), and the connection works
afterwards. Before the work limits (commit d8bcb89) each ran to its end, seconds later.

usage: interrupt_test.py EXTENSION MOTION

MOTION writes the long clip (tests/support/long_clip.py). Prints "N passed, N failed"
and exits 1 on any failure.
"""
import os
import shutil
import sqlite3
import sys
import tempfile
import threading
import time

EXTENSION, MOTION = (os.path.abspath(a) for a in sys.argv[1:3])
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import Checks  # noqa: E402
from long_clip import FRAMES, long_clip  # noqa: E402
from motion_sql import connect as motion_db  # noqa: E402

AFTER = 0.3  # seconds before the interrupt
STOP = 1.0  # seconds the call may go on after it
# IKBP's encoder converts the angles and computes the world transforms of every frame before
# its first segment without polling: 0.35 s of this clip on a free core, 1.5 s on a shared one.
ENCODE_STOP = 5.0

checks = Checks(echo=True)
check = checks.check


def connect():
    return motion_db(EXTENSION)


def interrupted(what, db, sql, args=(), stop=STOP):
    """Runs sql, interrupting it after AFTER seconds: checks the error and that it came within stop seconds."""
    timer = threading.Timer(AFTER, db.interrupt)
    start = time.monotonic()
    timer.start()
    try:
        db.execute(sql, args).fetchall()
        error, code = None, None
    except sqlite3.Error as e:
        error, code = str(e), getattr(e, "sqlite_errorcode", None)
    took = time.monotonic() - start
    timer.join()
    check(error is not None and "interrupted" in error and code == sqlite3.SQLITE_INTERRUPT,
          f"{what}: want SQLITE_INTERRUPT 'interrupted', got {code} {error!r}")
    check(took < AFTER + stop, f"{what}: stopped {took - AFTER:.2f} s after the interrupt, want < {stop} s")
    print(f"{what}: {error!r} {took - AFTER:.3f} s after the interrupt")
    if took > AFTER + STOP:
        print(f"TODO {what}: {took - AFTER:.2f} s from the interrupt to the stop: work that does not poll")


def main():
    folder = tempfile.mkdtemp(prefix="motion-interrupt-")
    try:
        bvh, mot = long_clip(MOTION, folder)
        with open(bvh, encoding="utf-8") as f:
            text = f.read()
        with open(mot, "rb") as f:
            m = f.read()
        cases = [
            ("motion_decode", "SELECT length(motion_decode(?))", (m,), STOP),
            ("motion_trajectory", "SELECT count(*) FROM motion_trajectory(?, 'root')", (m,), STOP),
            # IKBP in max-error mode (the default): its search takes about 25 s.
            ("motion_encode", "SELECT length(motion_encode(?))", (text,), ENCODE_STOP),
            ("motion_channels", "SELECT count(*) FROM motion_channels(?)", (m,), STOP),
        ]
        for what, sql, args, stop in cases:
            db = connect()
            interrupted(what, db, sql, args, stop)
            # The connection goes on.
            check(db.execute("SELECT motion_frames(?)", (m,)).fetchone() == (FRAMES,), f"{what}: connection after")
            db.close()

        db = connect()
        db.execute("CREATE VIRTUAL TABLE lib USING motion_library(name)")
        interrupted("library INSERT", db, "INSERT INTO lib(name, motion) VALUES ('long', ?)", (m,))
        check(db.execute("SELECT count(*) FROM lib").fetchone() == (0,), "library INSERT interrupted: a row stored")
        db.execute("INSERT INTO lib(name, motion) VALUES ('long', ?)", (m,))
        interrupted("library bvh", db, "SELECT length(bvh) FROM lib WHERE name = 'long'")
        check(db.execute("SELECT frames FROM lib").fetchone() == (FRAMES,), "library: the clip after")
        db.close()
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return checks.summary()


if __name__ == "__main__":
    sys.exit(main())
