#!/usr/bin/env python3
"""How far lossless coding of printed BVH values can go with per-channel
last-value / linear prediction (issue 3's lossless target; docs/results.md).

    /usr/bin/python3 tools/experiments/lossless_floor.py [--motion build/bin/motion] FILE_OR_DIR...

Every value is an integer on its own decimal scale (the digits the exporter
printed: 126.771 is 126771 x 10^-3, 5.1072e-06 is 51072 x 10^-10), so a
lossless coder pays, per value, for the prediction residual measured in the
value's own last printed digit, r = (v - prediction) / 10^k. For each
non-constant channel this script takes the better of order-1 (last value) and
order-2 (linear) prediction and prices the residuals two ways:

  oracle:   log2(1 + |r|) + 2 bits per value: an idealised coder that knows
            each residual's magnitude class for free (a lower estimate of
            what any coder of these residuals pays);
  adaptive: each residual's bit length coded with adaptive counts per
            channel, then its sign and the bits below the leading one raw (a
            plain causal coder, the shape of the project's own binarisation).

Constant channels cost nothing in either. It prints the totals beside the
bytes of `motion encode --lossless` and of `xz -9e`, per folder.
"""
import argparse
import glob
import lzma
import os
import subprocess
import sys

import numpy as np


def last_digit_exponents(tokens):
    """The decimal exponent of each printed number's last digit."""
    out = np.empty(len(tokens), dtype=np.int64)
    for i, s in enumerate(tokens):
        e = 0
        m = s.lower()
        if "e" in m:
            m, x = m.split("e")
            e = int(x)
        if "." in m:
            e -= len(m) - m.index(".") - 1
        out[i] = e
    return out


def adaptive_bits(r):
    """Each residual as its bit length n (coded with adaptive counts per channel,
    starting at 1 for each of 0..64) and then n raw bits (a sign and the n - 1
    bits below the leading one)."""
    n = np.array([int(abs(int(x))).bit_length() for x in np.rint(r)])
    before = np.zeros(len(n))
    for c in np.unique(n):
        mask = n == c
        before[mask] = (np.cumsum(mask) - 1)[mask]
    p = (1 + before) / (65 + np.arange(len(n)))
    return float(np.sum(-np.log2(p) + n))


def floor_bytes(path):
    with open(path) as f:
        lines = f.read().split("\n")
    at = next(k for k, line in enumerate(lines) if line.strip().upper().startswith("MOTION"))
    rows = [line.split() for line in lines[at + 3:] if line.strip()]
    text = np.array(rows)
    values = text.astype(float)
    oracle = adaptive = 0.0
    for c in range(values.shape[1]):
        v = values[:, c]
        if np.all(v == v[0]):
            continue
        q = 10.0 ** last_digit_exponents(text[:, c])
        p1 = np.r_[0.0, v[:-1]]
        p2 = np.r_[0.0, v[0], 2 * v[1:-1] - v[:-2]] if len(v) > 1 else p1
        r1, r2 = (v - p1) / q, (v - p2) / q
        oracle += min(np.sum(np.log2(1 + np.abs(r1)) + 2), np.sum(np.log2(1 + np.abs(r2)) + 2)) / 8
        adaptive += min(adaptive_bits(r1), adaptive_bits(r2)) / 8
    return oracle, adaptive


def ours(motion, path):
    out = "/tmp/lossless_floor.mot"
    p = subprocess.run([motion, "encode", path, out, "--lossless"], capture_output=True, text=True)
    return os.path.getsize(out) if p.returncode == 0 else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--motion", default="build/bin/motion")
    ap.add_argument("paths", nargs="+")
    args = ap.parse_args()
    print("set,files,oracle_bytes,adaptive_bytes,motion_lossless_bytes,xz_9e_bytes,oracle_over_xz,ours_over_xz")
    for p in args.paths:
        files = sorted(glob.glob(os.path.join(p, "*.bvh"))) if os.path.isdir(p) else [p]
        o = a = m = x = 0.0
        for f in files:
            fo, fa = floor_bytes(f)
            o, a, m = o + fo, a + fa, m + ours(args.motion, f)
            with open(f, "rb") as fh:
                x += len(lzma.compress(fh.read(), preset=9 | lzma.PRESET_EXTREME))
        print(f"{p},{len(files)},{o:.0f},{a:.0f},{m:.0f},{x:.0f},{o / x:.3f},{m / x:.3f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
