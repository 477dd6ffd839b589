#!/usr/bin/python3
"""The H1 control of issue 21: the same motion elsewhere on the floor must code the same.

    /usr/bin/python3 tools/experiments/root_shift.py CLIP... [--shift 1000] [--motion build/bin/motion]
        [--codecs ikbp,fkbc,spblf] [--step 0.5] [--max-error 0.1] [--out build/root_shift] [-- EXTRA...]

For each clip, writes a copy (under --out, never into the repository) whose root X and Z
position channels are shifted by --shift: the channels of the first joint whose
Xposition varies over the clip (Bandai: Hips, under the replace rule; CMU: the root).
Encodes original and copy with each codec in step mode (--step) and in max-error mode
(--max-error); the errors are the encoder's report (its decode against its own input). Prints one CSV row
per clip, codec and mode: bytes and mean / max position error before and after, and the
relative change of the bytes. Arguments after `--` go to every encode (e.g. --lambda 5).
"""
import argparse
import json
import os
import subprocess
import sys


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("root_shift.py: %s failed: %s" % (" ".join(cmd), p.stderr.strip()))
    return p.stdout


def shifted_copy(src, dst, shift):
    """Writes src with the X/Z position channels of its moving root shifted by `shift`."""
    with open(src) as f:
        text = f.read()
    head, motion = text.split("MOTION", 1)
    # Channel index of each joint's Xposition and Zposition, in file order.
    joints, channel = [], 0
    words = head.split()
    for i, w in enumerate(words):
        if w == "CHANNELS":
            n = int(words[i + 1])
            names = words[i + 2:i + 2 + n]
            joints.append({k: channel + names.index(k) for k in ("Xposition", "Zposition") if k in names})
            channel += n
    lines = motion.split("\n")
    start = next(i for i, l in enumerate(lines) if l.strip().startswith("Frame Time")) + 1
    rows = [l.split() for l in lines[start:] if l.strip()]
    target = None
    for j in joints:
        if "Xposition" in j and len({r[j["Xposition"]] for r in rows}) > 1:
            target = j
            break
    if target is None:
        sys.exit("root_shift.py: %s has no moving Xposition channel" % src)
    for r in rows:
        for c in target.values():
            r[c] = repr(float(r[c]) + shift)
    with open(dst, "w") as f:
        f.write(head + "MOTION" + "\n".join(lines[:start]) + "\n" + "\n".join(" ".join(r) for r in rows) + "\n")


def measure(exe, clip, codec, mode, extra, tmp):
    """bytes, mean and max position error of the decode against `clip` (as `motion encode` reports them)."""
    rep = json.loads(run([exe, "encode", clip, os.path.join(tmp, "x.mot"), "--codec", codec] + mode + extra))
    return rep["bytes"], rep["mean_position_error"], rep["max_position_error"]


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        extra = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clips", nargs="+")
    ap.add_argument("--shift", type=float, default=1000.0)
    ap.add_argument("--motion", default=os.path.join(root, "build", "bin", "motion"))
    ap.add_argument("--codecs", default="ikbp,fkbc,spblf")
    ap.add_argument("--step", default="0.5")
    ap.add_argument("--max-error", default="0.1")
    ap.add_argument("--out", default=os.path.join(root, "build", "root_shift"))
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    print("clip,codec,mode,bytes,bytes_shifted,bytes_change_pct,mean_error,mean_error_shifted,"
          "max_error,max_error_shifted")
    for clip in a.clips:
        moved = os.path.join(a.out, "shifted_" + os.path.basename(clip))
        shifted_copy(clip, moved, a.shift)
        for codec in a.codecs.split(","):
            for label, mode in (("step " + a.step, ["--step", a.step]),
                                ("max-error " + a.max_error, ["--max-error", a.max_error])):
                b0, m0, x0 = measure(a.motion, clip, codec, mode, extra, a.out)
                b1, m1, x1 = measure(a.motion, moved, codec, mode, extra, a.out)
                print("%s,%s,%s,%d,%d,%.2f,%.4f,%.4f,%.4f,%.4f" %
                      (os.path.basename(clip), codec, label, b0, b1, 100.0 * (b1 - b0) / b0, m0, m1, x0, x1))
                sys.stdout.flush()


if __name__ == "__main__":
    main()
