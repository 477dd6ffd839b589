#!/usr/bin/env python3
"""The npm package sqlite-motion (bindings/node, docs/install.md).

usage: node_package_test.py BUILD_DIR EXTENSION

npm packs a copy of bindings/node (its prepack step copies EXTENSION in as lib/motion.so),
installs the tarball offline into a scratch project, gives that project the better-sqlite3
12 that scripts/setup built for examples/node, and there: getLoadablePath() is the
installed lib/motion.so, load(db) works and a query answers, load() of something else is a
TypeError. Without node, npm or that better-sqlite3 it skips (exit 77), or fails under CI.
"""
import json
import os
import shutil
import subprocess
import sys
import tarfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from install_support import (  # noqa: E402
    SOURCE, in_ci, checked_runner, SQL_CHECK_ANSWER, fresh_dir, project_version, sql_check_query, tiny_bvh)

BUILD, EXTENSION = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
BETTER_SQLITE3 = os.path.join(SOURCE, "examples", "node", "node_modules", "better-sqlite3")

missing = [t for t in ("node", "npm") if not shutil.which(t)]
if missing or not os.path.exists(os.path.join(BETTER_SQLITE3, "build", "Release", "better_sqlite3.node")):
    why = f"not found: {' '.join(missing)}" if missing else f"better-sqlite3 is not built in {BETTER_SQLITE3}"
    print(f"skip: {why} (bash scripts/setup installs node and npm and runs npm install in examples/node)")
    sys.exit(1 if in_ci() else 77)

WORK = fresh_dir(os.path.join(BUILD, "node-package-test"))
checks, check, run = checked_runner()


src = os.path.join(WORK, "src")
shutil.copytree(os.path.join(SOURCE, "bindings", "node"), src, ignore=shutil.ignore_patterns("lib", "node_modules"))
manifest = json.load(open(os.path.join(src, "package.json")))
check(manifest["version"] == project_version(BUILD), f"package.json version {manifest['version']} is not the project's")
env = dict(os.environ, SQLITE_MOTION_LOADABLE=EXTENSION, npm_config_audit="false", npm_config_fund="false",
           npm_config_update_notifier="false")
tarball = os.path.join(WORK, f"sqlite-motion-{manifest['version']}.tgz")
run(["npm", "pack", "--pack-destination", WORK, "--loglevel=error"], cwd=src, env=env)
check(os.path.exists(tarball), f"npm pack made no {tarball}: {os.listdir(WORK)}")
if os.path.exists(tarball):
    with tarfile.open(tarball) as t:
        members = sorted(t.getnames())
    check({"package/index.js", "package/index.d.ts", "package/lib/motion.so", "package/package.json"} <= set(members),
          f"the tarball holds {members}")

proj = fresh_dir(os.path.join(WORK, "project"))
with open(os.path.join(proj, "package.json"), "w") as f:
    json.dump({"name": "scratch", "version": "1.0.0", "private": True}, f)
run(["npm", "install", "--offline", "--loglevel=error", tarball], cwd=proj, env=env)
os.symlink(BETTER_SQLITE3, os.path.join(proj, "node_modules", "better-sqlite3"))

probe = f"""
const motion = require('sqlite-motion');
const Database = require('better-sqlite3');
const db = new Database(':memory:');
motion.load(db);
const result = {{ path: motion.getLoadablePath(),
                  row: db.prepare({json.dumps(sql_check_query("?"))}).raw().get({json.dumps(tiny_bvh(12))}) }};
try {{ motion.load({{}}); }} catch (e) {{ result.notADatabase = `${{e.name}}: ${{e.message}}`; }}
console.log(JSON.stringify(result));
"""
p = run(["node", "-e", probe], cwd=proj)
if p.returncode == 0:
    r = json.loads(p.stdout)
    check(r["path"] == os.path.join(proj, "node_modules", "sqlite-motion", "lib", "motion.so"),
          f"getLoadablePath() is {r['path']}")
    check(tuple(r["row"]) == SQL_CHECK_ANSWER, f"query: {r['row']}, want {SQL_CHECK_ANSWER}")
    check(r.get("notADatabase", "").startswith("TypeError: sqlite-motion: load(db)"), f"load({{}}): {r}")
sys.exit(checks.summary())
