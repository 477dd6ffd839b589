#!/usr/bin/env python3
"""The command line's manners (docs/cli.md, "Conventions"): --help, '-' for
stdin and stdout, -f, -q and -v, progress on a terminal only, exit statuses.

usage: manners_tests.py MOTION
"""
import json
import os
import pty
import re
import select
import subprocess
import sys
import tempfile

MOTION = sys.argv[1]
HERE = os.path.dirname(os.path.abspath(__file__))
TINY = os.path.join(HERE, "cases", "tiny.bvh")
sys.path.insert(0, os.path.join(HERE, "..", "support"))
from checks import Checks  # noqa: E402

checks = Checks()
check = checks.check


def run(*args, stdin=None, binary=False):
    p = subprocess.run([MOTION, *args], input=stdin, capture_output=True, text=not binary, timeout=300)
    check(p.returncode >= 0, f"motion {' '.join(args)}: killed by signal {-p.returncode}")
    return p


def with_pty(args, stdout_pty=False, stderr_pty=True):
    """Runs motion with stderr (and/or stdout) on a pseudo-terminal; (status, what the terminal got, stdout)."""
    master, slave = pty.openpty()
    p = subprocess.Popen([MOTION, *args], stdin=subprocess.DEVNULL,
                         stdout=slave if stdout_pty else subprocess.PIPE,
                         stderr=slave if stderr_pty else subprocess.PIPE)
    os.close(slave)
    got = b""
    while True:
        r, _, _ = select.select([master], [], [], 0.1)
        if r:
            try:
                chunk = os.read(master, 65536)
            except OSError:  # the other end closed
                chunk = b""
            if not chunk:
                break
            got += chunk
        elif p.poll() is not None:
            break
    out = p.stdout.read() if p.stdout else b""
    err = p.stderr.read() if p.stderr else b""
    p.wait(timeout=300)
    os.close(master)
    return p.returncode, got.decode(errors="replace"), out, err


def commands():
    top = run("--help")
    check(top.returncode == 0, "motion --help: exit %d" % top.returncode)
    check("motion COMMAND --help" in top.stdout, "motion --help does not point at motion COMMAND --help")
    names = []
    inside = False
    for line in top.stdout.splitlines():
        if line == "commands:":
            inside = True
        elif inside and not line.strip():
            break
        elif inside:
            names.append(line.split()[0])
            check(len(line.split()) > 1, f"motion --help: no summary for {line!r}")
    check(len(names) >= 12, f"motion --help lists {names}")
    return names


def help_cases():
    for name in commands():
        for flag in ("--help", "-h"):
            p = run(name, flag)
            check(p.returncode == 0, f"motion {name} {flag}: exit {p.returncode}")
            check(p.stdout.startswith(f"usage: motion {name}"), f"motion {name} {flag}: no usage line")
            check("\nexample:\n  motion " + name in p.stdout, f"motion {name} {flag}: no example")
        text = run(name, "--help").stdout
        options = text.split("\noptions:\n", 1)[1].split("\n\n", 1)[0] if "\noptions:\n" in text else ""
        # Every option of the usage line has an entry with its default.
        usage = text.splitlines()[0]
        for opt in sorted(set(re.findall(r"--[a-z][a-z-]*", usage))):
            m = re.search(r"^  (?:-\w, )?" + re.escape(opt) + r"\b[^\n]*\n      ([^\n]*)", options, re.M)
            check(m is not None, f"motion {name} --help: no entry for {opt}")
            if m:
                check("Default:" in m.group(1), f"motion {name} --help: {opt} has no default: {m.group(1)!r}")
        for opt in ("-q, --quiet", "-v, --verbose", "-h, --help"):
            check("  " + opt + "\n" in options, f"motion {name} --help: no {opt}")
    p = run("decode", "x.mot", "--from", "3", "--help")
    check(p.returncode == 0 and p.stdout.startswith("usage: motion decode"), "--help among other arguments")


def usage_cases(tmp):
    mot = os.path.join(tmp, "tiny.mot")
    run("encode", TINY, mot, "--lossless")
    cases = [
        ["info", TINY, "--bogus"],                          # unknown option
        ["info", TINY, "-x"],                               # unknown short option
        ["info"],                                           # missing argument
        ["decode", mot],                                    # missing argument
        ["decode", mot, "-", "--from"],                     # option without its value
        ["decode", mot, "-", "--from", "x"],                # bad values
        ["decode", mot, "-", "--level", "-1"],
        ["decode", mot, "-", "--precision", "16"],
        ["decode", mot, "-", "--precision", "two"],
        ["encode", TINY, os.path.join(tmp, "a.mot"), "--max-error", "abc"],
        ["encode", TINY, os.path.join(tmp, "a.mot"), "--codec", "nope"],
        ["encode", TINY, os.path.join(tmp, "a.mot"), "--levels", "9"],
        ["encode", TINY, os.path.join(tmp, "a.mot"), "--lossless", "--step", "1"],
        ["info", TINY, "--position-rule", "sideways"],
        ["compare", TINY, TINY, "--shell", "-1"],
        ["import", os.path.join(tmp, "x.db"), TINY, "--jobs", "0"],
        ["bench", "nosuch", TINY],
        ["bench", "rd", TINY, "--codec", "nope"],
        ["bench", "rd", TINY, "--steps", "1,x"],
        ["decode", mot, "-", "-q", "-v"],
    ]
    for args in cases:
        p = run(*args)
        check(p.returncode == 2, f"motion {' '.join(args)}: exit {p.returncode}, want 2 (stderr {p.stderr!r})")
        check(p.stderr.startswith("motion: "), f"motion {' '.join(args)}: stderr {p.stderr!r}")
        check(p.stdout == "", f"motion {' '.join(args)}: wrote stdout")
    check(not os.path.exists(os.path.join(tmp, "a.mot")), "a usage error wrote its output")
    # Bad data is 1.
    garbage = os.path.join(tmp, "garbage.mot")
    with open(garbage, "wb") as f:
        f.write(b"MOTN\x00\x01garbage")
    for args in (["info", garbage], ["decode", garbage, "-"], ["info", os.path.join(tmp, "missing.bvh")]):
        p = run(*args)
        check(p.returncode == 1, f"motion {' '.join(args)}: exit {p.returncode}, want 1")


def stdio_cases(tmp):
    tiny = open(TINY).read()
    check(run("info", "-", stdin=tiny).stdout == run("info", TINY).stdout, "info - differs from info FILE")
    p = run("info", "-", stdin="HIERARCHY\nnonsense")
    check(p.returncode == 1 and p.stderr.startswith("motion: <stdin>:"), f"info - on bad input: {p.stderr!r}")
    check(run("positions", "-", stdin=tiny).stdout == run("positions", TINY).stdout, "positions - differs")
    check(run("convert", "-", "-", stdin=tiny).stdout == tiny, "convert - - is not the file")
    # encode - - then decode - -: the stream on stdout, the report on stderr.
    e = run("encode", "-", "-", "--lossless", stdin=tiny.encode(), binary=True)
    check(e.returncode == 0 and e.stdout.startswith(b"MOTN"), f"encode - -: exit {e.returncode}, {e.stderr!r}")
    report = json.loads(e.stderr.decode()) if e.returncode == 0 else {}
    check(report.get("bytes") == len(e.stdout), f"encode - -: report {report} for {len(e.stdout)} bytes")
    q = run("encode", "-", "-", "--lossless", "-q", stdin=tiny.encode(), binary=True)
    check(q.returncode == 0 and q.stderr == b"" and q.stdout == e.stdout, "encode - - -q: stderr not empty")
    d = run("decode", "-", "-", stdin=e.stdout, binary=True)
    check(d.returncode == 0 and d.stdout.decode() == tiny, "decode - - of a lossless stream is not the file")
    info = run("info", "-", stdin=e.stdout, binary=True)
    check(info.returncode == 0 and json.loads(info.stdout)["format"] == "motion", "info - of a stream")
    c = run("compare", TINY, "-", stdin=tiny)
    check(c.returncode == 0 and json.loads(c.stdout)["max_position_error"] == 0, "compare FILE -")
    # Binary output on a terminal is refused; BVH text is not.
    status, term, _, err = with_pty(["encode", TINY, "-", "--lossless"], stdout_pty=True, stderr_pty=False)
    check(status == 1 and b"terminal" in err and "MOTN" not in term, f"encode to a terminal: {status} {err!r}")
    mot = os.path.join(tmp, "s.mot")
    run("encode", TINY, mot, "--lossless")
    status, term, _, _ = with_pty(["decode", mot, "-"], stdout_pty=True, stderr_pty=False)
    check(status == 0 and "HIERARCHY" in term, f"decode to a terminal: {status}")


def force_cases(tmp):
    out = os.path.join(tmp, "out.bvh")
    with open(out, "w") as f:
        f.write("keep me")
    mot = os.path.join(tmp, "f.mot")
    run("encode", TINY, mot, "--lossless")
    for args in (["convert", TINY, out], ["decode", mot, out], ["encode", TINY, out]):
        p = run(*args)
        check(p.returncode == 1 and "already exists" in p.stderr and "-f" in p.stderr,
              f"motion {' '.join(args)} over a file: exit {p.returncode}, {p.stderr!r}")
        check(open(out, "rb").read() == b"keep me", f"motion {' '.join(args)}: overwrote without -f")
    for flag in ("-f", "--force"):
        p = run("convert", TINY, out, flag)
        check(p.returncode == 0 and open(out).read() == open(TINY).read(), f"convert {flag}: {p.stderr}")
    p = run("decode", mot, out, "-f")
    check(p.returncode == 0, "decode -f")
    # -v says what it chose; quiet by default.
    p = run("decode", mot, "-", "-v")
    check("lossless stream; values printed with exact values" in p.stderr, f"decode -v: {p.stderr!r}")
    check(run("decode", mot, "-").stderr == "", "decode without -v wrote stderr")


def progress_cases(tmp):
    # A clip whose max-error search takes several rounds (tests/support/long_clip.py's skeleton).
    sys.path.insert(0, os.path.join(HERE, "..", "data", "hostile"))
    from make_wide_skeleton import wide_skeleton
    bvh = os.path.join(tmp, "wide.bvh")
    with open(bvh, "w") as f:
        f.write(wide_skeleton(8, 600))
    args = ["encode", bvh, os.path.join(tmp, "w1.mot"), "--codec", "spblf", "--max-error", "0.01"]
    status, term, out, _ = with_pty(args)
    check(status == 0, f"encode on a terminal: exit {status}: {term!r}")
    check(re.search(r"round \d+ .*~\d+ (s|min) left", term) is not None, f"no progress with time left: {term!r}")
    check("\r" in term, "progress is not redrawn in place")
    check(json.loads(out)["bytes"] > 0, "the report is not on stdout")
    p = run(*args[:2], os.path.join(tmp, "w2.mot"), *args[3:])
    check(p.returncode == 0 and p.stderr == "", f"progress when stderr is not a terminal: {p.stderr!r}")
    status, term, _, _ = with_pty(args[:2] + [os.path.join(tmp, "w3.mot")] + args[3:] + ["-q"])
    check(status == 0 and "left" not in term, f"progress under -q: {term!r}")
    # motion bench: a bar over the files on stderr; the CSV on stdout stays clean.
    bench = ["bench", "rd", bvh, TINY, "--codec", "spblf", "--steps", "0.5"]
    status, term, out, _ = with_pty(bench)
    rows = out.decode().splitlines()
    check(status == 0 and re.search(r"\[#+\]  2/2 files .*done", term) is not None,
          f"bench rd on a terminal: exit {status}, no bar over the files: {term!r}")
    check(len(rows) == 3 and "\033" not in out.decode() and "\r" not in out.decode(),
          f"bench rd's CSV with the bar on stderr: {rows!r}")
    p = run(*bench)
    check(p.returncode == 0 and p.stderr == "", f"bench rd's bar when stderr is not a terminal: {p.stderr!r}")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        help_cases()
        usage_cases(tmp)
        stdio_cases(tmp)
        force_cases(tmp)
        progress_cases(tmp)
    return checks.summary()


if __name__ == "__main__":
    sys.exit(main())
