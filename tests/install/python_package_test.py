#!/usr/bin/env python3
"""The Python package sqlite_motion (bindings/python, docs/install.md), with /usr/bin/python3.

usage: python_package_test.py BUILD_DIR EXTENSION

Copies bindings/python to a scratch directory, pip-installs it there (offline: only
Debian's setuptools, pip and wheel) into a venv made with --system-site-packages (so that
Debian's python3-apsw is seen), and in that venv: loadable_path() is the installed
motion.so, load(conn) works for sqlite3 and APSW and a query answers, and what cannot
load it (not a connection; a sqlite3 without extension loading) gets a clear error.
Without APSW (python3-apsw, scripts/setup installs it) that part skips (exit 77), or
fails under CI.
"""
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from install_support import (  # noqa: E402
    SOURCE, in_ci, checked_runner, SQL_CHECK_ANSWER, fresh_dir, project_version, sql_check_query, tiny_bvh)

BUILD, EXTENSION = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
WORK = fresh_dir(os.path.join(BUILD, "python-package-test"))

checks, check, run = checked_runner()


src = os.path.join(WORK, "src")
shutil.copytree(os.path.join(SOURCE, "bindings", "python"), src,
                ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
venv = os.path.join(WORK, "venv")
run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", venv])
py = os.path.join(venv, "bin", "python")
env = dict(os.environ, SQLITE_MOTION_LOADABLE=EXTENSION, PIP_NO_INDEX="1", PIP_DISABLE_PIP_VERSION_CHECK="1")
run([py, "-m", "pip", "install", "--no-index", "."], cwd=src, env=env)

# In the venv, from elsewhere than the source (the installed package, not the copy).
probe = f"""
import json, sqlite3, sys
import sqlite_motion
result = {{"path": sqlite_motion.loadable_path(), "version": sqlite_motion.__version__}}
bvh = {tiny_bvh(12)!r}
query = {sql_check_query("?")!r}
conn = sqlite3.connect(":memory:")
sqlite_motion.load(conn)
result["sqlite3"] = list(conn.execute(query, (bvh,)).fetchone())
try:
    conn.execute("SELECT load_extension('x')")
    result["disabled_after"] = False
except sqlite3.OperationalError as e:
    result["disabled_after"] = "not authorized" in str(e)
try:
    sqlite_motion.load(object())
except TypeError as e:
    result["not_a_connection"] = str(e)
class NoLoading(sqlite3.Connection):  # a sqlite3 built without extension loading
    def __getattribute__(self, name):
        if name in ("enable_load_extension", "load_extension"):
            raise AttributeError(name)
        return super().__getattribute__(name)
try:
    sqlite_motion.load(NoLoading(":memory:"))
except RuntimeError as e:
    result["no_loading"] = str(e)
try:
    import apsw
except ImportError:
    result["apsw"] = None
else:
    a = apsw.Connection(":memory:")
    sqlite_motion.load(a)
    result["apsw"] = list(a.execute(query, (bvh,)).fetchone())
print(json.dumps(result))
"""
p = run([py, "-c", probe], cwd=WORK)
if p.returncode == 0:
    import json
    r = json.loads(p.stdout)
    check(r["path"].startswith(venv) and r["path"].endswith("/sqlite_motion/motion.so"),
          f"loadable_path() {r['path']} is not in the venv")
    check(r["version"] == project_version(BUILD), f"sqlite_motion {r['version']} is not the project's version")
    check(tuple(r["sqlite3"]) == SQL_CHECK_ANSWER, f"sqlite3: {r['sqlite3']}, want {SQL_CHECK_ANSWER}")
    check(r["disabled_after"], "extension loading still enabled after load()")
    check("sqlite3.Connection or apsw.Connection" in r.get("not_a_connection", ""), f"load(object()): {r}")
    check("APSW" in r.get("no_loading", "") and "/usr/bin/python3" in r.get("no_loading", ""),
          f"load() on a sqlite3 without extension loading: {r.get('no_loading')}")
    if r["apsw"] is None:
        print("skip: APSW is not installed (apt-get install python3-apsw; bash scripts/setup installs it)")
        code = checks.summary()
        sys.exit(code or (1 if in_ci() else 77))
    check(tuple(r["apsw"]) == SQL_CHECK_ANSWER, f"apsw: {r['apsw']}, want {SQL_CHECK_ANSWER}")
sys.exit(checks.summary())
