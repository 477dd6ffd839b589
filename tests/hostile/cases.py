"""The entry points of the hostile-input suite, as cases over the inputs (inputs.py).

    encode_case(env, bvh, name, flags)   one `motion encode` (phase 1), writing the stream `name`
    phase2(env, inputs) -> [Case]        every entry point over every BVH and stream input
    phase3(env, libraries) -> [Case]     the library reads and exports of the databases phase 2
                                         wrote (Inputs of kind "library": path the database,
                                         size the clip's stream bytes)
Case fields: entry (the entry point, as the table prints it), inp (the Input), kind ("cli" or
"sql"), argv, limit (SQLITE_LIMIT_LENGTH: "10MB", "default", or "" for the CLI), out_file (a
file whose size is the output; else the output is the CLI's stdout, or the number the SQL
prints: each statement is written to give its result's size in bytes), scratch (out_file is
removed once measured), db (a library database the case writes, for phase 3), label (the
input's name in the table: an encode's is the stream's).
The SQL runs in the sqlite3 shell (`-bail`, the extension loaded, inputs read by readfile()).
env: motion, extension, sqlite3 (the shell), tmp (the folder).
"""
import itertools
import os

LIMITS = {"10MB": 10 * 1000 * 1000, "default": None}
LEVEL = 3
_serial = itertools.count()  # output files are named uniquely


class Case:
    def __init__(self, entry, inp, kind, argv, limit="", out_file=None, db=None):
        self.entry, self.inp, self.kind, self.argv = entry, inp, kind, argv
        self.limit, self.out_file, self.db = limit, out_file, db
        self.scratch = False
        self.label = inp.name  # what the table calls the input


def _cli(env, entry, inp, args, ext=None):
    out = None
    if ext:
        safe = "".join(ch if ch.isalnum() else "_" for ch in entry)
        out = os.path.join(env.tmp, "out", "%d.%s.%s.%s" % (next(_serial), inp.name, safe, ext))
    c = Case(entry, inp, "cli", [env.motion] + [out if a == "OUT" else a for a in args], out_file=out)
    c.scratch = bool(out)
    return c


def encode_case(env, inp, name, flags):
    out = os.path.join(env.tmp, name + ".mot")
    c = Case("motion encode", inp, "cli", [env.motion, "encode", inp.path, out] + flags, out_file=out)
    c.stream = c.label = name
    return c


def shell(env, db, statements, limit=None, readonly=False):
    """The sqlite3 shell running `statements` on db with the extension loaded."""
    argv = [env.sqlite3, "-bail"] + (["-readonly"] if readonly else []) + [db, ".load " + env.extension]
    return argv + ([".limit length %d" % limit] if limit else []) + statements


def _sql(env, entry, inp, limit, statements, db=":memory:", readonly=False):
    return Case(entry, inp, "sql", shell(env, db, statements, LIMITS[limit], readonly), limit=limit)


def _text(s):
    return "'%s'" % s.replace("'", "''")


def _file(path):
    return "readfile(%s)" % _text(path)


def _size(expr):
    return "SELECT length(CAST(%s AS BLOB));" % expr


def _range(inp):
    a = inp.frames // 2
    return a, min(inp.frames - 1, a + 9)


def _stream_cli(env, s):
    a, b = (str(f) for f in _range(s))
    return [_cli(env, "motion info", s, ["info", s.path]),
            _cli(env, "motion decode", s, ["decode", s.path, "OUT"], "bvh"),
            _cli(env, "motion decode --from --to", s, ["decode", s.path, "OUT", "--from", a, "--to", b], "bvh"),
            _cli(env, "motion decode --level", s, ["decode", s.path, "OUT", "--level", str(LEVEL)], "bvh"),
            _cli(env, "motion trajectory", s, ["trajectory", s.path, s.joint]),
            _cli(env, "motion trajectory --from --to", s, ["trajectory", s.path, s.joint, "--from", a, "--to", b])]


def _stream_sql(env, s, limit):
    a, b = _range(s)
    m, j = _file(s.path), _text(s.joint)

    def rows(size, table):
        return "SELECT total(%s) FROM %s;" % (size, table)

    statements = {
        "motion_decode": _size("motion_decode(%s)" % m),
        "motion_decode range": _size("motion_decode(%s, %d, %d)" % (m, a, b)),
        "motion_preview": _size("motion_preview(%s, %d)" % (m, LEVEL)),
        "motion_info": _size("motion_info(%s)" % m),
        "motion_frames etc.": "WITH s(m) AS (SELECT %s) SELECT length(CAST(motion_frames(m) || motion_frame_time(m) "
                              "|| motion_duration(m) || motion_joint_count(m) || motion_codec(m) AS BLOB)) FROM s;" % m,
        "motion_channels": rows("16 + length(joint) + length(channel)", "motion_channels(%s)" % m),
        "motion_channels range": rows("16 + length(joint) + length(channel)",
                                      "motion_channels(%s, %d, %d)" % (m, a, b)),
        "motion_positions": rows("32 + length(joint)", "motion_positions(%s)" % m),
        "motion_positions level": rows("32 + length(joint)", "motion_positions(%s, NULL, NULL, %d)" % (m, LEVEL)),
        "motion_joints": rows("48 + length(name) + length(channels)", "motion_joints(%s)" % m),
        "motion_trajectory": rows("40", "motion_trajectory(%s, %s)" % (m, j)),
        "motion_trajectory range": rows("40", "motion_trajectory(%s, %s, %d, %d)" % (m, j, a, b)),
    }
    return [_sql(env, entry, s, limit, [sql]) for entry, sql in statements.items()]


def _insert(env, inp, limit):
    """library INSERT of the input's file: the database is kept for phase 3 (default limit)."""
    db = os.path.join(env.tmp, "lib", "%s.%s.db" % (inp.name, limit))
    c = _sql(env, "library INSERT " + inp.kind, inp, limit,
             ["CREATE VIRTUAL TABLE library USING motion_library(name);",
              "INSERT INTO library(name, motion) VALUES (%s, %s);" % (_text(inp.name), _file(inp.path)),
              "SELECT bytes FROM library;"], db=db)
    c.db = db if limit == "default" else None
    return c


def _bvh_cli(env, v):
    db = os.path.join(env.tmp, "lib", v.name + ".import.db")
    imp = _cli(env, "motion import", v, ["import", db, v.path, "--jobs", "1"])
    imp.out_file, imp.db = db, db
    return [_cli(env, "motion info", v, ["info", v.path]),
            _cli(env, "motion positions", v, ["positions", v.path]),
            _cli(env, "motion compare", v, ["compare", v.path, v.path]),
            _cli(env, "motion convert", v, ["convert", v.path, "OUT"], "bvh"), imp]


def _bvh_sql(env, v, limit):
    return [_sql(env, "motion_encode", v, limit, ["SELECT length(motion_encode(%s));" % _file(v.path)]),
            _sql(env, "motion_info", v, limit, [_size("motion_info(%s)" % _file(v.path))]),
            _insert(env, v, limit)]


def phase2(env, inputs):
    cases = []
    for inp in inputs:
        if inp.kind == "bvh":
            cases += _bvh_cli(env, inp) + [c for limit in LIMITS for c in _bvh_sql(env, inp, limit)]
            continue
        mine = _stream_cli(env, inp) + [c for limit in LIMITS for c in _stream_sql(env, inp, limit) +
                                         [_insert(env, inp, limit)]]
        cases += [c for c in mine if inp.only is None or c.limit == "10MB" or c.entry in inp.only]
    return cases


def phase3(env, libraries):
    cases = []
    for lib in libraries:
        a, b = _range(lib)
        db, name = lib.path, lib.name
        cases += [_cli(env, "motion ls", lib, ["ls", db]),
                  _cli(env, "motion export", lib, ["export", db, name, "OUT"], "bvh"),
                  _cli(env, "motion export --from --to", lib,
                       ["export", db, name, "OUT", "--from", str(a), "--to", str(b)], "bvh"),
                  _cli(env, "motion export --level", lib, ["export", db, name, "OUT", "--level", str(LEVEL)], "bvh")]
        where = " FROM library WHERE name = %s" % _text(name)
        rng = " AND from_frame = %d AND to_frame = %d" % (a, b)
        lvl = " AND level = %d" % LEVEL
        traj = " AND joint = %s" % _text(lib.joint)
        statements = {
            "library motion": "SELECT length(motion)" + where,
            "library clip": "SELECT length(clip)" + where,
            "library clip range": "SELECT length(clip)" + where + rng,
            "library clip level": "SELECT length(clip)" + where + lvl,
            "library bvh": "SELECT length(CAST(bvh AS BLOB))" + where,
            "library bvh range": "SELECT length(CAST(bvh AS BLOB))" + where + rng,
            "library bvh level": "SELECT length(CAST(bvh AS BLOB))" + where + lvl,
            "library trajectory": "SELECT length(trajectory)" + where + traj,
            "library trajectory range": "SELECT length(trajectory)" + where + rng + traj,
        }
        cases += [_sql(env, entry, lib, limit, [sql + ";"], db=db, readonly=True)
                  for limit in LIMITS for entry, sql in statements.items()]
    return cases
