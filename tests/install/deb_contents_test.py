#!/usr/bin/env python3
"""The .deb's contents and dependencies, without installing it (docs/install.md).

usage: deb_contents_test.py BUILD_DIR

cpack -G DEB, then with dpkg-deb: the package is sqlite-motion at the project's version;
it holds the command line, the extension, the codec library (shared and static), the
headers, the CMake and pkg-config files and the docs under /usr; its Depends names, for
every library an ELF file in it needs (readelf NEEDED) and it does not carry itself, the
package that provides that library here (dpkg -S), and xz-utils, which motion demo
runs; and it has the shlibs file and
the ldconfig calls (postinst, postrm) of a shared library package. The install in a Debian 12 root is
tests/install/deb_chroot_test.py (scripts/test stage deb).
"""
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "support"))
sys.path.insert(0, HERE)
from checks import Checks  # noqa: E402
from deb_package import deb_field, make_deb  # noqa: E402
from install_support import project_version  # noqa: E402

BUILD = os.path.abspath(sys.argv[1])
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
checks = Checks()
check = checks.check


def out(args):
    return subprocess.run(args, capture_output=True, text=True, check=True).stdout


deb, log = make_deb(BUILD, os.path.join(BUILD, "deb-contents-test"))
if deb is None:
    print(log[-4000:])
    check(False, "cpack -G DEB made no sqlite-motion_*.deb")
    sys.exit(checks.summary())
version = project_version(BUILD)
check(deb_field(deb, "Package") == "sqlite-motion", f"Package: {deb_field(deb, 'Package')}")
check(deb_field(deb, "Version") == version, f"Version: {deb_field(deb, 'Version')}, want {version}")
arch = out(["dpkg", "--print-architecture"]).strip()
check(deb_field(deb, "Architecture") == arch, f"Architecture: {deb_field(deb, 'Architecture')}")
check(os.path.basename(deb) == f"sqlite-motion_{version}_{arch}.deb", f"file name {os.path.basename(deb)}")

# "-rw-r--r-- root/root 123 2026-01-01 00:00 ./usr/lib/x.so.1 -> x.so.1.0": the path.
files = {line.split(" -> ")[0].split()[-1].lstrip(".") for line in out(["dpkg-deb", "-c", deb]).splitlines()}
soname = f"libmotion_codec.so.{'.'.join(version.split('.')[:2])}"
want = ["/usr/bin/motion", "/usr/lib/motion.so", f"/usr/lib/{soname}", f"/usr/lib/libmotion_codec.so.{version}",
        "/usr/lib/libmotion_codec.so", "/usr/lib/libmotion_codec.a", "/usr/include/motion/codec.h",
        "/usr/include/motion/export.h", "/usr/lib/pkgconfig/motion.pc", "/usr/lib/cmake/motion/motionConfig.cmake",
        "/usr/lib/cmake/motion/motionTargets.cmake", "/usr/share/doc/sqlite-motion/README.md",
        "/usr/share/doc/sqlite-motion/install.md"]
if os.path.exists(os.path.join(SOURCE, "docs", "man", "motion.1")):
    want.append("/usr/share/man/man1/motion.1")
for path in want:
    check(path in files, f"the .deb has no {path}")
check(all(f.startswith("/usr/") or f in ("/", "/usr") for f in files if f not in ("", "/")),
      f"files outside /usr: {[f for f in files if not f.startswith('/usr')][:5]}")

# Depends against what the ELF files need.
depends = {re.split(r"[ (]", d.strip())[0] for d in deb_field(deb, "Depends").split(",") if d.strip()}
with tempfile.TemporaryDirectory() as tree:
    subprocess.run(["dpkg-deb", "-x", deb, tree], check=True)
    needed = set()
    carried = set()
    for dirpath, _, names in os.walk(tree):
        for n in names:
            path = os.path.join(dirpath, n)
            if os.path.islink(path) or open(path, "rb").read(4) != b"\x7fELF":
                continue
            dyn = subprocess.run(["readelf", "-d", path], capture_output=True, text=True).stdout
            needed |= set(re.findall(r"\(NEEDED\)\s+Shared library: \[(.+?)\]", dyn))
            carried |= set(re.findall(r"\(SONAME\)\s+Library soname: \[(.+?)\]", dyn))
    for lib in sorted(needed - carried):
        owner = subprocess.run(["dpkg", "-S", f"*/{lib}"], capture_output=True, text=True).stdout
        owners = {line.split(":")[0] for line in owner.splitlines()}
        check(owners & depends, f"{lib} (from {sorted(owners)}) is needed but Depends is {sorted(depends)}")
    check({"libsqlite3.so.0", "libzstd.so.1", "libstdc++.so.6", "libc.so.6"} <= needed,
          f"NEEDED: {sorted(needed)}")
# What no ELF file says: motion demo runs xz (found missing in the Debian 12 root).
check("xz-utils" in depends, f"Depends {sorted(depends)} has no xz-utils (motion demo runs xz)")

# A shared library package: a shlibs file, and ldconfig after install and removal.
with tempfile.TemporaryDirectory() as ctl:
    subprocess.run(["dpkg-deb", "-e", deb, ctl], check=True)

    def control_file(name):
        path = os.path.join(ctl, name)
        return open(path).read() if os.path.exists(path) else ""

    shlibs = control_file("shlibs")
    check(f"libmotion_codec {'.'.join(version.split('.')[:2])} sqlite-motion" in shlibs, f"shlibs: {shlibs!r}")
    for script in ("postinst", "postrm"):
        check("ldconfig" in control_file(script), f"{script} does not run ldconfig: {control_file(script)!r}")
print(f"{os.path.basename(deb)}: {os.path.getsize(deb)} bytes; Depends: {deb_field(deb, 'Depends')}")
sys.exit(checks.summary())
