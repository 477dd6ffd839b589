"""pip install . : the sqlite_motion package, carrying the built extension (docs/install.md).

Only Debian's build tools (python3-setuptools, python3-pip, python3-wheel): no
pyproject.toml, so pip builds with the setuptools it finds instead of fetching one.
The extension is $SQLITE_MOTION_LOADABLE, else ../../build/lib/motion.so (the release
preset's); build it first: cmake --preset release && cmake --build build.
"""
import os
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))
# The project's version (CMakeLists.txt's project()); tests/install/python_package_test.py checks it.
VERSION = "0.1.0"


def loadable():
    path = os.environ.get("SQLITE_MOTION_LOADABLE") or os.path.join(HERE, "..", "..", "build", "lib", "motion.so")
    if not os.path.isfile(path):
        raise SystemExit(f"sqlite_motion: no extension at {os.path.abspath(path)}: build it first "
                         "(cmake --preset release && cmake --build build) or set SQLITE_MOTION_LOADABLE")
    return path


class BuildWithExtension(build_py):
    """build_py, and the extension copied into the package as sqlite_motion/motion.so."""

    def run(self):
        super().run()
        target = os.path.join(self.build_lib, "sqlite_motion")
        os.makedirs(target, exist_ok=True)
        shutil.copyfile(loadable(), os.path.join(target, "motion.so"))


class BinaryDistribution(Distribution):
    """The wheel holds a compiled library: tag it for this platform, not py3-none-any."""

    def has_ext_modules(self):
        return True


setup(
    name="sqlite_motion",
    version=VERSION,
    description="sqlite-motion's SQLite extension (motion capture clips in SQLite) for sqlite3 and APSW",
    packages=["sqlite_motion"],
    python_requires=">=3.8",
    cmdclass={"build_py": BuildWithExtension},
    distclass=BinaryDistribution,
    zip_safe=False,
)
