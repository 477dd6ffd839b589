#!/usr/bin/env python3
"""The replicated library's figures (docs/results.md, "A replicated library"), on 127.0.0.1:

1. import of a folder into a fresh 3-node cluster against a local import, same options;
2. the point query `SELECT motion_info(motion) FROM library WHERE name = ?` through the
   cluster (one connection to the leader; median and 90th percentile over N queries);
3. leader loss, K cycles: SIGKILL the leader while an import runs, time until a probe
   write succeeds on the new leader, restart the killed node; the imports (restarted into
   a new table when one finishes) then hold every clip exactly once, each stream equal to
   the local import's.

usage: python3 bench/cluster_bench.py build/bin/motion build/lib/motion.so FOLDER [--cycles K] [--queries N]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "support"))
from dqlite_cluster import Cluster, Connection, _die_with_parent  # noqa: E402
import motion_sql  # noqa: E402

OPTIONS = ["--codec", "ikbp", "--max-error", "0.1", "--jobs", "2", "-q"]


def import_once(motion, target, folder, table="library"):
    p = subprocess.run([motion, "import", *target, folder, *OPTIONS, "--table", table], capture_output=True,
                       text=True, timeout=3600, preexec_fn=_die_with_parent)
    if p.returncode != 0:
        raise RuntimeError(f"import {target}: {p.stderr}")
    return json.loads(p.stdout)


def start_import(motion, spec, folder, table):
    return subprocess.Popen([motion, "import", "--cluster", spec, folder, *OPTIONS, "--table", table],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_die_with_parent)


def probe_write(cluster, deadline):
    """Seconds until an INSERT into probe succeeds on some leader (polling every 20 ms)."""
    t0 = time.time()
    while time.time() < deadline:
        lead = cluster.leader()
        if lead is not None:
            try:
                c = Connection(cluster.address(lead), timeout=5)
                ok = c.exec("INSERT INTO probe(t) VALUES(?1)", int(time.time() * 1000))
                c.close()
                if ok:
                    return time.time() - t0
            except OSError:
                pass
        time.sleep(0.02)
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("motion")
    ap.add_argument("extension")
    ap.add_argument("folder")
    ap.add_argument("--cycles", type=int, default=20)
    ap.add_argument("--queries", type=int, default=500)
    a = ap.parse_args()
    motion, extension, folder = (os.path.abspath(x) for x in (a.motion, a.extension, a.folder))
    print(f"load average before: {os.getloadavg()}")
    with tempfile.TemporaryDirectory(prefix="motion_cluster_bench_") as tmp:
        local = os.path.join(tmp, "local.db")
        s = import_once(motion, [local], folder)
        local_rate = s["imported"] / s["seconds"]
        print(f"local import: {s['imported']} clips in {s['seconds']:.1f} s = {local_rate:.2f} clips/s "
              f"(load {os.getloadavg()[0]:.2f})")
        want = dict(motion_sql.connect(extension, local).execute("SELECT name, clip FROM library").fetchall())
        c = Cluster(motion, os.path.join(tmp, "cluster"), 3)
        try:
            spec = c.spec()
            s = import_once(motion, ["--cluster", spec], folder)
            rate = s["imported"] / s["seconds"]
            print(f"cluster import: {s['imported']} clips in {s['seconds']:.1f} s = {rate:.2f} clips/s, "
                  f"{rate / local_rate:.2f} x local (load {os.getloadavg()[0]:.2f})")

            conn = Connection(c.address(c.leader()))
            name = sorted(want)[len(want) // 2]
            times = []
            for _ in range(a.queries):
                t0 = time.perf_counter()
                conn.query("SELECT motion_info(motion) FROM library WHERE name = ?1", name)
                times.append((time.perf_counter() - t0) * 1000)
            conn.close()
            times.sort()
            print(f"point query motion_info through the cluster: median {statistics.median(times):.2f} ms, "
                  f"p90 {times[int(len(times) * 0.9)]:.2f} ms over {a.queries} (load {os.getloadavg()[0]:.2f})")

            Connection(c.address(c.leader())).exec("CREATE TABLE probe(t INTEGER)")
            gaps, tables, table = [], [], None
            importer = None
            for cycle in range(a.cycles):
                if importer is None or importer.poll() is not None:
                    if importer is not None and importer.returncode != 0:
                        print(f"  import into {table} exited {importer.returncode}: {importer.stderr.read()[-300:]}")
                    table = f"cycle{cycle}"
                    tables.append(table)
                    importer = start_import(motion, spec, folder, table)
                    time.sleep(3)
                old = c.wait_for_leader()
                c.kill(old)
                gap = probe_write(c, time.time() + 30)
                gaps.append(gap)
                c.start(old)
                time.sleep(1.5)
                print(f"  cycle {cycle + 1}: killed node {old}, writes resumed after "
                      f"{'never' if gap is None else f'{gap:.2f} s'}, load {os.getloadavg()[0]:.2f}")
            out, err = importer.communicate(timeout=3600)
            if importer.returncode != 0:
                print(f"  last import exited {importer.returncode}: {err[-300:]}")
            # Imports that stopped (a failover beyond their budget) are rerun: they skip what was committed.
            lost = duplicated = differ = 0
            for t in tables:
                import_once(motion, ["--cluster", spec], folder, t)
                conn = Connection(c.address(c.wait_for_leader()))
                conn.close()
            for i in (1, 2, 3):
                db = motion_sql.connect(extension, c.write_copy(i, os.path.join(tmp, "copies")))
                ok = db.execute("PRAGMA integrity_check").fetchone()[0]
                for t in tables:
                    rows = db.execute(f'SELECT name, clip FROM "{t}"').fetchall()
                    names = [r[0] for r in rows]
                    duplicated += len(names) - len(set(names))
                    lost += len(set(want) - set(names))
                    differ += sum(1 for n, clip in rows if want.get(n) != clip)
                print(f"  node {i}: integrity_check {ok}")
                db.close()
            done = [g for g in gaps if g is not None]
            print(f"leader loss over {len(gaps)} cycles ({len(tables)} imports of {len(want)} clips): writes resumed "
                  f"after median {statistics.median(done):.2f} s, max {max(done):.2f} s, never {len(gaps) - len(done)}; "
                  f"over 3 nodes' copies: {lost} lost, {duplicated} duplicated, {differ} differing streams")
        finally:
            c.stop_all()
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
