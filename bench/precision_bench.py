#!/usr/bin/env python3
"""Precision of decoded BVH (docs/results.md, "Precision of decoded BVH"): for
each clip, encode at the default bound, decode with the default precision and
with --precision 15 (as the 17-digit print was), and measure the bytes against
the original and the printed file's error by an independent reader
(tests/support/bvh_fk.py: forward kinematics in plain Python).

usage: precision_bench.py MOTION FILE.bvh... > precision.csv
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "support"))
from bvh_fk import all_positions, max_position_distance, read_bvh  # noqa: E402


def motion(*args):
    return subprocess.run([sys.argv[1], *args], capture_output=True, text=True, check=True)


def main():
    print("clip,bvh_bytes,decoded_bytes,ratio,fine_bytes,fine_ratio,bound,printed_error,rounding_error,decimals")
    totals = [0, 0, 0]
    worst = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for path in sys.argv[2:]:
            mot = os.path.join(tmp, "c.mot")
            motion("encode", path, mot, "-f", "-q")
            bound = json.loads(motion("info", mot).stdout).get("max_error", 0.0)
            rule = json.loads(motion("info", path).stdout)["position_channels"]
            d = motion("decode", mot, "-", "-v")
            printed, note = d.stdout, d.stderr.strip().split("printed with ")[-1]
            fine = motion("decode", mot, "-", "--precision", "15").stdout
            original = open(path).read()
            b = all_positions(read_bvh(printed), rule)
            err = max_position_distance(read_bvh(original), b, rule)
            extra = max_position_distance(read_bvh(fine), b, rule)
            n = [len(original.encode()), len(printed.encode()), len(fine.encode())]
            totals = [t + x for t, x in zip(totals, n)]
            worst = max(worst, err / bound if bound else 0)
            print(f"{os.path.basename(path)},{n[0]},{n[1]},{n[1] / n[0]:.4f},{n[2]},{n[2] / n[0]:.4f},{bound:.6g},"
                  f"{err:.6g},{extra:.6g},\"{note}\"", flush=True)
    print(f"TOTAL,{totals[0]},{totals[1]},{totals[1] / totals[0]:.4f},{totals[2]},{totals[2] / totals[0]:.4f},,"
          f"worst error/bound {worst:.4f},,")


if __name__ == "__main__":
    main()
