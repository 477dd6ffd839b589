"""What the install and package tests share (tests/install/).

    sys.path.insert(0, <tests/install>); from install_support import ...
"""
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))  # the checkout
sys.path.insert(0, os.path.join(HERE, "..", "support"))
from checks import Checks, in_ci  # noqa: E402,F401 (in_ci: for the tests)


def checked_runner():
    """(checks, check, run): run(args, **kw) runs a program (10 min at most), counts a
    non-zero exit as a failure with the tail of its output, and returns the process."""
    checks = Checks()

    def run(args, **kw):
        p = subprocess.run(args, capture_output=True, text=True, timeout=600, **kw)
        checks.check(p.returncode == 0, f"{' '.join(args)}: exit {p.returncode}\n{p.stdout[-3000:]}{p.stderr[-3000:]}")
        return p

    return checks, checks.check, run


def tiny_bvh(frames=12):
    """A two-joint clip the tests write themselves: the hip moves along x, the leg swings."""
    rows = [f"{f * 0.5} 90 0 0 0 0 {(f % 6) * 10 - 30} 0 0" for f in range(frames)]
    return "\n".join([
        "HIERARCHY", "ROOT Hips", "{", "  OFFSET 0 0 0",
        "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",
        "  JOINT Leg", "  {", "    OFFSET 0 -40 0", "    CHANNELS 3 Zrotation Xrotation Yrotation",
        "    End Site", "    {", "      OFFSET 0 -40 0", "    }", "  }", "}",
        "MOTION", f"Frames: {frames}", "Frame Time: 0.1", *rows, ""])


def fresh_dir(path):
    """An empty directory at path (what a previous run left there is removed)."""
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def project_version(build_dir):
    """CMAKE_PROJECT_VERSION from build_dir's CMakeCache.txt."""
    with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
        for line in f:
            if line.startswith("CMAKE_PROJECT_VERSION:"):
                return line.split("=", 1)[1].strip()
    raise SystemExit(f"{build_dir}/CMakeCache.txt: no CMAKE_PROJECT_VERSION")


def install_tree(build_dir, prefix):
    """cmake --install build_dir --prefix prefix (into a fresh prefix); the completed process."""
    fresh_dir(prefix)
    return subprocess.run(["cmake", "--install", build_dir, "--prefix", prefix], capture_output=True, text=True)


# The query every package test runs on tiny_bvh(12), with bvh_expr giving the BVH text
# ("?" for a bound parameter, readfile('tiny.bvh') in the sqlite3 shell), and its answer:
# frames, codec and joints (the End Site included).
def sql_check_query(bvh_expr):
    return ("SELECT json_extract(motion_info(m), '$.frames'), json_extract(motion_info(m), '$.codec'), "
            "(SELECT count(*) FROM motion_joints(m)) "
            f"FROM (SELECT motion_encode({bvh_expr}, '{{\"codec\":\"spblf\",\"lossless\":true}}') AS m)")


SQL_CHECK_ANSWER = (12, "spblf", 3)
