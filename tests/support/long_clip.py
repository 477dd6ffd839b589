"""A clip that takes seconds to decode, for the interrupt tests (docs/reliability.md, "What
interrupts what"): a root with 32 children, each with an End Site (IKBP's most tips, so its
inverse kinematics is at its costliest), 8000 frames of smooth motion, encoded by
`motion encode --codec ikbp --step 0.5`. Decoding takes about 1.5 s on a free core (several
seconds on a shared one), an encode of it with the same options several times that.

    long_clip(motion, folder) -> (BVH path, stream path)    written into folder
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "hostile"))
from make_wide_skeleton import wide_skeleton  # noqa: E402

TIPS, FRAMES = 32, 8000
ENCODE = ["--codec", "ikbp", "--step", "0.5"]


def long_clip(motion, folder):
    bvh, mot = os.path.join(folder, "long.bvh"), os.path.join(folder, "long.mot")
    with open(bvh, "w") as f:
        f.write(wide_skeleton(TIPS, FRAMES))
    p = subprocess.run([motion, "encode", bvh, mot] + ENCODE, capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        raise RuntimeError("motion encode %s: exit %d: %s" % (bvh, p.returncode, p.stderr))
    return bvh, mot
