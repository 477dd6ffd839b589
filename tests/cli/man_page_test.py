#!/usr/bin/env python3
"""docs/man/motion.1 is what scripts/man-page.py builds from the --help texts,
so the man page cannot drift from the command line; and it names every option
of every command.

usage: man_page_test.py MOTION
"""
import os
import re
import subprocess
import sys

MOTION = sys.argv[1]
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tests", "support"))
from checks import Checks  # noqa: E402

checks = Checks()
page_path = os.path.join(ROOT, "docs", "man", "motion.1")
built = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "man-page.py"), MOTION],
                       capture_output=True, text=True, check=True).stdout
page = open(page_path).read() if os.path.exists(page_path) else ""
checks.check(page == built, "docs/man/motion.1 differs from the --help texts; regenerate it with "
             "python3 scripts/man-page.py build/bin/motion > docs/man/motion.1")
top = subprocess.run([MOTION, "--help"], capture_output=True, text=True).stdout
for line in top.split("commands:\n", 1)[1].split("\n\n", 1)[0].splitlines():
    name = line.split()[0]
    checks.check(f".SS {name}\n" in page, f"motion.1: no section for {name}")
    usage = subprocess.run([MOTION, name, "--help"], capture_output=True, text=True).stdout.splitlines()[0]
    for opt in set(re.findall(r"--[a-z][a-z-]*", usage)):
        checks.check(opt.replace("-", "\\-") in page, f"motion.1: {name} {opt} missing")
sys.exit(checks.summary())
