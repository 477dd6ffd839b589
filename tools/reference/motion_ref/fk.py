"""Minimal forward kinematics (format.md 0 "Vectors and matrices", 8). Part B owns
kinematics.py (and may replace this module); the golden driver only needs world positions.

API (matrices: lists of 3 rows of 3 floats; vectors: lists of 3 floats)
  RAD, DEG, PI, TWO_PI                       constants of format 0
  IDENTITY() -> new identity matrix
  mul(A, B), mulv(A, v)                      A * B, A * v with the reference summation orders
  tmul(A, B), tmulv(A, v)                    A^T * B, A^T * v
  mul_t(A, B)                                A * B^T
  rot(axis, deg) -> matrix                   Rot(axis, deg) of 8.1
  local_transform(node, row, position_rule) -> (R, t)      8.2 (row: the frame's full channel row)
  world_transforms(skel, row, position_rule) -> (Ws, ps)   8.3, per node
  world_position(skel, row, position_rule, node) -> [x, y, z]
"""
import math

PI = float.fromhex("0x1.921fb54442d18p+1")
RAD = PI / 180.0
DEG = 180.0 / PI
TWO_PI = 2.0 * PI

_sin = math.sin
_cos = math.cos


def IDENTITY():
    return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


def mul(A, B):
    a0, a1, a2 = A
    b0, b1, b2 = B
    return [
        [(a0[0] * b0[j] + a0[1] * b1[j]) + a0[2] * b2[j] for j in range(3)],
        [(a1[0] * b0[j] + a1[1] * b1[j]) + a1[2] * b2[j] for j in range(3)],
        [a2[0] * b0[j] + (a2[1] * b1[j] + a2[2] * b2[j]) for j in range(3)],
    ]


def mulv(A, v):
    a0, a1, a2 = A
    return [(a0[0] * v[0] + a0[1] * v[1]) + a0[2] * v[2],
            (a1[0] * v[0] + a1[1] * v[1]) + a1[2] * v[2],
            a2[0] * v[0] + (a2[1] * v[1] + a2[2] * v[2])]


def tmul(A, B):
    return [[(A[0][i] * B[0][j] + A[1][i] * B[1][j]) + A[2][i] * B[2][j] for j in range(3)]
            for i in range(3)]


def tmulv(A, v):
    return [(A[0][i] * v[0] + A[1][i] * v[1]) + A[2][i] * v[2] for i in range(3)]


def transpose(A):
    return [[A[j][i] for j in range(3)] for i in range(3)]


def mul_t(A, B):
    return mul(A, transpose(B))


def rot(axis, deg):
    r = deg * RAD
    c = _cos(r)
    s = _sin(r)
    if axis == 0:
        return [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
    if axis == 1:
        return [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]


def local_transform(node, row, position_rule):
    R = IDENTITY()
    t = list(node.offset)
    c = node.first_channel
    for k, ch in enumerate(node.channels):
        v = row[c + k]
        if ch >= 3:
            R = mul(R, rot(ch - 3, v))
        elif position_rule == 0:
            t[ch] = v
        else:
            t[ch] = t[ch] + v
    return R, t


def world_transforms(skel, row, position_rule):
    Ws = []
    ps = []
    for n in skel.nodes:
        R, t = local_transform(n, row, position_rule)
        if n.parent < 0:
            Ws.append(R)
            ps.append(t)
        else:
            Wp = Ws[n.parent]
            pp = ps[n.parent]
            Ws.append(mul(Wp, R))
            wt = mulv(Wp, t)
            ps.append([pp[0] + wt[0], pp[1] + wt[1], pp[2] + wt[2]])
    return Ws, ps


def world_position(skel, row, position_rule, node):
    """World position of one node: only its chain is evaluated."""
    W = None
    p = None
    for n in skel.chain_to(node):
        nd = skel.nodes[n]
        R, t = local_transform(nd, row, position_rule)
        if W is None:
            W, p = R, t
        else:
            wt = mulv(W, t)
            p = [p[0] + wt[0], p[1] + wt[1], p[2] + wt[2]]
            W = mul(W, R)
    return p
