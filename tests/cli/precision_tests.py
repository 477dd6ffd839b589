#!/usr/bin/env python3
"""The precision of BVH output (docs/bvh.md, "Precision of the output"):
lossless streams print exactly; lossy ones with the fewest decimals whose
rounding adds at most 1/10 of the bound, so the printed file still holds the
bound as an independent reader (tests/support/bvh_fk.py) measures it, in far
fewer bytes; --precision N prints N decimals.

usage: precision_tests.py MOTION CORPUS_DIR
Corpus checks (CMU 01_01 and three Bandai clips: decoded at the default bound,
at most 1.1 x the original's bytes) run when CORPUS_DIR exists; under CI a
missing corpus fails.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

MOTION, CORPUS = sys.argv[1], sys.argv[2]
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "support"))
from bvh_fk import all_positions, max_position_distance, read_bvh  # noqa: E402
from checks import Checks, in_ci  # noqa: E402

checks = Checks()
check = checks.check
FRACTION = 0.1  # kPrintErrorFraction (motion/bvh_precision.h)


def run(*args):
    p = subprocess.run([MOTION, *args], capture_output=True, text=True, timeout=900)
    check(p.returncode == 0, f"motion {' '.join(args)}: exit {p.returncode}: {p.stderr}")
    return p


def motion_part(text):
    return text.split("Frame Time:", 1)[1].split("\n", 1)[1]


def most_decimals(text):
    return max((len(t) - t.index(".") - 1 for t in motion_part(text).split() if "." in t), default=0)


def lossy_case(tmp, name, bvh, size_limit=None):
    """Encodes `bvh` at the default bound, decodes it; checks the bound, the rounding's share, the size."""
    mot = os.path.join(tmp, name + ".mot")
    run("encode", bvh, mot, "-f")
    info = json.loads(run("info", mot).stdout)
    rule = json.loads(run("info", bvh).stdout)["position_channels"]
    if info["mode"] != "max_error":
        check(False, f"{name}: the default encode is {info['mode']}, not max_error")
        return None
    bound = info["max_error"]
    printed = run("decode", mot, "-").stdout
    fine = run("decode", mot, "-", "--precision", "15").stdout
    original = open(bvh).read()
    b = all_positions(read_bvh(printed), rule)
    error = max_position_distance(read_bvh(original), b, rule)
    extra = max_position_distance(read_bvh(fine), b, rule)
    check(error <= bound, f"{name}: the printed file is {error:.6g} from the original, over the bound {bound:.6g}")
    check(extra <= FRACTION * bound, f"{name}: rounding adds {extra:.6g}, over {FRACTION} x bound {bound:.6g}")
    check(len(printed) < len(fine), f"{name}: the default print ({len(printed)} B) is not shorter than 15 decimals")
    ratio = len(printed.encode()) / len(original.encode())
    if size_limit is not None:
        check(ratio <= size_limit, f"{name}: decoded BVH is {ratio:.3f} x the original's bytes, over {size_limit}")
    print(f"{name}: bound {bound:.5g}, printed error {error:.5g} (of which rounding {extra:.3g}), "
          f"{len(printed.encode())} B = {ratio:.3f} x the original, {most_decimals(printed)} decimals at most")
    return printed


def synthetic_cases(tmp):
    demo = os.path.join(tmp, "demo")
    run("demo", demo)
    for clip in ("walk_cmu", "walk_bandai"):
        bvh = os.path.join(demo, clip + ".bvh")
        lossy_case(tmp, clip, bvh)
        # Lossless: exact, byte for byte what convert prints.
        mot = os.path.join(tmp, clip + "_lossless.mot")
        run("encode", bvh, mot, "--lossless")
        check(run("decode", mot, "-").stdout == run("convert", bvh, "-").stdout,
              f"{clip}: a lossless decode is not the exact text")
        # --precision N: N decimals at most, and some with N.
        for n in (0, 2, 5):
            text = run("decode", mot, "-", "--precision", str(n)).stdout
            check(most_decimals(text) == n, f"{clip} --precision {n}: {most_decimals(text)} decimals at most")
            check(not re.search(r"(^| )-0( |$)", motion_part(text), re.M), f"{clip} --precision {n}: prints -0")
        # -v reports the decimals chosen.
        lossy = os.path.join(tmp, clip + ".mot")
        note = run("decode", lossy, "-", "-v").stderr
        check(re.search(r"max_error stream; values printed with \d+ decimals for positions, \d+ for rotations", note),
              f"{clip} decode -v: {note!r}")


def corpus_cases(tmp):
    clips = [("cmu_01_01", os.path.join(CORPUS, "cmu", "01_01.bvh"))]
    for name in ("walk_normal_001", "dance-short_normal_001", "kick_normal_001"):
        clips.append((name, os.path.join(CORPUS, "bandai1", f"dataset-1_{name}.bvh")))
    for name, path in clips:
        if os.path.exists(path):
            lossy_case(tmp, name, path, size_limit=1.1)
        else:
            check(not in_ci(), f"corpus clip missing under CI: {path}")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        synthetic_cases(tmp)
        if os.path.isdir(CORPUS):
            corpus_cases(tmp)
        else:
            check(not in_ci(), f"corpus missing under CI: {CORPUS}")
            print("corpus checks skipped: no", CORPUS)
    return checks.summary()


if __name__ == "__main__":
    sys.exit(main())
