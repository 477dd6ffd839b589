"""IKBP (codec 2), lossy modes: format.md section 10."""
from types import SimpleNamespace

from .container import ByteReader, FormatError, crc32c, crc32c_doubles
from .range_coder import RangeDecoder
from .residual import model_array, decode_residual, bucket
from .libm import sin, cos, sqrt
from .numeric import exp2q
from .kinematics import identity, p_plus_Av, norm, normalized, local_translation, RAD
from .converted import (read_layout, rebuild, direction_angles, converted_to_rows)

K_POS, K_EULER, K_PSI, K_TIP, K_CHAIN, K_FREE = 0, 1, 2, 3, 4, 5
LIMIT = 1 << 52


class Track:
    __slots__ = ("kind", "where", "a", "b", "step", "derived_tip", "var")

    def __init__(self, kind, where, a, b=0):
        self.kind = kind
        self.where = where      # 'pos' (a = position index), 'ang' (a = layout idx, b = slot),
        self.a = a              # 'tip' (a = tip index, b = component)
        self.b = b
        self.step = 0.0
        self.derived_tip = -1   # psi track of a derived joint: its tip
        self.var = -1           # chain track: its chain variable


def get_model(stream):
    return stream.cached("ikbp_model", _build_model)


def _build_model(stream):
    skel = stream.skeleton
    r = ByteReader(stream.params)
    m = SimpleNamespace(skel=skel, specs=read_layout(r, skel))
    T = r.count("ikbp params: exponent count")
    exps = [r.i8() for _ in range(T)]
    if not stream.step > 0:
        raise FormatError("ikbp: step must be > 0")
    nodes = skel.nodes
    spec_of = {s.node: s for s in m.specs}
    jl_of = {s.node: k for k, s in enumerate(m.specs)}
    m.spec_of = spec_of
    m.jl_of = jl_of

    # tips (10.2)
    tips = []          # (tip node, last-link joint node)
    used_last = set()
    for e in skel.end_effectors:
        tip = e
        for ch in nodes[e].children:
            if nodes[ch].is_end and norm(nodes[ch].offset) > 0:
                tip = ch
                break
        if tip != e:
            last = e
        else:
            last = nodes[e].parent
            if last < 0:
                continue
        sp = spec_of[last]
        if sp.kind == 0 and sp.primary == tip and last not in used_last:
            tips.append((tip, last))
            used_last.add(last)
    m.tips = tips
    m.derived = {last: k for k, (tip, last) in enumerate(tips)}

    # chain variables
    is_var = set()
    for tip, _ in tips:
        path = skel.chain_to(tip)
        for i in range(len(path) - 1):
            sp = spec_of.get(path[i])
            if sp is not None and sp.kind == 0 and sp.primary == path[i + 1]:
                is_var.add(path[i])
    m.vars = [s.node for s in m.specs if s.node in is_var]     # layout order
    var_of = {n: v for v, n in enumerate(m.vars)}
    m.var_of = var_of
    m.tip_vars = []
    for tip, _ in tips:
        path = skel.chain_to(tip)
        lst = []
        for i in range(len(path) - 1):
            n = path[i]
            if n in var_of and spec_of[n].primary == path[i + 1]:
                lst.append(var_of[n])
        m.tip_vars.append(lst)

    # tracks (10.2)
    tracks = []
    for pi in range(len(skel.position_channels)):
        tracks.append(Track(K_POS, 'pos', pi))
    for jl, s in enumerate(m.specs):
        if s.kind == 1:
            for n in range(len(s.rot_channels)):
                tracks.append(Track(K_EULER, 'ang', jl, n))
    for k in range(len(tips)):
        for c in range(3):
            tracks.append(Track(K_TIP, 'tip', k, c))
    for jl, s in enumerate(m.specs):
        if s.kind == 0:
            if s.node not in m.derived:
                kind = K_CHAIN if s.node in var_of else K_FREE
                for slot in (0, 1):
                    t = Track(kind, 'ang', jl, slot)
                    if kind == K_CHAIN:
                        t.var = var_of[s.node]
                    tracks.append(t)
            t = Track(K_PSI, 'ang', jl, 2)
            if s.node in m.derived:
                t.derived_tip = m.derived[s.node]
            tracks.append(t)
    if T != len(tracks):
        raise FormatError("ikbp params: %d exponents for %d tracks" % (T, len(tracks)))

    # steps
    reach = [0.0] * len(nodes)
    for i in range(len(nodes) - 1, -1, -1):
        p = nodes[i].parent
        if p >= 0:
            reach[p] = max(reach[p], reach[i] + norm(nodes[i].offset))
    M = 0.0
    for i, n in enumerate(nodes):
        if n.parent < 0 and reach[i] > M:
            M = reach[i]
    ref = max(M * 0.5, 1e-9)
    step = stream.step
    for t, e in zip(tracks, exps):
        if t.kind in (K_POS, K_EULER):
            unit = step
        elif t.kind == K_TIP:
            unit = (step * RAD) * ref
        else:
            unit = step * RAD
        t.step = unit * exp2q(e)
    m.tracks = tracks
    m.tip_tracks = [t for t in tracks if t.kind == K_TIP]
    return m


# ---------------------------------------------------------------- damped least squares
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


# ---------------------------------------------------------------- chunk layout
def split_chunk(data):
    if len(data) < 4:
        raise FormatError("ikbp chunk: too short")
    r = ByteReader(data, 4)
    checksum = int.from_bytes(data[0:4], "little")
    T = r.count("ikbp chunk: tip stream size")
    tip_start = r.pos
    tip_end = tip_start + T
    r.pos = tip_end
    tip_crc = r.u32()
    if crc32c(data[4:tip_end]) != tip_crc:
        raise FormatError("ikbp chunk: tip stream CRC mismatch")
    return checksum, tip_start, tip_end, r.pos


def _position_row(skel, positions_f):
    row = [0.0] * skel.C
    for n, (ch, _, _) in enumerate(skel.position_channels):
        row[ch] = positions_f[n]
    return row


def _pred_linear(vals, f):
    if f == 0:
        return 0.0
    if f == 1:
        return vals[f - 1]
    return 2.0 * vals[f - 1] - vals[f - 2]


def decode_converted(stream, chunk_index):
    """Decodes one segment to its converted values: (angles, positions, tips, F)."""
    mdl = get_model(stream)
    skel = mdl.skel
    specs = mdl.specs
    entry = stream.chunks[chunk_index]
    F = entry.frames
    data = stream.chunk_bytes(chunk_index)
    checksum, ts, te, ms = split_chunk(data)
    rc_tip = RangeDecoder(data, ts, te)
    rc_main = RangeDecoder(data, ms)
    models = model_array(6, 6, 6)
    J_n = len(specs)
    P = len(skel.position_channels)
    ntips = len(mdl.tips)
    angles = [[[0.0, 0.0, 0.0] for _ in range(J_n)] for _ in range(F)]
    positions = [[0.0] * P for _ in range(F)]
    tips = [[[0.0, 0.0, 0.0] for _ in range(ntips)] for _ in range(F)]
    tracks = mdl.tracks
    vals = [[0.0] * F for _ in tracks]
    b_prev = [0] * len(tracks)
    lam = stream.lam
    nodes = skel.nodes

    def place(j, f):
        row = _position_row(skel, positions[f])
        w = identity()
        p = None
        for n in skel.chain_to(j):
            t = local_translation(skel, n, row, stream.position_rule)
            if p is None:
                p = t
            else:
                p = p_plus_Av(p, w, t)
            if n == j:
                break
            w = rebuild(mdl.spec_of[n], w, angles[f][mdl.jl_of[n]])
        return p, w

    def ik_prediction(f):
        a = [list(x) for x in angles[f]]
        for jl, s in enumerate(specs):
            if s.kind == 0:
                if f >= 2:
                    a[jl][0] = 2.0 * angles[f - 1][jl][0] - angles[f - 2][jl][0]
                    a[jl][1] = 2.0 * angles[f - 1][jl][1] - angles[f - 2][jl][1]
                else:
                    a[jl][0] = angles[f - 1][jl][0]
                    a[jl][1] = angles[f - 1][jl][1]
                a[jl][2] = angles[f - 1][jl][2]
        row = _position_row(skel, positions[f])
        I = identity()
        Ws = [None] * len(nodes)
        ps = [None] * len(nodes)
        for i, n in enumerate(nodes):
            t = local_translation(skel, i, row, stream.position_rule)
            if n.parent < 0:
                Wp = I
                pos = t
            else:
                Wp = Ws[n.parent]
                pos = p_plus_Av(ps[n.parent], Wp, t)
            ps[i] = pos
            if n.is_end:
                Ws[i] = Wp
            else:
                Ws[i] = rebuild(mdl.spec_of[i], Wp, a[mdl.jl_of[i]])
        m = 3 * ntips
        nv = 2 * len(mdl.vars)
        e = [0.0] * m
        for k, (tip, _) in enumerate(mdl.tips):
            for c in range(3):
                e[3 * k + c] = tips[f][k][c] - ps[tip][c]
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

    for f in range(F):
        b_left_main = 0
        b_left_tip = 0
        ik = None
        for i, tr in enumerate(tracks):
            if tr.derived_tip >= 0:
                jl = tr.a
                s = specs[jl]
                if f > 0:
                    angles[f][jl][0] = angles[f - 1][jl][0]
                    angles[f][jl][1] = angles[f - 1][jl][1]
                p, _ = place(s.node, f)
                tp = tips[f][tr.derived_tip]
                d = [tp[0] - p[0], tp[1] - p[1], tp[2] - p[2]]
                if norm(d) > 0:
                    th, ph = direction_angles(normalized(d), s.pole, angles[f][jl][1])
                    angles[f][jl][0] = th
                    angles[f][jl][1] = ph
            kind = tr.kind
            v = vals[i]
            if kind == K_CHAIN:
                if f == 0:
                    pred = 0.0
                else:
                    if ik is None:
                        ik = ik_prediction(f)
                    pred = ik[tr.var][tr.b]
            elif kind == K_PSI:
                pred = 0.0 if f == 0 else v[f - 1]
            else:
                pred = _pred_linear(v, f)
            if kind == K_TIP:
                rc = rc_tip
                r = decode_residual(rc, models[kind][b_prev[i]][b_left_tip])
            else:
                rc = rc_main
                r = decode_residual(rc, models[kind][b_prev[i]][b_left_main])
            if r > LIMIT or r < -LIMIT:
                raise FormatError("ikbp: residual out of range")
            rc.check("(ikbp)")
            x = pred + float(r) * tr.step
            v[f] = x
            bp = bucket(r)
            b_prev[i] = bp
            if kind == K_TIP:
                b_left_tip = bp
                tips[f][tr.a][tr.b] = x
            else:
                b_left_main = bp
                if tr.where == 'pos':
                    positions[f][tr.a] = x
                else:
                    angles[f][tr.a][tr.b] = x
    crcA = crc32c_doubles([x for fr in angles for jt in fr for x in jt])
    crcP = crc32c_doubles([x for fr in positions for x in fr])
    if (crcA ^ ((crcP * 0x9E3779B1) & 0xFFFFFFFF)) != checksum:
        raise FormatError("stream offset %d: ikbp value checksum mismatch"
                          % stream.chunks[chunk_index].offset)
    return angles, positions, tips, F


def decode_segment(stream, chunk_index):
    mdl = get_model(stream)
    angles, positions, tips, F = decode_converted(stream, chunk_index)
    return converted_to_rows(mdl.skel, mdl.specs, angles, positions, F)


def decode_tips(stream, chunk_index):
    """10.6: the tip positions of one segment from the chunk head alone."""
    mdl = get_model(stream)
    entry = stream.chunks[chunk_index]
    F = entry.frames
    data = stream.chunk_bytes(chunk_index)
    _, ts, te, _ = split_chunk(data)
    rc = RangeDecoder(data, ts, te)
    models = model_array(6, 6, 6)
    tt = mdl.tip_tracks
    vals = [[0.0] * F for _ in tt]
    b_prev = [0] * len(tt)
    out = [[[0.0, 0.0, 0.0] for _ in mdl.tips] for _ in range(F)]
    for f in range(F):
        b_left = 0
        for i, tr in enumerate(tt):
            pred = _pred_linear(vals[i], f)
            r = decode_residual(rc, models[K_TIP][b_prev[i]][b_left])
            if r > LIMIT or r < -LIMIT:
                raise FormatError("ikbp: residual out of range")
            rc.check("(ikbp tips)")
            x = pred + float(r) * tr.step
            vals[i][f] = x
            b_prev[i] = bucket(r)
            b_left = b_prev[i]
            out[f][tr.a][tr.b] = x
    return out


def trajectory(stream, node, first, last):
    mdl = get_model(stream)
    k = None
    for i, (tip, _) in enumerate(mdl.tips):
        if tip == node:
            k = i
            break
    if k is None:
        return None
    out = []
    for ci, e in enumerate(stream.chunks):
        if e.level != 0:
            continue
        a, b = e.first_frame, e.first_frame + e.frames - 1
        if b < first or a > last:
            continue
        tp = decode_tips(stream, ci)
        for f in range(max(a, first), min(b, last) + 1):
            x = tp[f - a][k]
            out.append((x[0], x[1], x[2]))
    return out
