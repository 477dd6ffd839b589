"""IKBP model revision 2 (format version 2): format.md 10.7, what differs from 10.1-10.6.

API
  read_prefix(r, skel, mdl)          the block's head: sets mdl.revision, .w, .w_tip,
                                     .fixed ({layout index: [3 values]})
  chain_end(skel, e, reach) -> node or None   the chain end replacing 10.2's tip (None: keep it)
  is_variable(mdl, node) -> bool     a swing-twist joint, not fixed (the path test is the caller's)
  predict(mdl, a, Ws, ps, row, rule, tips_f, lam) -> [[theta, phi, psi]] per chain variable
"""
import math

from .container import FormatError
from .ikbp_ik import pose, tip_error, dls_step
from .kinematics import norm

REVISION = 2
DELTA = 1e-7        # the finite-difference step of the Jacobian


def read_prefix(r, skel, mdl):
    at = r.pos
    rev = r.u8()
    if rev != REVISION:
        raise FormatError("stream offset %d: ikbp params: revision %d" % (at, rev))
    mdl.revision = rev
    mdl.w = r.f64()
    mdl.w_tip = r.f64()
    if not (0.0 <= mdl.w <= 1.0 and 0.0 <= mdl.w_tip <= 1.0):
        raise FormatError("ikbp params: velocity weights outside 0..1")
    J = r.count("ikbp params: fixed flag count")
    if J != len(skel.joints):
        raise FormatError("ikbp params: %d fixed flags for %d joints" % (J, len(skel.joints)))
    flags = [r.u8() for _ in range(J)]
    mdl.fixed = {}
    for jl, fl in enumerate(flags):
        if fl:
            vals = [r.f64() for _ in range(3)]
            if not all(math.isfinite(v) for v in vals):
                raise FormatError("ikbp params: fixed value not finite")
            mdl.fixed[jl] = vals


def _subtree_end(skel, n):
    """The first node after n's subtree (nodes are in depth-first order)."""
    end = n + 1
    while end < len(skel.nodes) and n in skel.chain_to(end):
        end += 1
    return end


def _branches(skel, n):
    return len(skel.nodes[n].children) > 1


def chain_end(skel, e, reach):
    nodes = skel.nodes
    a = nodes[e].parent
    while a >= 0 and not _branches(skel, a):
        a = nodes[a].parent
    if a < 0 or nodes[a].parent < 0:
        return None
    if any(_branches(skel, k) for k in range(a + 1, _subtree_end(skel, a))):
        return None
    if not reach[a] < norm(nodes[a].offset):
        return None
    return a


def is_variable(mdl, node):
    return mdl.spec_of[node].kind == 0 and mdl.jl_of[node] not in mdl.fixed


def predict(mdl, a, Ws, ps, row, rule, tips_f, lam):
    skel = mdl.skel
    ntips = len(mdl.tips)
    m = 3 * ntips
    nv = 3 * len(mdl.vars)
    e = tip_error(mdl, tips_f, ps)
    J = [[0.0] * nv for _ in range(m)]
    for v, nj in enumerate(mdl.vars):
        jl = mdl.jl_of[nj]
        end = _subtree_end(skel, nj)
        inside = [k for k, (tip, _) in enumerate(mdl.tips) if nj <= tip < end]
        for c in range(3):
            a2 = list(a)
            a2[jl] = list(a[jl])
            a2[jl][c] = a[jl][c] + DELTA
            Ws2 = list(Ws)
            ps2 = list(ps)
            pose(mdl, row, rule, a2, Ws2, ps2, nj, end)
            for k in inside:
                tip = mdl.tips[k][0]
                for x in range(3):
                    J[3 * k + x][3 * v + c] = (ps2[tip][x] - ps[tip][x]) / DELTA
    da = dls_step(J, e, [0.0] * nv, m, nv, lam)
    pred = []
    for v, nj in enumerate(mdl.vars):
        jl = mdl.jl_of[nj]
        pred.append([a[jl][c] + da[3 * v + c] for c in range(3)])
    return pred
