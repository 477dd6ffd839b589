#!/usr/bin/python3
"""The hostile-input suite (issue 19; docs/reliability.md, "The hostile-input suite").

usage: run_hostile.py MOTION EXTENSION SQLITE3 MEASURED_RUN

MOTION the command line, EXTENSION build/lib/motion.so, SQLITE3 the sqlite3 shell (the SQL
cases run in it), MEASURED_RUN the launcher of measured_run.cc.

Writes the crafted classes into a temporary folder (inputs.py: wide skeletons, static
clips of many values per stream byte in every codec, streams claiming many frames or
joints with correct CRCs, deep skeletons), runs every entry point on each in a process of
its own (cases.py: the CLI commands, the scalar and table-valued functions and the
motion_library columns, the SQL ones under SQLITE_LIMIT_LENGTH 10 MB and the default),
and measures its time and peak RSS. Prints a row per case and the worst ratios per entry
point, then checks that each case succeeded or failed with a clear error within its
timeout, and that its time and memory stay within the bounds of bounds.py. Exit 1 on any
failure.
"""
import os
import re
import shutil
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from types import SimpleNamespace

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "support"))
import bounds  # noqa: E402
import cases  # noqa: E402
import inputs  # noqa: E402
import measure  # noqa: E402
import report  # noqa: E402
from motion_sql import connect  # noqa: E402

TIMEOUT = 120  # seconds per process: a case still running then is a hang
WORKERS = 2
# Errors of SQLite's own (not the extension's) that are clear: a readfile() over the limit.
SQLITE_ERRORS = ("string or blob too big",)


def run_all(env, case_list):
    with ThreadPoolExecutor(WORKERS) as pool:
        return list(pool.map(lambda c: (c, measure.run(env.launcher, c.argv, TIMEOUT)), case_list))


def baseline(env, argv):
    """(peak RSS, seconds) of a process that only starts (and loads the extension): the least of 5."""
    runs = [measure.run(env.launcher, argv, TIMEOUT) for _ in range(5)]
    return min(r.peak for r in runs), min(r.seconds for r in runs)


def shell_error(stderr):
    """The message of the sqlite3 shell's "Error: stepping, MESSAGE (CODE)"."""
    lines = [x for x in stderr.splitlines() if "rror" in x.split(":")[0]] or stderr.strip().splitlines()
    line = lines[0] if lines else "(no message)"
    m = re.match(r"^(?:Parse |Runtime )?[Ee]rror:(?: near line \d+:)?(?: stepping,| in prepare,)? (.*?)(?: \(\d+\))?$", line)
    return m.group(1) if m else line


def evaluate(case, run, base):
    r = SimpleNamespace(case=case, bytes_in=case.inp.size, problem=None)
    peak, seconds = base[case.kind]
    r.excess = max(0, run.peak - peak)
    if run.timed_out:
        r.problem = "TIMEOUT after %d s" % TIMEOUT
    elif run.status < 0:
        r.problem = "KILLED by signal %d" % -run.status
    r.outcome, r.bytes_out, r.seconds = "ok", 0, max(0.0, run.seconds - seconds)
    if case.kind == "cli":
        if run.status == 0:
            r.bytes_out = os.path.getsize(case.out_file) if case.out_file else run.stdout_bytes
        else:
            r.outcome = run.stderr.strip().splitlines()[0] if run.stderr.strip() else "(no message)"
            r.bytes_out = len(run.stderr.encode())
            if not r.problem and (run.status not in (1, 2) or not r.outcome.startswith("motion: ")):
                r.problem = "UNCLEAR exit %d: %s" % (run.status, r.outcome)
        if case.scratch and os.path.isfile(case.out_file):
            os.remove(case.out_file)
        return r
    if run.status == 0:
        lines = run.stdout.split()
        try:
            r.bytes_out = int(float(lines[-1]))
        except (IndexError, ValueError):
            r.problem = r.problem or "NO RESULT: %r" % run.stdout[-200:]
    else:
        r.outcome = shell_error(run.stderr)
        r.bytes_out = len(r.outcome.encode())
        if not r.problem and not (r.outcome.startswith("motion: ") or r.outcome in SQLITE_ERRORS):
            r.problem = "UNCLEAR exit %d: %s" % (run.status, r.outcome)
    return r


def library_of(extension, inp, db):
    """The library Input of database db, whose one clip is named inp.name."""
    con = connect(extension, db)
    (stream,) = con.execute("SELECT motion FROM library WHERE name = ?", (inp.name,)).fetchone()
    # Out of WAL mode (motion import sets it), so that readers in parallel need no -shm writes.
    con.execute("PRAGMA journal_mode=DELETE")
    con.close()
    return inputs.library_input(inp, db, stream)


def main(motion, extension, sqlite3_shell, launcher):
    tmp = tempfile.mkdtemp(prefix="motion-hostile-")
    try:
        os.makedirs(os.path.join(tmp, "out"))
        os.makedirs(os.path.join(tmp, "lib"))
        env = SimpleNamespace(motion=motion, extension=extension, sqlite3=sqlite3_shell, tmp=tmp, launcher=launcher)
        base = {"cli": baseline(env, [motion, "--version"]),
                "sql": baseline(env, cases.shell(env, ":memory:", ["SELECT 0;"]))}
        bvhs = inputs.bvh_inputs(tmp)
        by_name = {b.name: b for b in bvhs}
        phase1 = run_all(env, [cases.encode_case(env, by_name[b], name, flags) for b, name, flags in inputs.ENCODES])
        results = [evaluate(c, run, base) for c, run in phase1]
        encoded = {c.stream: c.out_file for c, run in phase1 if run.status == 0}
        streams = inputs.stream_inputs(tmp, encoded)
        phase2 = run_all(env, cases.phase2(env, [b for b in bvhs if not b.seed] + streams))
        results += [evaluate(c, run, base) for c, run in phase2]
        libraries = [library_of(extension, c.inp, c.db) for c, run in phase2
                     if c.db and run.status == 0 and os.path.isfile(c.db)]
        phase3 = run_all(env, cases.phase3(env, libraries))
        results += [evaluate(c, run, base) for c, run in phase3]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    print("baselines: cli %.1f MB %.3f s (motion --version), sql %.1f MB %.3f s (sqlite3, the extension loaded)" % (
        base["cli"][0] / 1e6, base["cli"][1], base["sql"][0] / 1e6, base["sql"][1]))
    report.table(results)
    print()
    report.worst(results)
    failures = [(r, r.problem) for r in results if r.problem]
    failures += [(r, p) for r in results if not r.problem for p in bounds.problems(r)]
    print()
    print("bounds: seconds <= %g ms x (in + out) + %g s; peak RSS above the baseline <= %d KiB x (in + out) + %d MiB"
          % (bounds.TIME_PER_BYTE * 1e3, bounds.TIME_CONSTANT, bounds.MEMORY_PER_BYTE >> 10, bounds.MEMORY_CONSTANT >> 20))
    for r in results:
        if bounds.todo(r):
            print("TODO (time not asserted) %s on %s: %s" % (r.case.entry, report.name(r), bounds.todo(r)))
        if bounds.note(r):
            print("NOTE %s on %s: %s" % (r.case.entry, report.name(r), bounds.note(r)))
    for r, p in failures:
        print("FAIL %s on %s: %s" % (r.case.entry, report.name(r), p))
    print("%d cases, %d failed" % (len(results), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*(os.path.abspath(a) for a in sys.argv[1:5])))
