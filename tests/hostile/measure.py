"""Runs one program in a fresh process and measures it, through measured_run (a small C++
launcher, tests/hostile/measured_run.cc: a child forked from Python would count Python's
pages in its peak RSS).

    run(launcher, argv, timeout) -> Run
Run fields: status (exit code, or -signal), timed_out, seconds (wall), peak (bytes,
ru_maxrss of the child from wait4), stdout_bytes, stdout (its text, "" past 1 MB), stderr. A child still running after
`timeout` seconds is killed (SIGKILL) and reported with timed_out set.
"""
import os
import subprocess
import tempfile


class Run:
    pass


def run(launcher, argv, timeout):
    with tempfile.TemporaryDirectory(prefix="motion-run-") as d:
        out, err = os.path.join(d, "out"), os.path.join(d, "err")
        p = subprocess.run([launcher, str(timeout), out, err] + list(argv), capture_output=True, text=True,
                           timeout=timeout + 60)
        fields = p.stdout.split()
        if p.returncode != 0 or len(fields) != 4:
            raise RuntimeError("measured_run %s: exit %d: %s" % (argv, p.returncode, p.stderr))
        r = Run()
        r.status, r.timed_out, r.seconds = int(fields[0]), fields[1] == "1", float(fields[2])
        r.peak = int(fields[3]) * 1024
        r.stdout_bytes = os.path.getsize(out)
        with open(out, "rb") as f:
            r.stdout = f.read().decode(errors="replace") if r.stdout_bytes <= 1 << 20 else ""
        with open(err, "rb") as f:
            r.stderr = f.read().decode(errors="replace")
        return r
