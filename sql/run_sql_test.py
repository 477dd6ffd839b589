#!/usr/bin/env python3
"""Runs one SQL test script through the sqlite3 shell with the extension loaded.

usage: run_sql_test.py SQLITE3 EXTENSION SCRIPT.sql
The expected output is SCRIPT.expected beside the script; the test passes when
the shell's stdout equals it exactly and the shell exits 0.

A script that tests errors has SCRIPT.stderr beside it as well: then the shell
runs without `.bail on` (every statement runs, errors or not), its stderr must
equal SCRIPT.stderr exactly ("Runtime error near line N: motion: ..."), and it
must exit 1 when SCRIPT.stderr is not empty. The shell runs in the script's
folder, so `.read fixtures/NAME.sql` includes a shared fixture.
"""
import os
import subprocess
import sys


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def main() -> int:
    shell, extension, script = sys.argv[1:4]
    base = os.path.splitext(script)[0]
    expected = read(base + ".expected")
    expected_err = read(base + ".stderr") if os.path.exists(base + ".stderr") else None
    ext = os.path.splitext(extension)[0]
    second = "-- errors expected\n" if expected_err is not None else ".bail on\n"
    # The prefix takes two lines, so the shell's "near line N" is the script's line + 2.
    stdin = f".load {ext}\n" + second + read(script)
    proc = subprocess.run([shell, ":memory:"], input=stdin, capture_output=True, text=True,
                          cwd=os.path.dirname(os.path.abspath(script)), timeout=300)
    want_rc = 0 if not expected_err else 1
    ok = proc.returncode == want_rc and proc.stdout == expected
    if expected_err is not None:
        ok = ok and proc.stderr == expected_err
    if not ok:
        sys.stdout.write(f"FAIL {script} (exit {proc.returncode}, expected {want_rc})\n--- expected\n{expected}"
                         f"--- got\n{proc.stdout}")
        if expected_err is not None:
            sys.stdout.write(f"--- expected stderr\n{expected_err}")
        sys.stdout.write(f"--- stderr\n{proc.stderr}")
        return 1
    print(f"ok {script}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
