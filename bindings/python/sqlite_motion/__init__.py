"""sqlite-motion's SQLite extension for Python (docs/install.md).

    import sqlite3, sqlite_motion
    conn = sqlite3.connect("clips.db")
    sqlite_motion.load(conn)
    conn.execute("SELECT motion_version()").fetchone()

load() takes a connection of the standard sqlite3 module or of APSW (Debian's
python3-apsw). A Python whose sqlite3 was built without extension loading (pyenv's
and conda's often are: no Connection.enable_load_extension) cannot load it: use
APSW, or Debian's /usr/bin/python3.
"""
import os

__all__ = ["loadable_path", "load", "__version__"]

_HERE = os.path.dirname(os.path.abspath(__file__))


from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sqlite_motion")
except PackageNotFoundError:  # imported from the source tree, not installed
    __version__ = "unknown"


def loadable_path():
    """The path of the extension this package carries (motion.so; entry point sqlite3_motion_init)."""
    path = os.path.join(_HERE, "motion.so")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"sqlite_motion: the extension is missing from the package: {path} "
                                "(reinstall it: pip install bindings/python after building the extension)")
    return path


def load(conn):
    """Loads the extension into conn (sqlite3.Connection or apsw.Connection).

    Extension loading is enabled for the load and disabled again afterwards.
    Raises TypeError for anything else, and RuntimeError, saying what to use
    instead, on a Python whose sqlite3 module cannot load extensions.
    """
    # sqlite3 and APSW 3.42 and later: enable_load_extension; APSW before (Debian 12's
    # 3.40): enableloadextension and loadextension.
    enable = getattr(conn, "enable_load_extension", None) or getattr(conn, "enableloadextension", None)
    load_extension = getattr(conn, "load_extension", None) or getattr(conn, "loadextension", None)
    if _is_sqlite3_connection(conn) and (enable is None or load_extension is None):
        raise RuntimeError(
            "sqlite_motion.load: this Python's sqlite3 module was built without extension loading "
            "(no Connection.enable_load_extension; pyenv and conda Pythons often are): use APSW "
            "(apt-get install python3-apsw; sqlite_motion.load(apsw.Connection(path))) or /usr/bin/python3")
    if enable is None or load_extension is None:
        raise TypeError(f"sqlite_motion.load: want a sqlite3.Connection or apsw.Connection, not "
                        f"{type(conn).__module__}.{type(conn).__qualname__}")
    path = loadable_path()
    enable(True)
    try:
        load_extension(path)
    finally:
        enable(False)


def _is_sqlite3_connection(conn):
    try:
        import sqlite3
    except ImportError:  # a Python without the sqlite3 module at all
        return False
    return isinstance(conn, sqlite3.Connection)
