"""Vectors, matrices and forward kinematics: format.md section 0 ("Vectors and matrices",
the summation orders) and section 8. The one home of these operations in motion_ref.

Matrices are lists of 3 rows (lists of 3 floats), acting on column vectors; vectors are
lists (or tuples) of 3 floats. Every summation follows the order format.md section 0
prescribes (Eigen's). `skel` is a container.Skeleton, `row` a frame's full channel row,
`rule` the header's position rule (0 replace, 1 add to the offset).

API
  PI, RAD, DEG, TWO_PI                          constants of format 0
  dot(a, b), sq(a), norm(a), normalized(a), cross(a, b), unit(axis)
  identity(), transpose(A)
  mat_mul(A, B), mat_vec(A, v)                  A * B, A * v
  matT_mat(A, B), matT_vec(A, v)                A^T * B, A^T * v
  mat_mul_T(A, B)                               A * B^T
  p_plus_Av(p, A, v)                            p + A * v
  rot(axis, deg)                                Rot(axis, deg) of 8.1
  euler_matrix(axes, degs)                      ((I * Rot(a0)) * Rot(a1)) * ... in the given order
  local_rotation(skel, i, row), local_translation(skel, i, row, rule)     8.2
  world_transforms(skel, row, rule) -> [(W, p)] per node                  8.3
  node_position(skel, row, rule, node) -> [x, y, z]   world position, only its chain evaluated
"""
from .libm import sin, cos, sqrt

PI = float.fromhex("0x1.921fb54442d18p+1")
RAD = PI / 180.0
DEG = 180.0 / PI
TWO_PI = 2.0 * PI
assert RAD == float.fromhex("0x1.1df46a2529d39p-6")
assert DEG == float.fromhex("0x1.ca5dc1a63c1f8p+5")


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


def euler_matrix(axes, degs):
    """Identity times Rot(axes[k], degs[k]) for k = 0, 1, ..., left to right."""
    R = identity()
    for axis, deg in zip(axes, degs):
        R = mat_mul(R, rot(axis, deg))
    return R


# ---------------------------------------------------------------- 8.2 / 8.3
def local_rotation(skel, i, row):
    n = skel.nodes[i]
    fc = n.first_channel
    rc = [(ch - 3, row[fc + k]) for k, ch in enumerate(n.channels) if ch >= 3]
    return euler_matrix([a for a, _ in rc], [v for _, v in rc])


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
