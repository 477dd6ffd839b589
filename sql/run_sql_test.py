#!/usr/bin/env python3
"""Runs one SQL test script through the sqlite3 shell with the extension loaded.

usage: run_sql_test.py SQLITE3 EXTENSION SCRIPT.sql
The expected output is SCRIPT.expected beside the script; the test passes when
the shell's stdout equals it exactly and the shell exits 0.
"""
import os
import subprocess
import sys


def main() -> int:
    shell, extension, script = sys.argv[1:4]
    expected_path = os.path.splitext(script)[0] + ".expected"
    ext = os.path.splitext(extension)[0]
    with open(script, encoding="utf-8") as f:
        sql = f.read()
    stdin = f".load {ext}\n.bail on\n" + sql
    proc = subprocess.run([shell, ":memory:"], input=stdin, capture_output=True, text=True,
                          cwd=os.path.dirname(script), timeout=300)
    with open(expected_path, encoding="utf-8") as f:
        expected = f.read()
    if proc.returncode != 0 or proc.stdout != expected:
        sys.stdout.write(f"FAIL {script} (exit {proc.returncode})\n--- expected\n{expected}--- got\n{proc.stdout}"
                         f"--- stderr\n{proc.stderr}")
        return 1
    print(f"ok {script}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
