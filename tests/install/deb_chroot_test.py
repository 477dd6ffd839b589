#!/usr/bin/env python3
"""The .deb in a clean Debian 12 (docs/install.md, "Debian package"); needs root (or sudo),
debootstrap and Debian's mirror.

usage: deb_chroot_test.py BUILD_DIR [--root-only]

Makes the package (cpack -G DEB), then in a copy of a minimal Debian 12 root (debootstrap
--variant=minbase bookworm, cached as BUILD_DIR/debian12-root: only the first run
downloads it) runs apt-get install ./sqlite-motion_*.deb sqlite3, `motion demo` and a SQL
query through the sqlite3 shell with the installed extension. --root-only makes the cached
root and stops. Prints how long each step took. The copy is removed afterwards.
"""
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "support"))
sys.path.insert(0, HERE)
from checks import Checks  # noqa: E402
from deb_package import make_deb  # noqa: E402
from install_support import SQL_CHECK_ANSWER, sql_check_query, tiny_bvh  # noqa: E402

BUILD = os.path.abspath(sys.argv[1])
ROOT = os.path.join(BUILD, "debian12-root")
MIRROR = os.environ.get("MOTION_DEBIAN_MIRROR", "http://deb.debian.org/debian")
SUDO = [] if os.geteuid() == 0 else ["sudo", "-n"]

checks = Checks()
check = checks.check


def timed(what, args, **kw):
    start = time.monotonic()
    p = subprocess.run(SUDO + args, capture_output=True, text=True, timeout=3600, **kw)
    print(f"{what}: {time.monotonic() - start:.1f} s (exit {p.returncode})", flush=True)
    check(p.returncode == 0, f"{what}: {' '.join(args)}: exit {p.returncode}\n{p.stdout[-4000:]}{p.stderr[-4000:]}")
    return p


def cached_root():
    """BUILD/debian12-root, made by debootstrap unless a previous run finished it."""
    done = os.path.join(ROOT, ".sqlite-motion-root")
    if os.path.exists(done):
        print(f"cached root: {ROOT}")
        return True
    if not shutil.which("debootstrap"):
        check(False, "debootstrap not found (apt-get install debootstrap; bash scripts/setup installs it)")
        return False
    tmp = ROOT + ".partial"
    subprocess.run(SUDO + ["rm", "-rf", tmp], check=True)
    p = timed("debootstrap bookworm (minbase)", ["debootstrap", "--variant=minbase", "bookworm", tmp, MIRROR])
    if p.returncode != 0:
        return False
    subprocess.run(SUDO + ["rm", "-rf", ROOT], check=True)
    os.rename(tmp, ROOT)
    subprocess.run(SUDO + ["touch", done], check=True)
    return True


def main():
    if not cached_root() or "--root-only" in sys.argv:
        return checks.summary()
    start = time.monotonic()
    deb, out = make_deb(BUILD, os.path.join(BUILD, "deb-chroot-test"))
    print(f"cpack -G DEB: {time.monotonic() - start:.1f} s")
    check(deb is not None, f"cpack -G DEB failed:\n{out[-4000:]}")
    if deb is None:
        return checks.summary()
    work = os.path.join(BUILD, "deb-chroot-test", "root")
    subprocess.run(SUDO + ["rm", "-rf", work], check=True)
    timed("copy of the cached root", ["cp", "-a", "--reflink=auto", ROOT, work])
    try:
        shutil.copy(deb, os.path.join(work, "tmp"))
        shutil.copy("/etc/resolv.conf", os.path.join(work, "etc", "resolv.conf"))
        with open(os.path.join(work, "tmp", "tiny.bvh"), "w") as f:
            f.write(tiny_bvh(12))
        chroot = ["chroot", work, "/usr/bin/env", "-i", "PATH=/usr/sbin:/usr/bin:/sbin:/bin", "HOME=/root",
                  "LANG=C.UTF-8", "DEBIAN_FRONTEND=noninteractive"]
        timed("apt-get update", chroot + ["apt-get", "update", "-qq"])
        name = os.path.basename(deb)
        p = timed(f"apt-get install ./{name} sqlite3",
                  chroot + ["sh", "-c", f"cd /tmp && apt-get install -y -qq --no-install-recommends ./{name} sqlite3"])
        if p.returncode != 0:
            return checks.summary()
        p = timed("motion demo", chroot + ["motion", "demo", "/tmp/demo"])
        check("round trip" in p.stdout, f"motion demo printed no table:\n{p.stdout[-2000:]}")
        query = sql_check_query("readfile('/tmp/tiny.bvh')")
        p = timed("sqlite3 query", chroot + ["sqlite3", "-batch", ":memory:", ".load /usr/lib/motion", query])
        want = "|".join(str(v) for v in SQL_CHECK_ANSWER)
        check(p.stdout.strip() == want, f"sqlite3: {p.stdout.strip()!r}, want {want!r}\n{p.stderr}")
    finally:
        subprocess.run(SUDO + ["rm", "-rf", work])
    return checks.summary()


sys.exit(main())
