"""Forward kinematics, format.md sections 0 (vector/matrix orders) and 8.

Matrices are lists of 3 rows (lists of 3 floats), acting on column vectors.
Every summation follows the order format.md section 0 prescribes (Eigen's).
"""
import ctypes
import ctypes.util
import math

_libm = ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6")
_libm.hypot.restype = ctypes.c_double
_libm.hypot.argtypes = [ctypes.c_double, ctypes.c_double]

sin = math.sin          # CPython calls the C library's sin/cos/atan2 directly
cos = math.cos
atan2 = math.atan2
sqrt = math.sqrt
fabs = math.fabs
hypot = _libm.hypot     # math.hypot is CPython's own algorithm: use glibc's

PI = float.fromhex("0x1.921fb54442d18p+1")
RAD = PI / 180.0
DEG = 180.0 / PI
TWO_PI = 2.0 * PI
assert RAD == float.fromhex("0x1.1df46a2529d39p-6")
assert DEG == float.fromhex("0x1.ca5dc1a63c1f8p+5")


def c_round(x):
    """C round(): nearest integer, halves away from zero, as a double."""
    if not math.isfinite(x):
        return x
    t = float(math.trunc(x))
    if fabs(x - t) >= 0.5:          # x - t is exact
        t += 1.0 if x > 0 else -1.0
    return math.copysign(t, x)


_EXP2_QUARTER = (1.0, float.fromhex("0x1.306fe0a31b715p+0"),
                 float.fromhex("0x1.6a09e667f3bcdp+0"),
                 float.fromhex("0x1.ae89f995ad3adp+0"))


def exp2_quarter(e):
    """exp2(e / 4.0) for an integer e (format 0)."""
    return math.ldexp(_EXP2_QUARTER[e % 4], e // 4)


# ---------------------------------------------------------------- vectors
def dot(a, b):
    return (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2]


def sq(a):
    return dot(a, a)


def norm(a):
    return sqrt(dot(a, a))


def normalized(a):
    s = dot(a, a)
    if s > 0.0:
        n = sqrt(s)
        return [a[0] / n, a[1] / n, a[2] / n]
    return [a[0], a[1], a[2]]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0]]


def vsub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def unit(axis):
    u = [0.0, 0.0, 0.0]
    u[axis] = 1.0
    return u


# ---------------------------------------------------------------- matrices
def identity():
    return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


def transpose(A):
    return [[A[0][0], A[1][0], A[2][0]],
            [A[0][1], A[1][1], A[2][1]],
            [A[0][2], A[1][2], A[2][2]]]


def mat_mul(A, B):
    """A * B: rows 0, 1 left to right; row 2 right pair first."""
    A0, A1, A2 = A
    B0, B1, B2 = B
    r0 = [(A0[0] * B0[j] + A0[1] * B1[j]) + A0[2] * B2[j] for j in range(3)]
    r1 = [(A1[0] * B0[j] + A1[1] * B1[j]) + A1[2] * B2[j] for j in range(3)]
    r2 = [A2[0] * B0[j] + (A2[1] * B1[j] + A2[2] * B2[j]) for j in range(3)]
    return [r0, r1, r2]


def mat_vec(A, v):
    return [(A[0][0] * v[0] + A[0][1] * v[1]) + A[0][2] * v[2],
            (A[1][0] * v[0] + A[1][1] * v[1]) + A[1][2] * v[2],
            A[2][0] * v[0] + (A[2][1] * v[1] + A[2][2] * v[2])]


def matT_mat(A, B):
    """A^T * B: every row left to right."""
    return [[(A[0][i] * B[0][j] + A[1][i] * B[1][j]) + A[2][i] * B[2][j]
             for j in range(3)] for i in range(3)]


def matT_vec(A, v):
    return [(A[0][i] * v[0] + A[1][i] * v[1]) + A[2][i] * v[2] for i in range(3)]


def mat_mul_T(A, B):
    """A * B^T, as A * C with C = B^T."""
    return mat_mul(A, transpose(B))


def p_plus_Av(p, A, v):
    Av = mat_vec(A, v)
    return [p[0] + Av[0], p[1] + Av[1], p[2] + Av[2]]


# ---------------------------------------------------------------- 8.1
def rot(axis, deg):
    r = deg * RAD
    c = cos(r)
    s = sin(r)
    if axis == 0:
        return [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
    if axis == 1:
        return [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]


# ---------------------------------------------------------------- skeleton view
class Node:
    """Minimal node: parent (-1 for a root), is_end, offset [x,y,z], channels (ids)."""
    __slots__ = ("name", "parent", "is_end", "offset", "channels", "first_channel",
                 "children")

    def __init__(self, name, parent, is_end, offset, channels):
        self.name = name
        self.parent = parent
        self.is_end = bool(is_end)
        self.offset = [float(offset[0]), float(offset[1]), float(offset[2])]
        self.channels = list(channels)
        self.first_channel = 0
        self.children = []


class Skel:
    """Derived skeleton data of format 3."""

    def __init__(self, nodes):
        self.nodes = nodes
        c = 0
        for i, n in enumerate(nodes):
            n.first_channel = c
            c += len(n.channels)
            n.children = []
        for i, n in enumerate(nodes):
            if n.parent >= 0:
                nodes[n.parent].children.append(i)
        self.channel_count = c
        self.joints = [i for i, n in enumerate(nodes) if not n.is_end]
        self.layout_index = {j: k for k, j in enumerate(self.joints)}
        self.end_effectors = [i for i in self.joints
                              if all(nodes[ch].is_end for ch in nodes[i].children)]
        # position channels in channel order: (channel index, node, axis)
        self.position_channels = []
        for i, n in enumerate(nodes):
            for k, ch in enumerate(n.channels):
                if ch < 3:
                    self.position_channels.append((n.first_channel + k, i, ch))

    def chain_to(self, n):
        out = []
        while n >= 0:
            out.append(n)
            n = self.nodes[n].parent
        out.reverse()
        return out

    def rotation_channels(self, i):
        """[(channel index, axis)] of node i's rotation channels, channel order."""
        n = self.nodes[i]
        return [(n.first_channel + k, ch % 3) for k, ch in enumerate(n.channels) if ch >= 3]


def make_skel(obj):
    """Builds a Skel from part A's skeleton object (or a list of nodes)."""
    if isinstance(obj, Skel):
        return obj
    nodes_in = getattr(obj, "nodes", obj)
    nodes = []
    for n in nodes_in:
        def g(*names, default=None):
            for nm in names:
                if isinstance(n, dict) and nm in n:
                    return n[nm]
                if hasattr(n, nm):
                    return getattr(n, nm)
            return default
        parent = g("parent", default=-1)
        if parent is None:
            parent = -1
        nodes.append(Node(g("name", default=""), parent,
                          g("is_end_site", "is_end", "end_site", default=False),
                          g("offset"), g("channels", default=[])))
    return Skel(nodes)


# ---------------------------------------------------------------- 8.2 / 8.3
def local_rotation(skel, i, row):
    n = skel.nodes[i]
    R = identity()
    if n.is_end:
        return R
    fc = n.first_channel
    for k, ch in enumerate(n.channels):
        if ch >= 3:
            R = mat_mul(R, rot(ch - 3, row[fc + k]))
    return R


def local_translation(skel, i, row, rule):
    n = skel.nodes[i]
    t = [n.offset[0], n.offset[1], n.offset[2]]
    fc = n.first_channel
    for k, ch in enumerate(n.channels):
        if ch < 3:
            if rule == 0:
                t[ch] = row[fc + k]
            else:
                t[ch] = t[ch] + row[fc + k]
    return t


def world_transforms(skel, row, rule):
    """[(W, p)] for every node of one frame row (8.3)."""
    out = []
    for i, n in enumerate(skel.nodes):
        R = local_rotation(skel, i, row)
        t = local_translation(skel, i, row, rule)
        if n.parent < 0:
            out.append((R, t))
        else:
            Wp, pp = out[n.parent]
            out.append((mat_mul(Wp, R), p_plus_Av(pp, Wp, t)))
    return out


def node_position(skel, row, rule, node):
    """World position of one node (only its chain is evaluated)."""
    W = None
    p = None
    for i in skel.chain_to(node):
        R = local_rotation(skel, i, row)
        t = local_translation(skel, i, row, rule)
        if W is None:
            W, p = R, t
        else:
            W, p = mat_mul(W, R), p_plus_Av(p, W, t)
    return p
