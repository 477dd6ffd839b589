"""The inputs of the hostile-input suite, written into a temporary folder at test time.

    bvh_inputs(tmp) -> [Input]         the crafted BVH classes (bvh_classes.py), and the seeds
                                       of streams (seed set: only encoded)
    ENCODES                            [(bvh name, stream name, encode flags)]: the streams
                                       `motion encode` makes of them (each a measured case)
    stream_inputs(tmp, encoded) -> [Input]
        encoded: {stream name: path} of the encodes that succeeded; returns those streams,
        the committed tests/data/hostile/ikbp_step_33_tips.mot, and the streams forged from
        them (forge.py): static clips lengthened, claims of many frames or joints, a deep chain.
    library_input(inp, db, stream) -> Input   the clip inp.name of a library database

Input fields: name (file stem, also the clip's name in a library), cls (class: wide,
static, deep, crafted), kind ("bvh" or "stream"), path, size, joint (a node for
trajectories: the last node), frames, only (None, or the entry points that run on the input
outside the 10 MB limit: the 204,800-frame static streams run where they cannot decode in
full, and the costliest claim, IKBP's at 32 tips, through a few decodes only).
"""
import os
import random

import bvh_classes
import forge

HERE = os.path.dirname(os.path.abspath(__file__))
COMMITTED_33_TIPS = os.path.join(HERE, "..", "data", "hostile", "ikbp_step_33_tips.mot")

# name: (class, BVH text maker). The entry points run on each; SEEDS are only encoded.
BVHS = {
    "wide32": ("wide", lambda: bvh_classes.wide(32, 100)),
    "wide33": ("wide", lambda: bvh_classes.wide(33, 20)),
    "wide399": ("wide", lambda: bvh_classes.wide(399, 20)),
    # 40 joints x 512 static frames: 2 segments of 256, lengthened by forge.lengthened.
    "static": ("static", lambda: bvh_classes.chain(40, 512, True)),
    "deep256": ("deep", lambda: bvh_classes.chain(256, 50, False)),
    "deep1000": ("deep", lambda: bvh_classes.chain(1000, 20, False)),
}
SEEDS = {
    "wide999": ("wide", lambda: bvh_classes.wide(999, 20)),
    # IKBP's inverse kinematics at its most tips, on 2 segments of static frames.
    "static_wide32": ("static", lambda: bvh_classes.wide(32, 480, True)),
    # 771 channels in one chunk of 200 static frames.
    "static_deep256": ("static", lambda: bvh_classes.chain(256, 200, True)),
    # One segment of a smooth clip: the seed of the forged claims.
    "seed": ("crafted", lambda: bvh_classes.chain(10, 200, False)),
}

CODECS = ("spblf", "ikbp", "fkbc", "ibkf", "dwt")
STEP = ["--step", "0.5"]
SEG = ["--segment", "256"]

ENCODES = (
    [("static", "static-%s-%s" % (c, m), ["--codec", c] + (STEP if m == "step" else ["--lossless"]) + SEG)
     for c in CODECS for m in ("lossless", "step")]
    + [("static_deep256", "static_deep256-%s-step" % c, ["--codec", c] + STEP) for c in CODECS]
    + [("seed", "seed-%s-step" % c, ["--codec", c] + STEP + SEG) for c in CODECS]
    + [("seed", "seed-lossless", ["--codec", "spblf", "--lossless"] + SEG)]
    + [(b, b + "-default", []) for b in BVHS]  # the default encode
    + [("wide32", "wide32-ikbp-step", ["--codec", "ikbp"] + STEP),
       ("static_wide32", "static_wide32-ikbp-step", ["--codec", "ikbp"] + STEP),
       ("wide33", "wide33-spblf-step", ["--codec", "spblf"] + STEP),
       ("wide399", "wide399-spblf-step", ["--codec", "spblf"] + STEP),
       ("wide399", "wide399-fkbc-step", ["--codec", "fkbc"] + STEP),
       ("wide999", "wide999-spblf-step", ["--codec", "spblf"] + STEP),
       ("deep256", "deep256-ikbp-step", ["--codec", "ikbp"] + STEP),
       ("deep256", "deep256-fkbc-step", ["--codec", "fkbc"] + STEP)])

# Streams used as inputs themselves (the others are seeds only).
DIRECT = ("wide32-default", "wide32-ikbp-step", "static_wide32-ikbp-step", "wide33-spblf-step",
          "wide399-spblf-step", "wide399-fkbc-step", "deep256-default", "deep256-ikbp-step", "deep256-fkbc-step")

# The entry points of the inputs that run only some (Input.only).
LONG_ONLY = {"motion info", "motion decode --from --to", "motion trajectory --from --to", "motion_info",
             "motion_frames etc.", "motion_joints", "motion_decode range", "motion_channels range",
             "motion_trajectory range"}
IKBP32_ONLY = {"motion info", "motion decode", "motion_info", "motion_decode", "motion_trajectory"}


class Input:
    def __init__(self, name, cls, kind, path, joint=None, frames=0, only=None, size=None):
        self.name, self.cls, self.kind, self.path = name, cls, kind, path
        self.size = os.path.getsize(path) if size is None else size
        self.joint, self.frames, self.only = joint, frames, only


def bvh_inputs(tmp):
    """The BVH inputs and the seeds (seed set on each)."""
    out = []
    for name, (cls, make) in list(BVHS.items()) + list(SEEDS.items()):
        path = os.path.join(tmp, name + ".bvh")
        with open(path, "w") as f:
            f.write(make())
        out.append(Input(name, cls, "bvh", path))
        out[-1].seed = name in SEEDS
    return out


def _facts(data):
    """(a node for trajectories: the last one, frames) of a stream, or guesses if it is refused."""
    try:
        s = forge.container.parse_stream(data)
        return s.skeleton.nodes[-1].name.decode(), s.frames
    except forge.container.FormatError:
        return "j0", 1


def _stream(tmp, name, cls, data, only=None):
    path = os.path.join(tmp, name + ".mot")
    with open(path, "wb") as f:
        f.write(data)
    return Input(name, cls, "stream", path, *_facts(data), only)


def library_input(inp, db, stream):
    """The clip named inp.name in the library table of database db, whose stream is `stream`."""
    return Input(inp.name, inp.cls, "library", db, *_facts(stream), size=len(stream))


def _wide_nodes(count, rng):
    """A root and count - 1 children: with rng, each with a random name, else all named n."""
    def name(i):
        return "n%d_%016x" % (i, rng.getrandbits(64)) if rng else "n"
    return [(name(0), -1, False, [0, 1, 2, 5, 3, 4])] + [(name(i), 0, False, [5, 3, 4]) for i in range(1, count)]


def stream_inputs(tmp, encoded):
    read = {}
    for name, path in encoded.items():
        with open(path, "rb") as f:
            read[name] = f.read()
    source = {name: bvh for bvh, name, _ in ENCODES}
    out = [_stream(tmp, n, {**BVHS, **SEEDS}[source[n]][0], read[n]) for n in DIRECT if n in read]
    with open(COMMITTED_33_TIPS, "rb") as f:
        out.append(_stream(tmp, "wide33-ikbp-step-committed", "wide", f.read()))
    for c in CODECS:
        for m in ("lossless", "step"):
            seed = read.get("static-%s-%s" % (c, m))
            if seed is None:
                continue
            out.append(_stream(tmp, "static-%s-%s" % (c, m), "static", forge.lengthened(seed, 50)))
            out.append(_stream(tmp, "static_long-%s-%s" % (c, m), "static", forge.lengthened(seed, 800), LONG_ONLY))
    # Each codec, and IKBP at its most inverse kinematics per value (32 tips, one segment).
    for name in [n for n in read if n.startswith("seed-")] + ["wide32-ikbp-step"]:
        data = read[name]
        out.append(_stream(tmp, "claim_most_frames-" + name.replace("seed-", ""), "crafted",
                           forge.claiming_frames(data, forge.most_frames(data)),
                           IKBP32_ONLY if name == "wide32-ikbp-step" else None))
    if "seed-spblf-step" in read:
        seed = read["seed-spblf-step"]
        out.append(_stream(tmp, "claim_2^31_frames", "crafted", forge.claiming_frames(seed, 2**31 - 1)))
        one = forge.claiming_frames(seed, 1)
        # 100,000 nodes with names alike (zstd packs them past the 64 x rule); 30,000 with random names.
        out.append(_stream(tmp, "claim_100000_joints_packed", "crafted",
                           forge.with_skeleton(one, forge.skeleton_section(_wide_nodes(100000, None)))))
        out.append(_stream(tmp, "claim_30000_joints", "crafted",
                           forge.with_skeleton(one, forge.skeleton_section(_wide_nodes(30000, random.Random(19))))))
    if "wide999-spblf-step" in read:
        # The same 3,003 channels as a chain of 1,000 joints: a valid stream of a deep skeleton.
        chain = [("j0", -1, False, [0, 1, 2, 5, 3, 4])] + [("j%d" % j, j - 1, False, [5, 3, 4]) for j in range(1, 1000)]
        chain.append(("j999_end", 999, True, []))
        out.append(_stream(tmp, "deep1000-spblf-step", "deep",
                           forge.with_skeleton(read["wide999-spblf-step"], forge.skeleton_section(chain))))
    return out
