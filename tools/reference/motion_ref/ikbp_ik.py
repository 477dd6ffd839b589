"""The IK prediction of IKBP: what both revisions share (format.md 10.5 steps 1, 2, 4) and
revision 1's analytic Jacobian (10.5 step 3); revision 2's is in ikbp_rev2.py (10.7).

API
  extrapolate(x1, x2, w) -> float       2.0 * x1 - x2 (w None, revision 1), else x1 + w * (x1 - x2)
  start_angles(mdl, angles, f) -> a      10.5 step 1 (10.7: with the weight mdl.w)
  pose(mdl, row, rule, a, Ws, ps, lo, hi)   10.5 step 2 for nodes lo..hi-1 into Ws, ps
  full_pose(mdl, row, rule, a) -> (Ws, ps)  10.5 step 2 of every node
  tip_error(mdl, tips_f, ps) -> e        e[3k + c] = tip_k(f)[c] - pos[tip_k][c]
  dls_step(J, dx, v, m, nv, lam) -> da   the damped least-squares step of 10.5
  predict_rev1(mdl, a, ps, tips_f, lam) -> [(theta, phi)] per chain variable (10.5 steps 3-5)
"""
from .libm import sin, cos, sqrt
from .kinematics import identity, p_plus_Av, local_translation
from .converted import rebuild


def extrapolate(x1, x2, w):
    if w is None:
        return 2.0 * x1 - x2
    return x1 + w * (x1 - x2)


def start_angles(mdl, angles, f):
    a = [list(x) for x in angles[f]]
    for jl, s in enumerate(mdl.specs):
        if s.kind == 0:
            for slot in (0, 1):
                x1 = angles[f - 1][jl][slot]
                a[jl][slot] = extrapolate(x1, angles[f - 2][jl][slot], mdl.w) if f >= 2 else x1
            a[jl][2] = angles[f - 1][jl][2]
    return a


def pose(mdl, row, rule, a, Ws, ps, lo, hi):
    skel = mdl.skel
    for i in range(lo, hi):
        n = skel.nodes[i]
        t = local_translation(skel, i, row, rule)
        if n.parent < 0:
            Wp = identity()
            pos = t
        else:
            Wp = Ws[n.parent]
            pos = p_plus_Av(ps[n.parent], Wp, t)
        ps[i] = pos
        Ws[i] = Wp if n.is_end else rebuild(mdl.spec_of[i], Wp, a[mdl.jl_of[i]])


def full_pose(mdl, row, rule, a):
    N = len(mdl.skel.nodes)
    Ws = [None] * N
    ps = [None] * N
    pose(mdl, row, rule, a, Ws, ps, 0, N)
    return Ws, ps


def tip_error(mdl, tips_f, ps):
    e = []
    for k, (tip, _) in enumerate(mdl.tips):
        for c in range(3):
            e.append(tips_f[k][c] - ps[tip][c])
    return e


def dls_step(J, dx, v, m, nv, lam):
    da = list(v)
    if m == 0 or nv == 0:
        return da
    e = [0.0] * m
    for i in range(m):
        s = dx[i]
        Ji = J[i]
        for j in range(nv):
            s = s - Ji[j] * v[j]
        e[i] = s
    A = [[0.0] * m for _ in range(m)]
    for i in range(m):
        Ji = J[i]
        for k in range(i + 1):
            Jk = J[k]
            s = 0.0
            for j in range(nv):
                s = s + Ji[j] * Jk[j]
            A[i][k] = s
        A[i][i] = A[i][i] + lam * lam
    for j in range(m):
        Aj = A[j]
        d = Aj[j]
        for k in range(j):
            d = d - Aj[k] * Aj[k]
        if not (d > 0.0):
            return da
        l = sqrt(d)
        Aj[j] = l
        for i in range(j + 1, m):
            Ai = A[i]
            s = Ai[j]
            for k in range(j):
                s = s - Ai[k] * Aj[k]
            Ai[j] = s / l
    z = list(e)
    for i in range(m):
        s = z[i]
        Ai = A[i]
        for k in range(i):
            s = s - Ai[k] * z[k]
        z[i] = s / Ai[i]
    for i in range(m - 1, -1, -1):
        s = z[i]
        for k in range(i + 1, m):
            s = s - A[k][i] * z[k]
        z[i] = s / A[i][i]
    for j in range(nv):
        s = 0.0
        for i in range(m):
            s = s + J[i][j] * z[i]
        da[j] = da[j] + s
    return da


def predict_rev1(mdl, a, ps, tips_f, lam):
    ntips = len(mdl.tips)
    m = 3 * ntips
    nv = 2 * len(mdl.vars)
    e = tip_error(mdl, tips_f, ps)
    J = [[0.0] * nv for _ in range(m)]
    for k in range(ntips):
        for v in mdl.tip_vars[k]:
            j = mdl.vars[v]
            s = mdl.spec_of[j]
            jl = mdl.jl_of[j]
            th = a[jl][0]
            ph = a[jl][1]
            r = s.link_len
            st = sin(th)
            ct = cos(th)
            sp = sin(ph)
            cp = cos(ph)
            p = s.pole
            r1 = J[3 * k + (p + 1) % 3]
            r2 = J[3 * k + (p + 2) % 3]
            r3 = J[3 * k + p]
            r1[2 * v] = (r * ct) * cp
            r1[2 * v + 1] = ((-r) * st) * sp
            r2[2 * v] = (r * ct) * sp
            r2[2 * v + 1] = (r * st) * cp
            r3[2 * v] = (-r) * st
            r3[2 * v + 1] = 0.0
    da = dls_step(J, e, [0.0] * nv, m, nv, lam)
    pred = []
    for v, j in enumerate(mdl.vars):
        jl = mdl.jl_of[j]
        pred.append((a[jl][0] + da[2 * v], a[jl][1] + da[2 * v + 1]))
    return pred
