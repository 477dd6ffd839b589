"""The crafted BVH classes of the hostile-input suite (issue 19), written at test time.

    wide(tips, frames, static)    a root with `tips` children, each with an End Site
                                  (tests/data/hostile/make_wide_skeleton.py)
    chain(joints, frames, static) a chain of `joints` joints (a deep skeleton), one End Site;
                                  static: every channel 0 in every frame (the
                                  many-values-per-byte class), else a smooth sine per channel
Each returns the BVH text.
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "hostile"))
from make_wide_skeleton import wide_skeleton  # noqa: E402


def wide(tips, frames, static=False):
    text = wide_skeleton(tips, frames)
    return _zeroed(text) if static else text


def _zeroed(text):
    """The BVH text with every channel value 0."""
    head, motion = text.split("MOTION\n")
    lines = motion.rstrip("\n").split("\n")
    zeros = " ".join("0" for _ in lines[2].split())
    return head + "MOTION\n" + "\n".join(lines[:2] + [zeros] * (len(lines) - 2)) + "\n"


def chain(joints, frames, static):
    out = ["HIERARCHY", "ROOT j0", "{", "OFFSET 0 0 0",
           "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"]
    for j in range(1, joints):
        out += ["JOINT j%d" % j, "{", "OFFSET 0 1 0", "CHANNELS 3 Zrotation Xrotation Yrotation"]
    out += ["End Site", "{", "OFFSET 0 1 0", "}"] + ["}"] * joints
    out += ["MOTION", "Frames: %d" % frames, "Frame Time: 0.033333"]
    channels = 6 + 3 * (joints - 1)
    for f in range(frames):
        row = [f * 0.1, 90, 0] + [round(5 * math.sin(0.1 * f + i), 2) for i in range(channels - 3)]
        out.append(" ".join("%g" % v for v in row))
    text = "\n".join(out) + "\n"
    return _zeroed(text) if static else text
