#!/usr/bin/python3
"""The golden run refuses what the reference does not read (format.md 15.1): a version-2
stream whose chunk key has a non-zero layer is reported `unsupported`, one with an unknown
coder id or coder 1 on an IKBP chunk `MISMATCH` (corrupt); each fails the run (exit 1), and
the untouched stream passes. Usage: check_refusals.py GOLDEN_V2_DIR
"""
import contextlib
import io
import os
import struct
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import decode  # noqa: E402
from motion_ref import container  # noqa: E402


def with_key(data, key):
    """The stream with chunk 0's key byte replaced (header CRC recomputed)."""
    s = container.parse_stream(data)
    d = bytearray(data)
    d[s.chunks[0].key_at] = key
    H = s.header_size
    d[H - 4:H] = struct.pack("<I", container.crc32c(bytes(d[:H - 4])))
    return bytes(d)


def golden_run(src, name, data):
    """(exit status, output) of decode.run_golden on one stream under its MANIFEST line."""
    with open(os.path.join(src, "MANIFEST")) as fh:
        line = next(l for l in fh if l.startswith(name + " "))
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, name), "wb") as fh:
            fh.write(data)
        with open(os.path.join(d, "MANIFEST"), "w") as fh:
            fh.write(line)
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = decode.run_golden(d)
    return rc, out.getvalue()


def main():
    src = sys.argv[1]
    failures = 0
    cases = [  # (stream, new key of chunk 0 or None, expected exit status, expected word)
        ("dwt_step_kick_bandai_rans.mot", None, 0, " ok "),
        ("dwt_step_kick_bandai_rans.mot", 0x11, 1, "unsupported (stream offset"),
        ("dwt_step_kick_bandai_rans.mot", 0x20, 1, "unknown coder id 2"),
        ("ikbp_step_walk_bandai.mot", 0x10, 1, "coder 1 outside a lossy FKBC or DWT"),
    ]
    for name, key, want_rc, want in cases:
        with open(os.path.join(src, name), "rb") as fh:
            data = fh.read()
        if key is not None:
            data = with_key(data, key)
        rc, out = golden_run(src, name, data)
        ok = rc == want_rc and want in out
        failures += not ok
        print("%-32s key %-4s %s" % (name, "-" if key is None else hex(key), "ok" if ok else "FAILED:\n" + out))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
