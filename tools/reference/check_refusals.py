#!/usr/bin/python3
"""The golden run refuses corrupt chunk keys and prefix flags (format.md 15.1, 15.3): a chunk
key whose layer is at or beyond the header's layer count (1 without a layer table), an
unknown coder id, coder 1 on an IKBP chunk, and the layer-table flag on a stream other than
lossy FKBC / DWT are each reported `MISMATCH` (corrupt) and fail the run (exit 1); the
untouched streams, layered or not, pass. Usage: check_refusals.py GOLDEN_V2_DIR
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
    return with_byte(data, container.parse_stream(data).chunks[0].key_at, key)


def with_byte(data, at, value):
    """The stream with the header byte at `at` replaced (header CRC recomputed)."""
    d = bytearray(data)
    d[at] = value
    H = struct.unpack("<I", data[8:12])[0]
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
    layered = "dwt_step_kick_bandai_layers_rans.mot"     # 2 layers
    cases = [  # (stream, new key of chunk 0 / "flags" byte 6 or None, exit status, expected word)
        ("dwt_step_kick_bandai_rans.mot", None, None, 0, " ok "),
        ("dwt_step_kick_bandai_rans.mot", "key", 0x11, 1, "layer 1 is beyond the stream's 1 layers"),
        ("dwt_step_kick_bandai_rans.mot", "key", 0x20, 1, "unknown coder id 2"),
        ("ikbp_step_walk_bandai.mot", "key", 0x10, 1, "coder 1 outside a lossless, FKBC or DWT"),
        (layered, None, None, 0, "layer0-l1  ok "),
        (layered, "key", 0x12, 1, "layer 2 is beyond the stream's 2 layers"),
        ("ikbp_step_walk_bandai.mot", "flags", 1, 1, "used only by lossy FKBC and DWT streams"),
        ("dwt_step_kick_bandai_rans.mot", "flags", 2, 1, "flags must be 0"),
    ]
    for name, what, value, want_rc, want in cases:
        with open(os.path.join(src, name), "rb") as fh:
            data = fh.read()
        if what == "key":
            data = with_key(data, value)
        elif what == "flags":
            data = with_byte(data, 6, value)
        rc, out = golden_run(src, name, data)
        ok = rc == want_rc and want in out
        failures += not ok
        print("%-36s %-5s %-4s %s" % (name, what or "-", "-" if value is None else hex(value),
                                      "ok" if ok else "FAILED:\n" + out))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
