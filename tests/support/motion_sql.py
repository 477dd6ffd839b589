"""A connection of Python's sqlite3 (/usr/bin/python3's, which can load extensions) with the
motion extension loaded.

    connect(extension, path=":memory:") -> sqlite3.Connection
"""
import sqlite3


def connect(extension, path=":memory:"):
    db = sqlite3.connect(path)
    db.enable_load_extension(True)
    db.load_extension(extension)
    db.enable_load_extension(False)
    return db
