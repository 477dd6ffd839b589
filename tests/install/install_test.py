#!/usr/bin/env python3
"""cmake --install into a scratch prefix, then use what it installed (docs/install.md).

usage: install_test.py BUILD_DIR

Checks the installed files; that libmotion_codec.so exports the public API (motion/*.h)
and no internal symbol, and motion.so only sqlite3_motion_init (nm -D); builds
tests/install/consumer against the prefix with find_package(motion) (shared and static)
and with pkg-config motion, and runs the programs; and runs the installed motion, whose
import and ls load the installed extension (<prefix>/lib/motion.so).
"""
import glob
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from install_support import (  # noqa: E402
    SOURCE, checked_runner, fresh_dir, install_tree, project_version, tiny_bvh)

BUILD = os.path.abspath(sys.argv[1])
WORK = fresh_dir(os.path.join(BUILD, "install-test"))
PREFIX = os.path.join(WORK, "prefix")
VERSION = project_version(BUILD)
# Namespaces of codec/src only: none of their symbols may leave the library.
INTERNAL = re.compile(r"motion::(codecs|entropy|stream|quant|wavelet|predict|core|bvh_internal|tracks|"
                      r"channels|progressive|interpolate|synth_internal)::")

checks, check, run = checked_runner()


def dynamic_symbols(lib):
    """(kind, demangled name) of the symbols lib defines and exports."""
    out = run(["nm", "-D", "--defined-only", "-C", lib]).stdout
    rows = (line.split(None, 2) for line in out.splitlines())
    return [(parts[1], parts[2].replace("[abi:cxx11]", "")) for parts in rows if len(parts) == 3]


p = install_tree(BUILD, PREFIX)
check(p.returncode == 0, f"cmake --install: exit {p.returncode}: {p.stderr}")
libdir = next((d for d in ("lib", "lib64", "lib/x86_64-linux-gnu") if glob.glob(f"{PREFIX}/{d}/libmotion_codec.so*")),
              "lib")
for rel in ["bin/motion", "lib/motion.so", f"{libdir}/libmotion_codec.a", f"{libdir}/libmotion_codec.so",
            f"{libdir}/pkgconfig/motion.pc", f"{libdir}/cmake/motion/motionConfig.cmake",
            f"{libdir}/cmake/motion/motionConfigVersion.cmake", f"{libdir}/cmake/motion/motionTargets.cmake",
            "include/motion/codec.h", "include/motion/export.h", "share/doc/sqlite-motion/README.md",
            "share/doc/sqlite-motion/install.md", "share/doc/sqlite-motion/cli.md", "share/motion/plot_rd.py"]:
    check(os.path.exists(os.path.join(PREFIX, rel)), f"not installed: {rel}")
headers = sorted(os.path.basename(h) for h in glob.glob(f"{SOURCE}/codec/include/motion/*.h"))
check(sorted(os.listdir(f"{PREFIX}/include/motion")) == headers, f"include/motion is not codec/include/motion")
if os.path.exists(f"{SOURCE}/docs/man/motion.1"):
    check(os.path.exists(f"{PREFIX}/share/man/man1/motion.1"), "docs/man/motion.1 not installed")
sonames = glob.glob(f"{PREFIX}/{libdir}/libmotion_codec.so.*")
check(os.path.islink(f"{PREFIX}/{libdir}/libmotion_codec.so") and sonames, f"libmotion_codec.so: {sonames}")

# What the shared library exports: the public API, and nothing of the internals.
real = os.path.realpath(f"{PREFIX}/{libdir}/libmotion_codec.so")
syms = dynamic_symbols(real)
names = {name for _, name in syms}
public_text = "\n".join(open(h).read() for h in glob.glob(f"{SOURCE}/codec/include/motion/*.h"))
public_words = set(re.findall(r"\w+", public_text))
for want in ["motion::parse_bvh(", "motion::format_bvh(", "motion::encode_clip(", "motion::decode_stream(",
             "motion::compare_clips(", "motion::version_string()", "motion::Skeleton::finalize()",
             "motion::synth_clip(", "motion::error_code_name(", "motion::preview_stream("]:
    check(any(n.startswith(want) for n in names), f"libmotion_codec.so does not export {want}...")
leaks = [n for n in names if INTERNAL.search(n)]
check(not leaks, f"libmotion_codec.so exports {len(leaks)} internal symbols, e.g. {leaks[:5]}")
# Every strong motion:: symbol is one a public header names (its first name after motion::).
strong = [n for kind, n in syms if kind in "TDBR" and n.startswith("motion::")]
unknown = [n for n in strong if re.match(r"motion::(\w+)", n).group(1) not in public_words]
check(strong and not unknown, f"libmotion_codec.so exports {len(unknown)} motion:: symbols no public header "
      f"declares, e.g. {unknown[:5]}")
ext = [n for kind, n in dynamic_symbols(f"{PREFIX}/lib/motion.so")]
check(ext == ["sqlite3_motion_init"], f"motion.so exports {ext[:8]} (want only sqlite3_motion_init)")

# A program built against the prefix: find_package(motion), shared and static.
consumer = os.path.join(SOURCE, "tests", "install", "consumer")
cbuild = os.path.join(WORK, "consumer-cmake")
run(["cmake", "-S", consumer, "-B", cbuild, "-G", "Ninja", f"-DCMAKE_PREFIX_PATH={PREFIX}",
     "-DCMAKE_BUILD_TYPE=Release"])
run(["cmake", "--build", cbuild])
for exe in ["consumer_shared", "consumer_static"]:
    path = os.path.join(cbuild, exe)
    if os.path.exists(path):
        out = run([path, VERSION]).stdout
        check("max error" in out, f"{exe}: {out}")
        deps = run(["ldd", path]).stdout
        linked = real.rsplit("/", 1)[1].split(".so")[0] + ".so"
        want_shared = exe == "consumer_shared"
        check((f"{PREFIX}/{libdir}/" in deps) == want_shared,
              f"{exe}: libmotion_codec.so from the prefix {'not ' if want_shared else ''}linked ({linked}):\n{deps}")

# The same program with pkg-config motion (shared: the -l finds the .so).
env = dict(os.environ, PKG_CONFIG_PATH=f"{PREFIX}/{libdir}/pkgconfig")
flags = run(["pkg-config", "--cflags", "--libs", "motion"], env=env).stdout.split()
# The .pc file's paths are relative to it (${pcfiledir}): the prefix can move.
check(f"-I{PREFIX}/include" in [f[:2] + os.path.normpath(f[2:]) for f in flags], f"pkg-config --cflags: {flags}")
check(run(["pkg-config", "--modversion", "motion"], env=env).stdout.strip() == VERSION, "pkg-config --modversion")
pc_exe = os.path.join(WORK, "consumer_pkgconfig")
run(["c++", "-O1", os.path.join(consumer, "consumer.cc"), "-o", pc_exe, *flags, f"-Wl,-rpath,{PREFIX}/{libdir}"])
if os.path.exists(pc_exe):
    out = run([pc_exe, VERSION]).stdout
    check("max error" in out, f"consumer_pkgconfig: {out}")
    check(f"{PREFIX}/{libdir}/libmotion_codec.so" in run(["ldd", pc_exe]).stdout,
          "consumer_pkgconfig does not load the prefix's libmotion_codec.so")

# The installed command line loads the installed extension for import and ls.
motion = os.path.join(PREFIX, "bin", "motion")
check(run([motion, "--version"]).stdout.strip().endswith(VERSION), "motion --version")
bvh = os.path.join(WORK, "tiny.bvh")
with open(bvh, "w") as f:
    f.write(tiny_bvh(12))
db = os.path.join(WORK, "lib.db")
env = {k: v for k, v in os.environ.items() if k != "MOTION_EXTENSION"}
run([motion, "import", db, bvh], env=env)
rows = run([motion, "ls", db], env=env).stdout.splitlines()
check(len(rows) == 2 and rows[1].startswith("tiny,12,"), f"motion ls after import: {rows}")

sys.exit(checks.summary())
