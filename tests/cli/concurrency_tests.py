#!/usr/bin/env python3
"""Concurrency and crash safety of the motion library (docs/reliability.md, "Concurrency").

usage: concurrency_tests.py MOTION EXTENSION CORPUS_DIR [SECONDS]

1. One writer, four readers, SECONDS (default 60): `motion import` writes a WAL
   library of corpus clips again and again (the test deletes a random part of
   the clips between imports, the next import puts them back), while four
   reader processes query previews (`level`), frame ranges (`from_frame`,
   `to_frame`), trajectories (`joint`) and whole streams, each read in a
   transaction of its own. A reader may see SQLITE_BUSY (it retries), never
   another error, and checks every value it reads: against the clip's
   reference stream (the same file encoded with the same options on its own:
   the codec is deterministic) and against the whole decode of the same clip
   in the same transaction. Afterwards `PRAGMA integrity_check` is ok, every
   clip is its reference stream and its `bvh` column is the decode of it, and
   one more import leaves every file present exactly once. The reference
   streams come from `motion encode` (and `motion decode`) for a sample of the
   files and from motion_encode in SQL for the others, which must equal
   `motion encode` on the sample.
2. SIGKILL: `motion import` of 120 clips is killed at four moments (before the
   first commit, and after 1, 50 and 90 committed clips); after each kill the
   database passes integrity_check and every committed clip is its reference
   stream and decodes, and the same command resumes (skipping the committed
   clips by content hash) until a last run completes with every file present
   exactly once.

The clips are symbolic links (in a temporary folder) to files of CORPUS_DIR;
when it is missing the test is skipped (exit 77), and fails under CI (CI set to anything).
`--reader ...` runs one reader process (internal).
"""
import hashlib
import json
import os
import random
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import Checks, in_ci  # noqa: E402
from sanitizer_runtimes import is_sanitized, runtime_preload  # noqa: E402

# Fast (lossless IKBP) and with several chunks per clip, so that range reads fetch part of a stream.
OPTIONS = ["--lossless", "--segment", "60"]
TABLE = "library"
READERS = 4
KINDS = ("preview", "range", "trajectory", "stream")
SQLITE_BUSY = 5
KILL_CLIPS = 120  # the first 120 files of bandai1 (4 commits of 32 clips)
KILLS = ((0, 0.1), (1, 0.0), (50, 0.05), (90, 0.02))  # (committed clips to wait for, then seconds before SIGKILL)


def connect(path, extension, timeout=5.0):
    con = sqlite3.connect(path, timeout=timeout, isolation_level=None)  # BEGIN/COMMIT are explicit
    con.enable_load_extension(True)
    con.load_extension(extension)
    con.enable_load_extension(False)
    return con


def is_busy(e):
    return (getattr(e, "sqlite_errorcode", 0) & 0xFF) == SQLITE_BUSY


def split_bvh(text):
    """(hierarchy, 'Frames: N', 'Frame Time: T', frame rows) of BVH text."""
    head, _, motion = text.partition("\nMOTION\n")
    lines = motion.split("\n")
    return head, lines[0], lines[1], [line for line in lines[2:] if line]


def tail(text, n=400):
    return text if len(text) <= n else "..." + text[-n:]


def fnv1a64(data):
    """The library's content hash (extension/shared/library_hash.h) as SQLite stores it (signed)."""
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h - (1 << 64) if h >= 1 << 63 else h


# ---- a reader process ---------------------------------------------------------------------


class Reader:
    def __init__(self, db, extension, expect, seed):
        self.con = connect(db, extension, timeout=0.05)  # short: SQLITE_BUSY reaches the loop, which retries
        self.expect = expect
        self.refs = {name: open(e["ref"], "rb").read() for name, e in expect.items()}
        self.rng = random.Random(seed)
        self.cache = {}
        self.stats = {k: 0 for k in KINDS}
        self.stats.update(reads=0, busy=0, empty=0, errors=[], mismatches=[])

    def ref(self, name):
        """The reference values of a clip, from its reference stream (no table involved)."""
        if name not in self.cache:
            m = self.refs[name]
            whole = self.con.execute("SELECT motion_decode(?)", (m,)).fetchone()[0]
            joints = [r[0] for r in self.con.execute("SELECT name FROM motion_joints(?)", (m,))]
            self.cache[name] = {"whole": whole, "split": split_bvh(whole), "joints": joints, "previews": {}}
        return self.cache[name]

    def mismatch(self, what):
        self.stats["mismatches"].append(what)

    def one(self, kind):
        """One read transaction; returns False when the table was empty."""
        con = self.con
        con.execute("BEGIN")
        listing = con.execute(f"SELECT name, hash, frames, bytes FROM {TABLE}").fetchall()
        names = [r[0] for r in listing]
        if len(set(names)) != len(names):
            self.mismatch(f"a name twice in one snapshot: {sorted(names)}")
        for name, h, frames, size in listing:
            e = self.expect.get(name)
            if e is None or (h, frames, size) != (e["hash"], e["frames"], e["bytes"]):
                self.mismatch(f"listing row {name}: hash, frames, bytes {(h, frames, size)}, want {e}")
        if not listing:
            con.execute("COMMIT")
            return False
        name, _, frames, _ = self.rng.choice(listing)
        if name not in self.expect:
            con.execute("COMMIT")
            return True
        ref = self.ref(name)
        head, _, _, rows = ref["split"]
        a = self.rng.randrange(frames)
        b = min(frames - 1, a + self.rng.randrange(120))
        if kind == "preview":
            level = self.rng.randint(1, 4)
            row = con.execute(f"SELECT clip, bvh, motion_frames(clip), level FROM {TABLE} WHERE name = ? AND level = ?",
                              (name, level)).fetchone()
            if row is None:
                self.mismatch(f"{name}: listed, but no row at level {level} in the same transaction")
            else:
                clip, bvh, n, got_level = row
                want_n = -(-frames // (1 << level))
                if n != want_n or got_level != level:
                    self.mismatch(f"{name} level {level}: {n} frames (level {got_level}), want ceil({frames}/2^{level}) = {want_n}")
                if level not in ref["previews"]:
                    ref["previews"][level] = con.execute("SELECT motion_decode(motion_preview(?, ?))",
                                                         (self.refs[name], level)).fetchone()[0]
                p_head, p_frames, _, p_rows = split_bvh(bvh)
                if (p_head, p_frames, p_rows) != (head, f"Frames: {want_n}", rows[::1 << level]):
                    self.mismatch(f"{name} level {level}: the preview is not every 2^{level}-th frame of the whole decode")
                if bvh != ref["previews"][level]:
                    self.mismatch(f"{name} level {level}: bvh differs from the reference stream's preview")
                if con.execute("SELECT motion_decode(?)", (clip,)).fetchone()[0] != bvh:
                    self.mismatch(f"{name} level {level}: the clip column does not decode to the bvh column")
        elif kind == "range":
            row = con.execute(f"SELECT bvh, motion_decode(motion, ?2, ?3), motion_decode(motion) FROM {TABLE} "
                              "WHERE name = ?1 AND from_frame = ?2 AND to_frame = ?3", (name, a, b)).fetchone()
            if row is None:
                self.mismatch(f"{name}: listed, but no row for frames {a}..{b} in the same transaction")
            else:
                bvh, scalar, whole = row
                r_head, r_frames, _, r_rows = split_bvh(bvh)
                if (r_head, r_frames, r_rows) != (head, f"Frames: {b - a + 1}", split_bvh(whole)[3][a:b + 1]):
                    self.mismatch(f"{name} {a}..{b}: not those rows of the whole decode in the same transaction")
                if bvh != scalar:
                    self.mismatch(f"{name} {a}..{b}: bvh column differs from motion_decode(motion, {a}, {b})")
                if whole != ref["whole"] or r_rows != rows[a:b + 1]:
                    self.mismatch(f"{name} {a}..{b}: differs from the reference stream's decode")
        elif kind == "trajectory":
            joint = self.rng.choice(ref["joints"])
            row = con.execute(f"SELECT trajectory FROM {TABLE} WHERE name = ? AND joint = ? AND from_frame = ? AND to_frame = ?",
                              (name, joint, a, b)).fetchone()
            same_txn = con.execute(f"SELECT t.x, t.y, t.z FROM {TABLE} l, motion_trajectory(l.motion, ?2, ?3, ?4) t "
                                   "WHERE l.name = ?1", (name, joint, a, b)).fetchall()
            want = [list(r) for r in con.execute("SELECT x, y, z FROM motion_trajectory(?, ?, ?, ?)",
                                                 (self.refs[name], joint, a, b))]
            if row is None:
                self.mismatch(f"{name}: listed, but no trajectory row in the same transaction")
            elif json.loads(row[0]) != want or [list(r) for r in same_txn] != want or len(want) != b - a + 1:
                self.mismatch(f"{name} {joint} {a}..{b}: trajectory differs from the reference's or the whole stream's")
        else:
            row = con.execute(f"SELECT motion, hash FROM {TABLE} WHERE name = ?", (name,)).fetchone()
            if row is None:
                self.mismatch(f"{name}: listed, but no stream in the same transaction")
            elif row[0] != self.refs[name] or row[1] != self.expect[name]["hash"]:
                self.mismatch(f"{name}: the stored stream or hash is not the reference's")
        con.execute("COMMIT")
        return True

    def run(self, stop_file, out_file):
        while not os.path.exists(stop_file) and len(self.stats["errors"]) < 20 and len(self.stats["mismatches"]) < 20:
            kind = KINDS[self.stats["reads"] % len(KINDS)]
            try:
                if self.one(kind):
                    self.stats["reads"] += 1
                    self.stats[kind] += 1
                else:
                    self.stats["empty"] += 1
                    time.sleep(0.002)  # the writer has just deleted every clip: leave it the CPU
            except sqlite3.Error as e:
                try:
                    if self.con.in_transaction:
                        self.con.execute("ROLLBACK")
                except sqlite3.Error as e2:
                    self.stats["errors"].append(f"ROLLBACK: {e2}")
                if is_busy(e):
                    self.stats["busy"] += 1
                    continue
                self.stats["errors"].append(f"{kind}: {type(e).__name__}: {e} ({getattr(e, 'sqlite_errorname', '?')})")
        json.dump(self.stats, open(out_file, "w"))


def reader_main(db, extension, expect_file, seed, stop_file, out_file):
    Reader(db, extension, json.load(open(expect_file)), int(seed)).run(stop_file, out_file)
    return 0


# ---- the driver -------------------------------------------------------------------------------


class Driver:
    def __init__(self, motion, extension, corpus, seconds, tmp):
        self.motion, self.extension, self.corpus, self.seconds, self.tmp = motion, extension, corpus, seconds, tmp
        self.checks = Checks(echo=True)
        self.check = self.checks.check
        self.expect = {}  # name -> hash, frames, bytes, ref (the .mot file), digest (sha256 of its decode)
        self.rng = random.Random(6)

    def run(self, *args, timeout=300):
        return self.checks.run(self.motion, *args, timeout=timeout)

    def summary_of(self, p, what):
        try:
            return json.loads(p.stdout)
        except ValueError:
            self.check(False, f"{what}: no summary: exit {p.returncode}, {p.stdout!r} {tail(p.stderr)!r}")
            return {}

    def link_sources(self, folder, files):
        """A folder of symbolic links; returns {clip name: file}."""
        names = {}
        for name, path in files:
            link = os.path.join(folder, name + ".bvh")
            os.makedirs(os.path.dirname(link), exist_ok=True)
            os.symlink(path, link)
            names[name] = path
        return names

    def references(self, standalone, others):
        """The reference stream of every file, encoded with the import's options: for `standalone`
        by `motion encode` (and `motion decode` of it, which motion_decode must equal), two files at
        a time; for `others` by motion_encode in SQL (cheaper than a process per file: a sanitized
        `motion` takes 0.2 s to start), which must equal `motion encode` on the standalone ones."""
        con = connect(":memory:", self.extension)
        ref_dir = os.path.join(self.tmp, "ref")
        os.makedirs(ref_dir)
        sql_options = json.dumps({"lossless": True, "segment": int(OPTIONS[OPTIONS.index("--segment") + 1])})

        def add(name, path, ref, cli_bvh=None):
            m = open(ref, "rb").read()
            data = open(path, "rb").read()
            text = con.execute("SELECT motion_decode(?)", (m,)).fetchone()[0]
            self.expect[name] = {"hash": fnv1a64(data), "bytes": len(m), "ref": ref,
                                 "frames": con.execute("SELECT motion_frames(?)", (m,)).fetchone()[0],
                                 "digest": hashlib.sha256(text.encode()).hexdigest()}
            if cli_bvh is not None:
                self.check(text == open(cli_bvh).read(), f"{name}: motion_decode of its reference differs from `motion decode`")
                self.check(con.execute("SELECT motion_encode(?, ?)", (data, sql_options)).fetchone()[0] == m,
                           f"{name}: motion_encode in SQL differs from `motion encode`")

        todo = sorted(standalone.items())
        for i in range(0, len(todo), 2):
            procs = []
            for name, path in todo[i:i + 2]:
                base = os.path.join(ref_dir, name.replace("/", "__"))
                cmd = f"'{self.motion}' encode '{path}' '{base}.mot' {' '.join(OPTIONS)} >/dev/null && " \
                      f"'{self.motion}' decode '{base}.mot' '{base}.bvh'"
                procs.append((name, path, base, subprocess.Popen(["/bin/sh", "-c", cmd], stderr=subprocess.PIPE)))
            for name, path, base, p in procs:
                err = p.communicate(timeout=300)[1]
                self.check(p.returncode == 0, f"reference of {path}: {err!r}")
                if p.returncode == 0:
                    add(name, path, base + ".mot", base + ".bvh")
        for name, path in sorted(others.items()):
            if name in self.expect:
                continue
            ref = os.path.join(ref_dir, name.replace("/", "__") + ".mot")
            stream = con.execute("SELECT motion_encode(?, ?)", (open(path, "rb").read(), sql_options)).fetchone()[0]
            open(ref, "wb").write(stream)
            add(name, path, ref)
        con.close()

    def verify_library(self, db, names, what, decoded=frozenset()):
        """integrity_check and WAL mode; every clip is one of `names`, once, with its file's hash and its
        reference stream, and (unless in `decoded`: checked before) its bvh column, read through the
        table, is the decode of that stream. Returns the names present."""
        con = connect(db, self.extension)
        self.check(con.execute("PRAGMA integrity_check").fetchall() == [("ok",)], f"{what}: integrity_check")
        if not con.execute("SELECT 1 FROM sqlite_schema WHERE name = ?", (TABLE,)).fetchall():
            self.check(what.startswith("killed"), f"{what}: no table {TABLE}")  # killed before it was created
            con.close()
            return set()
        self.check(con.execute("PRAGMA journal_mode").fetchone()[0] == "wal", f"{what}: not in WAL mode")
        rows = con.execute(f"SELECT name, hash, motion FROM {TABLE}").fetchall()
        present = [r[0] for r in rows]
        self.check(len(set(present)) == len(present), f"{what}: a clip twice: {sorted(present)}")
        self.check(set(present) <= set(names), f"{what}: clips that were not imported: {set(present) - set(names)}")
        for name, h, m in rows:
            e = self.expect.get(name)
            if e is None:
                continue
            self.check(h == e["hash"], f"{what}: {name}: hash {h}, want {e['hash']}")
            self.check(m == open(e["ref"], "rb").read(), f"{what}: {name}: the stream is not the reference stream")
            if name not in decoded:
                bvh = con.execute(f"SELECT bvh FROM {TABLE} WHERE name = ?", (name,)).fetchone()[0]
                self.check(hashlib.sha256(bvh.encode()).hexdigest() == e["digest"],
                           f"{what}: {name}: its bvh column is not the decode of the reference stream")
        con.close()
        return set(present)

    def import_(self, db, src, *extra):
        return self.run("import", db, src, *OPTIONS, *extra)

    # -- 1. one writer, four readers --

    def concurrency(self, src, names):
        db = os.path.join(self.tmp, "conc.db")
        first = next(n for n in sorted(names) if "/" not in n)  # a file given itself is named by its stem
        p = self.run("import", db, os.path.join(src, first + ".bvh"), *OPTIONS)  # creates the table (WAL)
        self.check(p.returncode == 0, f"first import: {tail(p.stderr)}")
        expect_file = os.path.join(self.tmp, "expect.json")
        json.dump({n: self.expect[n] for n in names if n in self.expect}, open(expect_file, "w"))
        stop = os.path.join(self.tmp, "stop")
        readers = [subprocess.Popen([sys.executable, os.path.abspath(__file__), "--reader", db, self.extension, expect_file,
                                     str(i), stop, os.path.join(self.tmp, f"reader{i}.json")], env=READER_ENV)
                   for i in range(READERS)]
        con = connect(db, self.extension)
        t0 = time.monotonic()
        rounds = committed = deleted = 0
        wal_sizes = []
        try:
            while time.monotonic() - t0 < self.seconds:
                present = {r[0] for r in con.execute(f"SELECT name FROM {TABLE}")}
                p = self.import_(db, src, "--jobs", str(1 + rounds % 2))
                s = self.summary_of(p, f"round {rounds}")
                want = {"files": len(names), "imported": len(names) - len(present), "skipped": len(present), "failed": 0}
                self.check(p.returncode == 0 and {k: s.get(k) for k in want} == want,
                           f"round {rounds}: import exit {p.returncode}, {s}, want {want}: {tail(p.stderr)}")
                committed += s.get("imported", 0)
                rounds += 1
                wal_sizes.append(os.path.getsize(db + "-wal") if os.path.exists(db + "-wal") else 0)
                # Delete a random part (every 5th round all) of the clips: the next import puts them back.
                victims = sorted(names) if rounds % 5 == 0 else self.rng.sample(sorted(names), len(names) // 2)
                for attempt in range(100):
                    try:
                        con.execute("BEGIN IMMEDIATE")
                        con.executemany(f"DELETE FROM {TABLE} WHERE name = ?", [(v,) for v in victims])
                        con.execute("COMMIT")
                        deleted += len(victims)
                        break
                    except sqlite3.Error as e:
                        if con.in_transaction:
                            con.execute("ROLLBACK")
                        self.check(is_busy(e), f"round {rounds}: deleting clips: {e}")
                        if not is_busy(e):
                            break
        finally:
            open(stop, "w").close()
            for r in readers:
                try:
                    r.wait(timeout=120)
                except subprocess.TimeoutExpired:
                    r.kill()  # a reader this test started
                    r.wait()
        elapsed = time.monotonic() - t0
        con.close()
        stats = []
        for i, r in enumerate(readers):
            self.check(r.returncode == 0, f"reader {i}: exit {r.returncode}")
            out = os.path.join(self.tmp, f"reader{i}.json")
            st = json.load(open(out)) if os.path.exists(out) else {"reads": 0, "errors": ["no result"], "mismatches": []}
            stats.append(st)
            self.check(not st["errors"], f"reader {i}: errors other than SQLITE_BUSY: {st['errors'][:5]}")
            self.check(not st["mismatches"], f"reader {i}: wrong values: {st['mismatches'][:5]}")
            # Kinds go round in turn: 4 reads cover each; a reader that read nothing tested nothing.
            self.check(st["reads"] >= len(KINDS), f"reader {i}: only {st['reads']} reads")
        self.check(rounds >= 1 and committed > 0, f"the writer committed nothing ({rounds} rounds)")
        print(f"concurrency: {elapsed:.1f} s, {rounds} imports, {committed} clips committed, {deleted} deleted, "
              f"WAL after each import: largest {max(wal_sizes, default=0)} bytes, last {wal_sizes[-1:]}, "
              f"{sum(1 for a, b in zip(wal_sizes, wal_sizes[1:]) if b < a)} resets")
        for i, st in enumerate(stats):
            print(f"  reader {i}: {st['reads']} reads ({', '.join(f'{k} {st.get(k, 0)}' for k in KINDS)}), "
                  f"{st.get('busy', 0)} SQLITE_BUSY retried, {st.get('empty', 0)} empty snapshots")

        self.verify_library(db, names, "after the concurrent run")
        p = self.import_(db, src)
        s = self.summary_of(p, "last import")
        self.check(p.returncode == 0 and s.get("failed") == 0, f"last import: {p.returncode} {s} {tail(p.stderr)}")
        present = self.verify_library(db, names, "after the last import")
        self.check(present == set(names), f"after the last import: missing {set(names) - present}")

    # -- 2. SIGKILL in the middle of an import --

    def committed(self, poll):
        try:
            return poll.execute(f"SELECT count(*) FROM {TABLE}_clip").fetchone()[0]
        except sqlite3.Error:
            return 0  # no table yet, or busy

    def kills(self, src, names):
        db = os.path.join(self.tmp, "kill.db")
        args = [self.motion, "import", db, src, *OPTIONS, "--jobs", "1"]
        before = 0
        decoded = set()  # clips whose decode was checked after an earlier kill (their bytes are checked again)
        for wait_for, delay in KILLS:
            p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            poll = sqlite3.connect(db, timeout=0.05, isolation_level=None)
            while p.poll() is None and self.committed(poll) < wait_for:
                time.sleep(0.005)
            time.sleep(delay)
            at = self.committed(poll)
            poll.close()
            p.send_signal(signal.SIGKILL)  # the import this test started
            out, err = p.communicate(timeout=60)
            self.check(p.returncode == -signal.SIGKILL,
                       f"kill after {wait_for} clips: the import was not running (exit {p.returncode}: {out} {tail(err)})")
            present = self.verify_library(db, names, f"killed after {at} committed clips", decoded=decoded)
            self.check(before <= at <= len(present) < len(names),
                       f"killed after {at} committed clips: {len(present)} clips are left, {before} before the run")
            print(f"kill: waited for {wait_for} committed clips (+{delay} s), {len(present)} committed at the kill")
            before = len(present)
            decoded = present
        p = self.run(*args[1:])
        s = self.summary_of(p, "resumed import")
        want = {"files": len(names), "imported": len(names) - before, "skipped": before, "failed": 0}
        self.check(p.returncode == 0 and {k: s.get(k) for k in want} == want,
                   f"resumed import: exit {p.returncode}, {s}, want {want}: {tail(p.stderr)}")
        present = self.verify_library(db, names, "after the resumed import")
        self.check(present == set(names), f"after the resumed import: missing {set(names) - present}")
        con = sqlite3.connect(db)
        self.check(con.execute(f"SELECT count(*), count(DISTINCT name), count(DISTINCT hash) FROM {TABLE}_clip").fetchone()
                   == (len(names),) * 3, "after the resumed import: not every file exactly once")
        con.close()

    def main(self):
        bandai = os.path.join(self.corpus, "bandai1")
        if not os.path.isdir(bandai):
            if in_ci():
                self.check(False, f"CI is set but the corpus is missing: {self.corpus}")
                return self.checks.summary()
            print(f"skip: no corpus at {self.corpus}")
            return 77
        files = sorted(f for f in os.listdir(bandai) if f.endswith(".bvh"))[:KILL_CLIPS]
        kill_files = [(f[:-4], os.path.join(bandai, f)) for f in files]
        # Every third of those, and clips of other skeletons, rates and exporters, in subfolders.
        conc_files = kill_files[::3] + [
            ("cmu/01_01", os.path.join(self.corpus, "cmu", "01_01.bvh")),
            ("exporters/freebvh", os.path.join(self.corpus, "exporters", "freebvh.bvh")),
            ("exporters/sinusoidal", os.path.join(self.corpus, "exporters", "sinusoidal.bvh"))]
        conc_src, kill_src = os.path.join(self.tmp, "conc-src"), os.path.join(self.tmp, "kill-src")
        conc = self.link_sources(conc_src, conc_files)
        kill = self.link_sources(kill_src, kill_files)
        t0 = time.monotonic()
        # `motion encode` + `motion decode` for every 4th bandai1 clip of the concurrent set and the others.
        standalone = {n: conc[n] for n in sorted(conc)[::4] + [n for n in conc if "/" in n]}
        self.references(standalone, {**conc, **kill})
        print(f"references: {len(self.expect)} clips in {time.monotonic() - t0:.1f} s")
        t0 = time.monotonic()
        self.concurrency(conc_src, sorted(conc))
        print(f"concurrency part: {time.monotonic() - t0:.1f} s")
        t0 = time.monotonic()
        self.kills(kill_src, sorted(kill))
        print(f"kill part: {time.monotonic() - t0:.1f} s")
        return self.checks.summary()


def with_sanitizer_runtimes(extension):
    """An extension built with MOTION_SANITIZE needs the ASan and UBSan runtimes loaded first in
    Python (as scripts/test does for the SQL tests): re-runs this script with them preloaded and
    leak checks off (the interpreter's own allocations), keeping the caller's settings for the
    `motion` processes it starts. Returns only when nothing is to be done."""
    if not is_sanitized(extension) or "MOTION_TEST_SAVED_ENV" in os.environ:
        return
    saved = {k: os.environ.get(k) for k in ("LD_PRELOAD", "ASAN_OPTIONS")}
    env = dict(os.environ, LD_PRELOAD=runtime_preload(), ASAN_OPTIONS="detect_leaks=0:abort_on_error=1",
               MOTION_TEST_SAVED_ENV=json.dumps(saved))
    os.execve(sys.executable, [sys.executable, *sys.argv], env)


def restore_child_environment():
    """After with_sanitizer_runtimes: the `motion` processes get the caller's LD_PRELOAD and
    ASAN_OPTIONS back; reader processes are started with READER_ENV (this process's)."""
    global READER_ENV
    READER_ENV = dict(os.environ)
    for k, v in json.loads(os.environ.get("MOTION_TEST_SAVED_ENV", "{}")).items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v


READER_ENV = None


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "--reader":
        return reader_main(*sys.argv[2:8])
    motion, extension, corpus = (os.path.abspath(a) for a in sys.argv[1:4])
    seconds = float(sys.argv[4]) if len(sys.argv) > 4 else 60.0
    with_sanitizer_runtimes(extension)
    restore_child_environment()
    with tempfile.TemporaryDirectory() as tmp:
        return Driver(motion, extension, corpus, seconds, tmp).main()


if __name__ == "__main__":
    sys.exit(main())
