"""An independent BVH reader: joint positions by forward kinematics, in plain
Python (no code shared with the codec), to measure what a printed file holds.

    clip = read_bvh(text)
    worst = max_position_distance(clip_a, clip_b, rule)   # over every joint, End Site and frame
    worst = max_position_distance(all_positions(clip_a, rule), clip_b, rule)   # reusing a's positions

rule: "add" (position channels add to OFFSET) or "replace" (they replace it),
as docs/bvh.md defines them; `motion info` reports the rule it detects.
"""
import math

AXES = {"X": 0, "Y": 1, "Z": 2}


class Node:
    def __init__(self, name, parent):
        self.name, self.parent = name, parent
        self.offset = (0.0, 0.0, 0.0)
        self.channels = []
        self.first = 0


def read_bvh(text):
    tokens = text.split()
    i = 0
    nodes, stack, channels = [], [], 0
    while tokens[i] != "MOTION":
        t = tokens[i]
        if t in ("ROOT", "JOINT"):
            nodes.append(Node(tokens[i + 1], stack[-1] if stack else -1))
            i += 2
        elif t == "End":
            nodes.append(Node(nodes[stack[-1]].name + "_end", stack[-1]))
            i += 2
        elif t == "{":
            stack.append(len(nodes) - 1)
            i += 1
        elif t == "}":
            stack.pop()
            i += 1
        elif t == "OFFSET":
            nodes[-1].offset = tuple(float(v) for v in tokens[i + 1:i + 4])
            i += 4
        elif t == "CHANNELS":
            n = int(tokens[i + 1])
            nodes[-1].channels = tokens[i + 2:i + 2 + n]
            nodes[-1].first = channels
            channels += n
            i += 2 + n
        else:
            i += 1
    frames = int(tokens[i + 2])
    values = [float(v) for v in tokens[i + 6:]]
    assert len(values) == frames * channels, "row lengths"
    return {"nodes": nodes, "frames": frames, "channels": channels, "values": values}


def matmul(a, b):
    (a0, a1, a2), (b0, b1, b2) = a, b
    return [[a0[0] * b0[c] + a0[1] * b1[c] + a0[2] * b2[c] for c in range(3)],
            [a1[0] * b0[c] + a1[1] * b1[c] + a1[2] * b2[c] for c in range(3)],
            [a2[0] * b0[c] + a2[1] * b1[c] + a2[2] * b2[c] for c in range(3)]]


def axis_rotation(axis, degrees):
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    if axis == 0:
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == 1:
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def positions(clip, frame, rule):
    """World positions of every node in `frame`."""
    row = clip["values"][frame * clip["channels"]:(frame + 1) * clip["channels"]]
    rot, pos = [], []
    for node in clip["nodes"]:
        t = list(node.offset)
        r = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        for k, ch in enumerate(node.channels):
            v = row[node.first + k]
            if ch.endswith("position"):
                t[AXES[ch[0]]] = v if rule == "replace" else t[AXES[ch[0]]] + v
            else:
                r = matmul(r, axis_rotation(AXES[ch[0]], v))
        if node.parent < 0:
            rot.append(r)
            pos.append(t)
            continue
        pr, pp = rot[node.parent], pos[node.parent]
        pos.append([pp[a] + pr[a][0] * t[0] + pr[a][1] * t[1] + pr[a][2] * t[2] for a in range(3)])
        rot.append(matmul(pr, r))
    return pos


def all_positions(clip, rule):
    """positions() of every frame."""
    return [positions(clip, f, rule) for f in range(clip["frames"])]


def max_position_distance(a, b, rule):
    """The largest distance between a node's positions in `a` and in `b` over all frames;
    each of `a`, `b` a clip or its all_positions()."""
    pa = a if isinstance(a, list) else all_positions(a, rule)
    pb = b if isinstance(b, list) else all_positions(b, rule)
    assert len(pa) == len(pb) and all(len(x) == len(y) for x, y in zip(pa, pb)), "different clips"
    return max((math.dist(p, q) for fa, fb in zip(pa, pb) for p, q in zip(fa, fb)), default=0.0)
