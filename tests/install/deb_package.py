"""Making the .deb for the package tests (tests/install/deb_*_test.py)."""
import glob
import os
import subprocess

from install_support import fresh_dir


def make_deb(build_dir, out_dir):
    """cpack -G DEB for build_dir into a fresh out_dir; (the .deb's path or None, cpack's output)."""
    fresh_dir(out_dir)
    p = subprocess.run(["cpack", "-G", "DEB", "--config", os.path.join(build_dir, "CPackConfig.cmake"), "-B", out_dir],
                       capture_output=True, text=True, timeout=900)
    debs = glob.glob(os.path.join(out_dir, "sqlite-motion_*.deb"))
    return (debs[0] if p.returncode == 0 and len(debs) == 1 else None), p.stdout + p.stderr


def deb_field(deb, field):
    return subprocess.run(["dpkg-deb", "-f", deb, field], capture_output=True, text=True, check=True).stdout.strip()
