#!/usr/bin/env python3
"""motion node and the --cluster clients on 127.0.0.1 (docs/cluster.md): starting, joining,
a clean stop on SIGINT and SIGTERM, the errors for a bad address, a taken port, an id clash
and an unreachable cluster; import, ls, export, search and nearest through the cluster agree with a local
library; go-dqlite's `dqlite` shell runs the extension's SQL against the cluster.

usage: node_tests.py MOTION EXTENSION
"""
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import Checks  # noqa: E402
from dqlite_cluster import Cluster, free_port, _die_with_parent  # noqa: E402
import motion_sql  # noqa: E402

checks = Checks()
check = checks.check
MOTION, EXTENSION = (os.path.abspath(a) for a in sys.argv[1:3])


def run(*args, timeout=120):
    return subprocess.run([MOTION, *args], capture_output=True, text=True, timeout=timeout,
                          preexec_fn=_die_with_parent)


def node_errors(tmp):
    data = os.path.join(tmp, "bad")
    p = run("node", "--id", "1", "--address", "nonsense", "--data", data)
    check(p.returncode == 2 and "--address takes HOST:PORT" in p.stderr, f"bad address: {p.returncode} {p.stderr!r}")
    p = run("node", "--id", "0", "--address", "127.0.0.1:1", "--data", data)
    check(p.returncode == 2 and "--id takes a whole number" in p.stderr, f"id 0: {p.returncode} {p.stderr!r}")
    p = run("node", "--address", "127.0.0.1:1", "--data", data)
    check(p.returncode == 2 and "--id is required" in p.stderr, f"no id: {p.returncode} {p.stderr!r}")
    p = run("node", "--id", "1", "--address", "256.1.1.1:9000", "--data", data)
    check(p.returncode == 1 and "cannot listen on 256.1.1.1:9000" in p.stderr, f"unbindable: {p.returncode} {p.stderr!r}")
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen(1)
        port = taken.getsockname()[1]
        p = run("node", "--id", "1", "--address", f"127.0.0.1:{port}", "--data", os.path.join(tmp, "taken"))
        check(p.returncode == 1 and f"cannot listen on 127.0.0.1:{port}" in p.stderr, f"taken port: {p.stderr!r}")
    p = run("node", "--id", "4", "--address", f"127.0.0.1:{free_port()}", "--data", os.path.join(tmp, "lonely"))
    check(p.returncode == 2 and "a new cluster starts with --id 1" in p.stderr, f"new id 4 alone: {p.stderr!r}")
    nobody = f"127.0.0.1:{free_port()}"
    p = run("node", "--id", "4", "--address", f"127.0.0.1:{free_port()}", "--data", os.path.join(tmp, "unreach"),
            "--join", nobody)
    check(p.returncode == 1 and f"cannot join the cluster at {nobody}" in p.stderr
          and "no node of the cluster answers" in p.stderr, f"unreachable cluster: {p.returncode} {p.stderr!r}")


def clashes_and_stops(tmp):
    c = Cluster(MOTION, os.path.join(tmp, "clash"), 2)
    try:
        p = run("node", "--id", "1", "--address", f"127.0.0.1:{free_port()}", "--data", os.path.join(tmp, "one"),
                "--join", c.address(1))
        check(p.returncode == 2 and "--id 1 founds a new cluster" in p.stderr, f"join as 1: {p.stderr!r}")
        p = run("node", "--id", "2", "--address", f"127.0.0.1:{free_port()}", "--data", os.path.join(tmp, "two"),
                "--join", c.address(1))
        check(p.returncode == 1 and f"id clash: node 2 is in the cluster at {c.address(2)}" in p.stderr,
              f"id clash: {p.returncode} {p.stderr!r}")
        for i, sig in ((2, signal.SIGTERM), (1, signal.SIGINT)):
            proc = c.kill(i, sig)
            out = proc.stdout.read()
            check(proc.returncode == 0 and "stopped" in out, f"node {i} on {sig.name}: {proc.returncode} {out!r}")
        # Restarted from its data directory, node 1 leads again (node 2's vote comes back with it).
        c.start(1)
        c.start(2)
        check(c.wait_for_leader() in (1, 2), "no leader after the restart")
    finally:
        c.stop_all()


def clients(tmp):
    demo = os.path.join(tmp, "demo")
    check(run("demo", demo, timeout=300).returncode == 0, "motion demo failed")
    local = os.path.join(tmp, "local.db")
    c = Cluster(MOTION, os.path.join(tmp, "clients"), 3)
    try:
        spec = c.spec()
        for target in (["--cluster", spec], [local]):
            p = run("import", *target, demo, "--lossless", "--jobs", "2")
            check(p.returncode == 0, f"import {target}: {p.stderr}")
            summary = json.loads(p.stdout) if p.returncode == 0 else {}
            check(summary.get("imported") == 4, f"import {target}: {summary}")
        p = run("import", "--cluster", spec, demo)
        summary = json.loads(p.stdout) if p.returncode == 0 else {}
        check(summary.get("skipped") == 4 and summary.get("imported") == 0, f"import again skips: {summary} {p.stderr}")
        # Any node's address finds the leader.
        follower = next(i for i in (1, 2, 3) if i != c.leader())
        ls_cluster = run("ls", "--cluster", c.address(follower))
        ls_local = run("ls", local)
        check(ls_cluster.returncode == 0 and ls_cluster.stdout == ls_local.stdout,
              f"ls through the cluster: {ls_cluster.stderr} {ls_cluster.stdout!r} vs {ls_local.stdout!r}")
        for extra in ([], ["--from", "10", "--to", "19"], ["--precision", "2"]):
            a = run("export", "--cluster", spec, "walk_cmu", "-", *extra)
            b = run("export", local, "walk_cmu", "-", *extra)
            check(a.returncode == 0 and a.stdout == b.stdout, f"export {extra} through the cluster: {a.stderr}")
        # The content queries (issue 14) answer on the leader as on the file.
        for args in (["search", "Hand_R", "--y", "0..", "--json"], ["search", "Head_end", "--frame", "0..9"],
                     ["nearest", "walk_cmu", "40", "-k", "5"], ["nearest", "dance_bandai", "7", "--exclude", "clip",
                                                               "--json"]):
            a = run(args[0], "--cluster", spec, *args[1:])
            b = run(args[0], local, *args[1:])
            check(a.returncode == 0 and b.returncode == 0 and a.stdout == b.stdout and a.stdout.strip(),
                  f"{' '.join(args)} through the cluster: {a.returncode} {a.stderr} {a.stdout[:200]!r} vs "
                  f"{b.stdout[:200]!r}")
        p = run("export", "--cluster", spec, "nope", "-")
        check(p.returncode == 1 and f"cluster {spec}: no clip named 'nope' in library" in p.stderr, f"{p.stderr!r}")
        p = run("ls", "--cluster", "127.0.0.1:99999")
        check(p.returncode == 1 and "--cluster takes HOST:PORT" in p.stderr, f"bad --cluster: {p.stderr!r}")
        p = run("ls", "--cluster", spec, "extra.db")
        check(p.returncode == 2 and "usage: motion ls" in p.stderr, f"ls with both: {p.returncode} {p.stderr!r}")

        # go-dqlite's shell: the extension's functions run on the leader.
        shell = shutil.which("dqlite")
        check(shell is not None, "go-dqlite's dqlite shell is not installed (bash scripts/setup installs go-dqlite)")
        if shell:
            p = subprocess.run([shell, "-s", spec, "library",
                                "SELECT name, motion_info(motion) FROM library ORDER BY name"],
                               capture_output=True, text=True, timeout=60, preexec_fn=_die_with_parent)
            rows = [line.split("|", 1) for line in p.stdout.splitlines() if "|" in line]
            frames = {name: json.loads(info)["frames"] for name, info in rows}
            want = dict(motion_sql.connect(EXTENSION, local).execute(
                "SELECT name, motion_frames(motion) FROM library").fetchall())
            check(p.returncode == 0 and frames == want, f"dqlite shell motion_info: {p.stderr} {frames} vs {want}")
    finally:
        c.stop_all()


def main():
    with tempfile.TemporaryDirectory(prefix="motion_node_tests_") as tmp:
        node_errors(tmp)
        clashes_and_stops(tmp)
        clients(tmp)
    return checks.summary()


if __name__ == "__main__":
    sys.exit(main())
