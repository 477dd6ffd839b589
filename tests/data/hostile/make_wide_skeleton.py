#!/usr/bin/env python3
"""Writes a wide-skeleton BVH: a root with TIPS child joints, each with an End Site.

    make_wide_skeleton.py TIPS FRAMES OUT.bvh

The class of input that made IKBP's per-frame solve cost O(T^3) (issue 19):
every child is an end effector. The motion is a smooth sine per channel.
"""
import math
import sys


def wide_skeleton(tips, frames):
    out = ["HIERARCHY", "ROOT root", "{", "  OFFSET 0 0 0",
           "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"]
    for t in range(tips):
        out += ["  JOINT j%d" % t, "  {",
                "    OFFSET %g 2 %g" % (round(3 * math.cos(t), 4), round(3 * math.sin(t), 4)),
                "    CHANNELS 3 Zrotation Xrotation Yrotation",
                "    End Site", "    {", "      OFFSET 0 1 0", "    }", "  }"]
    out += ["}", "MOTION", "Frames: %d" % frames, "Frame Time: 0.033333"]
    for f in range(frames):
        row = [f * 0.5, 90, 0, 0, 0, 0] + [round(20 * math.sin(0.1 * f + i), 2) for i in range(3 * tips)]
        out.append(" ".join("%g" % v for v in row))
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    tips, frames, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
    with open(path, "w") as f:
        f.write(wide_skeleton(tips, frames))
