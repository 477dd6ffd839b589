"""Converted angles (theta, phi, psi), format.md section 9; euler() (9.6) also serves 7.3."""
from .libm import sin, cos, atan2, hypot, sqrt, fabs
from .numeric import wrap_near
from .kinematics import (RAD, DEG, TWO_PI, dot, sq, norm, normalized, cross, unit,
                         identity, mat_mul, mat_vec, matT_mat, euler_matrix)


class JointSpec:
    __slots__ = ("node", "kind", "primary", "pole", "u0", "rot_axes", "rot_channels",
                 "link_len")

    def __init__(self, node, kind, primary, pole):
        self.node = node          # node index
        self.kind = kind          # 0 swing-twist, 1 Euler
        self.primary = primary    # primary child node index (swing-twist) or -1
        self.pole = pole
        self.u0 = None
        self.rot_axes = []
        self.rot_channels = []
        self.link_len = 0.0


def read_layout(reader, skel):
    """9.1 via a byte reader with .varint() and .u8(). Returns the list of JointSpec
    (layout order). `reader` is any object with varint()/u8() methods."""
    count = reader.varint()
    if count != len(skel.joints):
        raise ValueError("angle layout: joint count %d != %d" % (count, len(skel.joints)))
    specs = []
    for j in skel.joints:
        kind = reader.u8()
        primary = reader.varint() - 1
        pole = reader.u8()
        if kind > 1 or pole > 2:
            raise ValueError("angle layout: bad kind/pole")
        s = JointSpec(j, kind, primary, pole)
        rc = skel.rotation_channels(j)
        s.rot_channels = [c for c, _ in rc]
        s.rot_axes = [a for _, a in rc]
        if len(rc) > 3:
            raise ValueError("angle layout: more than 3 rotation channels")
        if kind == 0:
            if len(rc) != 3 or len(set(s.rot_axes)) != 3:
                raise ValueError("angle layout: swing-twist joint without 3 distinct axes")
            if primary not in skel.nodes[j].children:
                raise ValueError("angle layout: primary child not a child")
            off = skel.nodes[primary].offset
            if not (norm(off) > 0):
                raise ValueError("angle layout: zero link")
            s.u0 = normalized(off)
            s.link_len = norm(off)
        else:
            s.primary = -1
        specs.append(s)
    return specs


# ---------------------------------------------------------------- 9.2
def unwrap(x, prev):
    return wrap_near(x, prev, TWO_PI)


def link_direction(theta, phi, pole):
    st = sin(theta)
    d = [0.0, 0.0, 0.0]
    d[pole] = cos(theta)
    d[(pole + 1) % 3] = st * cos(phi)
    d[(pole + 2) % 3] = st * sin(phi)
    return normalized(d)


def direction_angles(d, pole, prev_phi):
    x = d[(pole + 1) % 3]
    y = d[(pole + 2) % 3]
    theta = atan2(hypot(x, y), d[pole])
    phi = unwrap(atan2(y, x), prev_phi)
    return theta, phi


# ---------------------------------------------------------------- 9.3
def _householder(v):
    f = 2.0 / sq(v)
    return [[(1.0 if i == j else 0.0) - (f * v[i]) * v[j] for j in range(3)]
            for i in range(3)]


def min_rotation(a, d):
    c = dot(a, d)
    ax = cross(a, d)
    if c >= 0.0:
        w, x, y, z = 1.0 + c, ax[0], ax[1], ax[2]
        s = sqrt((x * x + z * z) + (y * y + w * w))
        w, x, y, z = w / s, x / s, y / s, z / s
        tx = 2.0 * x
        ty = 2.0 * y
        tz = 2.0 * z
        twx = tx * w
        twy = ty * w
        twz = tz * w
        txx = tx * x
        txy = ty * x
        txz = tz * x
        tyy = ty * y
        tyz = tz * y
        tzz = tz * z
        return [[1.0 - (tyy + tzz), txy - twz, txz + twy],
                [txy + twz, 1.0 - (txx + tzz), tyz - twx],
                [txz - twy, tyz + twx, 1.0 - (txx + tyy)]]
    if norm(ax) < 1e-12:
        k = 0
        for i in (1, 2):
            if fabs(a[i]) < fabs(a[k]):
                k = i
        ax = normalized(cross(a, unit(k)))
    n = cross(d, ax)
    nd = dot(n, d)
    n = [n[0] - nd * d[0], n[1] - nd * d[1], n[2] - nd * d[2]]
    amd = [a[0] - d[0], a[1] - d[1], a[2] - d[2]]
    return mat_mul(_householder(n), _householder(amd))


# ---------------------------------------------------------------- 9.4
def twist(d, psi):
    sp = sin(psi)
    sa = [sp * d[0], sp * d[1], sp * d[2]]
    c = cos(psi)
    omc = 1.0 - c
    ca = [omc * d[0], omc * d[1], omc * d[2]]
    return [[ca[0] * d[0] + c, ca[0] * d[1] - sa[2], ca[0] * d[2] + sa[1]],
            [ca[0] * d[1] + sa[2], ca[1] * d[1] + c, ca[1] * d[2] - sa[0]],
            [ca[0] * d[2] - sa[1], ca[1] * d[2] + sa[0], ca[2] * d[2] + c]]


def rebuild(spec, Wp, angles):
    if spec.kind == 1:
        return mat_mul(Wp, euler_matrix(spec.rot_axes, angles))
    d = link_direction(angles[0], angles[1], spec.pole)
    S = min_rotation(mat_vec(Wp, spec.u0), d)
    return mat_mul(mat_mul(twist(d, angles[2]), S), Wp)


# ---------------------------------------------------------------- 9.6
def _wrap(x, n):
    return wrap_near(x, n, 360.0)


def euler(R, axes, near=None):
    i, j, k = axes
    s = 1.0 if j == (i + 1) % 3 else -1.0
    cb = hypot(R[i][i], R[i][j])
    b = atan2(s * R[i][k], cb)
    if cb >= 1e-14:
        a = atan2(-s * R[j][k], R[k][k])
    elif near is not None:
        a = near[0] * RAD
    else:
        a = 0.0
    ca = cos(a)
    sa = sin(a)
    c = atan2((s * ca) * R[j][i] + sa * R[k][i], ca * R[j][j] + (s * sa) * R[k][j])
    f0, f1, f2 = a * DEG, b * DEG, c * DEG
    if near is None:
        return [f0, f1, f2]
    n0, n1, n2 = near
    second = [_wrap(f0 + 180.0, n0), _wrap(180.0 - f1, n1), _wrap(f2 + 180.0, n2)]
    first = [_wrap(f0, n0), _wrap(f1, n1), _wrap(f2, n2)]

    def dist(v):
        d0 = v[0] - n0
        d1 = v[1] - n1
        d2 = v[2] - n2
        return (d0 * d0 + d1 * d1) + d2 * d2
    return second if dist(second) < dist(first) else first


# ---------------------------------------------------------------- 9.5
def converted_to_rows(skel, specs, angles, positions, F):
    """angles[f][jl] = [3 doubles] (jl = layout index), positions[f] = list of the
    position-channel values. Returns F rows of C doubles."""
    C = skel.C
    pos_ch = [c for c, _, _ in skel.position_channels]
    rows = []
    prev = None
    rebuilt = [None] * len(skel.nodes)
    I = identity()
    for f in range(F):
        row = [0.0] * C
        for jl, spec in enumerate(specs):
            node = skel.nodes[spec.node]
            Wp = I if node.parent < 0 else rebuilt[node.parent]
            W = rebuild(spec, Wp, angles[f][jl])
            rebuilt[spec.node] = W
            if spec.kind == 1:
                for n, ch in enumerate(spec.rot_channels):
                    row[ch] = angles[f][jl][n]
            else:
                near = None
                if prev is not None:
                    near = [prev[ch] for ch in spec.rot_channels]
                e = euler(matT_mat(Wp, W), spec.rot_axes, near)
                for n, ch in enumerate(spec.rot_channels):
                    row[ch] = e[n]
        for n, ch in enumerate(pos_ch):
            row[ch] = positions[f][n]
        rows.append(row)
        prev = row
    return rows
