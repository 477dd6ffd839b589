#!/usr/bin/env python3
"""Faults of a 3-node motion cluster on 127.0.0.1 (docs/cluster.md, "Faults"), importing
part of bandai1 (every 5th file):

- the leader is SIGKILLed mid-import: a new one is elected, the same `motion import` follows
  it and goes on, and a rerun skips every clip (content hashes);
- a follower is SIGKILLed, more clips are imported without it, and restarted it catches up;
- two of the three nodes stopped, the minority refuses writes with a clear error and,
  with the others back, nothing is lost;
- afterwards every node's copy (dqlite's DUMP of that node) passes PRAGMA integrity_check
  and holds every clip exactly once, each stream byte-identical to a local import of the
  same files with the same options.

Every process dies with this one (PR_SET_PDEATHSIG) and has a timeout. Skipped (77) without
the corpus, failed without it under CI.

usage: fault_tests.py MOTION EXTENSION CORPUS
"""
import json
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import Checks, in_ci  # noqa: E402
from dqlite_cluster import Cluster, _die_with_parent  # noqa: E402
import motion_sql  # noqa: E402

checks = Checks(echo=True)
check = checks.check
MOTION, EXTENSION, CORPUS = (os.path.abspath(a) for a in sys.argv[1:4])
OPTIONS = ["--codec", "ikbp", "--max-error", "0.1", "--jobs", "2"]


def run(*args, timeout=180):
    return subprocess.run([MOTION, *args], capture_output=True, text=True, timeout=timeout,
                          preexec_fn=_die_with_parent)


def subset(tmp):
    """Two folders of links to every 5th bandai1 file: part a (the first 24), part b (the rest)."""
    folder = os.path.join(CORPUS, "bandai1")
    files = sorted(f for f in os.listdir(folder) if f.lower().endswith(".bvh"))[::5]
    parts = {"a": files[:24], "b": files[24:]}
    for name, chosen in parts.items():
        os.makedirs(os.path.join(tmp, name))
        for f in chosen:
            os.symlink(os.path.join(folder, f), os.path.join(tmp, name, f))
    return [os.path.join(tmp, "a"), os.path.join(tmp, "b")], len(files)


def clips_on(cluster, i, copies):
    """{name: stream} and integrity_check of node i's own copy."""
    db = motion_sql.connect(EXTENSION, cluster.write_copy(i, copies))
    integrity = db.execute("PRAGMA integrity_check").fetchone()[0]
    try:
        rows = db.execute("SELECT name, clip FROM library").fetchall()
    except sqlite3.OperationalError:  # a node that has not caught up with the table's creation
        rows = []
    names = [r[0] for r in rows]
    db.close()
    return dict(rows), integrity, len(names) - len(set(names))


def count(spec):
    p = run("ls", "--cluster", spec, timeout=60)
    return len(p.stdout.splitlines()) - 1 if p.returncode == 0 else -1


def import_json(p):
    try:
        return json.loads(p.stdout)
    except ValueError:
        return {}


def wait_until(what, cond, timeout=60):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if cond():
            return True
        time.sleep(0.2)
    check(False, f"{what}: not within {timeout} s")
    return False


def main():
    if not os.path.isdir(os.path.join(CORPUS, "bandai1")):
        if in_ci():
            check(False, f"CI is set but the corpus is missing: {CORPUS}")
            return checks.summary()
        print(f"skip: no corpus at {CORPUS}")
        return 77
    with tempfile.TemporaryDirectory(prefix="motion_cluster_faults_") as tmp:
        (part_a, part_b), total = subset(tmp)
        local = os.path.join(tmp, "local.db")
        p = run("import", local, part_a, part_b, *OPTIONS)
        check(p.returncode == 0, f"local import: {p.stderr}")
        c = Cluster(MOTION, os.path.join(tmp, "cluster"), 3)
        try:
            spec = c.spec()
            # 1. The leader SIGKILLed mid-import.
            importer = subprocess.Popen([MOTION, "import", "--cluster", spec, part_a, *OPTIONS, "-q"],
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                        preexec_fn=_die_with_parent)
            wait_until("8 clips committed", lambda: count(spec) >= 8 or importer.poll() is not None, timeout=120)
            old = c.leader()
            c.kill(old)
            check(importer.poll() is None, "the import finished before the leader was killed (too fast to test)")
            try:
                out, err = importer.communicate(timeout=180)
            except subprocess.TimeoutExpired:
                importer.kill()
                out, err = importer.communicate()
            summary = import_json(subprocess.CompletedProcess([], importer.returncode, out, err))
            check(importer.returncode == 0 and summary.get("imported", 0) + summary.get("skipped", 0) == 24
                  and summary.get("failed") == 0, f"import through the leader's loss: {importer.returncode} {summary} {err}")
            new = c.wait_for_leader(other_than=old)
            check(new != old, "no new leader")
            p = run("import", "--cluster", spec, part_a, *OPTIONS)
            summary = import_json(p)
            check(p.returncode == 0 and summary.get("skipped") == 24 and summary.get("imported") == 0,
                  f"rerun skips what was committed: {summary} {p.stderr}")
            c.start(old)  # the old leader rejoins as a follower

            # 2. A follower killed; clips imported without it; it catches up when restarted.
            follower = next(i for i in (1, 2, 3) if i != c.leader())
            c.kill(follower)
            p = run("import", "--cluster", spec, part_b, *OPTIONS)
            summary = import_json(p)
            check(p.returncode == 0 and summary.get("imported") == total - 24,
                  f"import with a follower down: {summary} {p.stderr}")
            c.start(follower)
            copies = os.path.join(tmp, "copies")
            wait_until(f"node {follower} catches up",
                       lambda: len(clips_on(c, follower, copies)[0]) == total, timeout=60)

            # 3. A minority (one node of three) refuses writes and loses nothing.
            lone = c.leader()
            for i in (1, 2, 3):
                if i != lone:
                    c.kill(i)
            wait_until("the lone node steps down", lambda: c.leader_as_seen_by(lone) is None, timeout=30)
            p = run("import", "--cluster", c.address(lone), part_a, *OPTIONS, timeout=60)
            check(p.returncode == 1 and "the cluster has no leader (is a majority of its voters running?)" in p.stderr,
                  f"minority write: {p.returncode} {p.stderr!r}")
            for i in (1, 2, 3):
                if i != lone:
                    c.start(i)
            c.wait_for_leader()

            # 4. Every node's copy: every clip once, byte-identical to the local import, integrity ok.
            want = dict(motion_sql.connect(EXTENSION, local).execute("SELECT name, clip FROM library").fetchall())
            check(len(want) == total, f"local import holds {len(want)} of {total}")
            for i in (1, 2, 3):
                wait_until(f"node {i} holds every clip", lambda: len(clips_on(c, i, copies)[0]) == total, timeout=60)
                got, integrity, duplicated = clips_on(c, i, copies)
                check(integrity == "ok", f"node {i}: integrity_check {integrity}")
                check(duplicated == 0, f"node {i}: {duplicated} clips twice")
                check(sorted(got) == sorted(want), f"node {i}: clips {sorted(set(got) ^ set(want))} differ")
                differ = [n for n in want if got.get(n) != want[n]]
                check(not differ, f"node {i}: streams differ from the local import: {differ[:5]}")
        finally:
            c.stop_all()
    return checks.summary()


if __name__ == "__main__":
    sys.exit(main())
