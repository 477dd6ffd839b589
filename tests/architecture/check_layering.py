#!/usr/bin/env python3
"""Encoders and decoders never meet (docs/architecture.md, "Encoders and decoders").

    check_layering.py NM DECODERS.a ENCODERS.a BASE.a

Fails when an object of the decoding target references an encoder symbol:
a function or object of namespace motion that the encoding target defines
(and the shared base does not), or any member of the range or residual
encoders (header-only: instantiated inline wherever they are used).
"""
import subprocess
import sys


def symbols(nm, lib):
    """(kind, demangled name) of every symbol of every object in lib."""
    out = subprocess.run([nm, "-C", lib], check=True, capture_output=True, text=True).stdout
    rows = []
    obj = "?"
    for line in out.splitlines():
        if line.endswith(":") and not line.startswith(" "):
            obj = line[:-1]
            continue
        parts = line.split(None, 2) if not line.startswith(" ") else ["", *line.split(None, 1)]
        if len(parts) < 3:
            continue
        rows.append((obj, parts[1], parts[2]))
    return rows


def main():
    nm, decoders, encoders, base = sys.argv[1:5]
    defined = lambda rows, kinds: {name for _, kind, name in rows if kind in kinds}
    strong = set("TDBR")
    base_defs = defined(symbols(nm, base), strong | set("WV"))
    enc_rows = symbols(nm, encoders)
    encoder_symbols = {n for n in defined(enc_rows, strong) if n.startswith("motion::")} - base_defs
    if not encoder_symbols:
        print("no encoder symbols found: is", encoders, "the encoding target?")
        return 1
    bad = []
    dec_rows = symbols(nm, decoders)
    for obj, kind, name in dec_rows:
        inline_encoder = "RangeEncoder" in name or "encode_residual" in name
        if name in encoder_symbols or inline_encoder:
            bad.append(f"{obj}: {kind} {name}")
    for b in bad:
        print("decoder object references an encoder symbol:", b)
    print(f"{len(dec_rows)} decoder symbols checked against {len(encoder_symbols)} encoder symbols: {len(bad)} found")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
