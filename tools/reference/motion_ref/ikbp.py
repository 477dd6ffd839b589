"""IKBP (codec 2), lossy modes: format.md section 10 (revision 2, 10.7: with ikbp_rev2.py)."""
from types import SimpleNamespace

from .container import ByteReader, FormatError, crc32c, crc32c_doubles
from .range_coder import RangeDecoder
from .residual import model_array, decode_residual, bucket
from .numeric import exp2q
from .kinematics import identity, p_plus_Av, norm, normalized, local_translation, RAD
from .converted import (read_layout, rebuild, direction_angles, converted_to_rows)
from .ikbp_ik import extrapolate, start_angles, full_pose, predict_rev1
from . import ikbp_rev2

K_POS, K_EULER, K_PSI, K_TIP, K_CHAIN, K_FREE = 0, 1, 2, 3, 4, 5
LIMIT = 1 << 52


class Track:
    __slots__ = ("kind", "where", "a", "b", "step", "derived_tip", "var", "fixed", "w")

    def __init__(self, kind, where, a, b=0):
        self.kind = kind
        self.where = where      # 'pos' (a = position index), 'ang' (a = layout idx, b = slot),
        self.a = a              # 'tip' (a = tip index, b = component)
        self.b = b
        self.step = 0.0
        self.derived_tip = -1   # psi track of a derived joint: its tip
        self.var = -1           # predicted by IK (chain track; 10.7 also psi): its chain variable
        self.fixed = None       # 10.7: a fixed joint's value, the prediction at every frame
        self.w = None           # 10.7: velocity weight of the linear predictor (None: 2 x1 - x2)


def get_model(stream):
    return stream.cached("ikbp_model", _build_model)


def _reach(skel):
    """10.2: reach[n], the longest chain of OFFSET lengths below n."""
    nodes = skel.nodes
    reach = [0.0] * len(nodes)
    for i in range(len(nodes) - 1, -1, -1):
        p = nodes[i].parent
        if p >= 0:
            reach[p] = max(reach[p], reach[i] + norm(nodes[i].offset))
    return reach


def _tip_of(skel, e):
    """10.2: end effector e's tip candidate, and its last-link joint (None: e has no tip)."""
    nodes = skel.nodes
    tip = e
    for ch in nodes[e].children:
        if nodes[ch].is_end and norm(nodes[ch].offset) > 0:
            tip = ch
            break
    last = e if tip != e else nodes[e].parent
    return None if last < 0 else (tip, last)


def _tips(m, reach):
    """10.2 (10.7: chain ends); [(tip node, last-link joint node)]."""
    skel = m.skel
    tips = []
    used_last = set()
    for e in skel.end_effectors:
        cand = _tip_of(skel, e)
        if m.revision == 2:
            end = ikbp_rev2.chain_end(skel, e, reach)
            if end is not None:
                cand = (end, skel.nodes[end].parent)
        if cand is None:
            continue
        tip, last = cand
        sp = m.spec_of[last]
        if sp.kind == 0 and sp.primary == tip and last not in used_last:
            tips.append((tip, last))
            used_last.add(last)
    return tips


def _chain_variables(m):
    """10.2 (10.7): chain variables (layout order) and per tip its variables, root first."""
    skel = m.skel
    per_tip = []
    for tip, _ in m.tips:
        path = skel.chain_to(tip)
        lst = []
        for i in range(len(path) - 1):
            n = path[i]
            sp = m.spec_of.get(n)
            if sp is None or sp.kind != 0:
                continue
            if m.revision == 2 and ikbp_rev2.is_variable(m, n):
                lst.append(n)
            elif m.revision == 1 and sp.primary == path[i + 1]:
                lst.append(n)
        per_tip.append(lst)
    on_path = set(n for lst in per_tip for n in lst)
    m.vars = [s.node for s in m.specs if s.node in on_path]
    m.var_of = {n: v for v, n in enumerate(m.vars)}
    m.tip_vars = [[m.var_of[n] for n in lst] for lst in per_tip]


def _build_model(stream):
    skel = stream.skeleton
    r = ByteReader(stream.params)
    m = SimpleNamespace(skel=skel, revision=1, w=None, w_tip=None, fixed={})
    if stream.version >= 2:
        ikbp_rev2.read_prefix(r, skel, m)
    m.specs = read_layout(r, skel)
    T = r.count("ikbp params: exponent count")
    exps = [r.i8() for _ in range(T)]
    if not stream.step > 0:
        raise FormatError("ikbp: step must be > 0")
    m.spec_of = {s.node: s for s in m.specs}
    m.jl_of = {s.node: k for k, s in enumerate(m.specs)}
    reach = _reach(skel)
    m.tips = _tips(m, reach)
    m.derived = {last: k for k, (tip, last) in enumerate(m.tips)}
    _chain_variables(m)
    m.tracks = _tracks(m)
    if T != len(m.tracks):
        raise FormatError("ikbp params: %d exponents for %d tracks" % (T, len(m.tracks)))
    _steps(m, stream.step, reach, exps)
    m.tip_tracks = [t for t in m.tracks if t.kind == K_TIP]
    return m


def _tracks(m):
    """10.2 (10.7): the tracks in coding order, with their predictor's inputs."""
    tracks = []
    for pi in range(len(m.skel.position_channels)):
        tracks.append(Track(K_POS, 'pos', pi))
    for jl, s in enumerate(m.specs):
        if s.kind == 1:
            for n in range(len(s.rot_channels)):
                tracks.append(Track(K_EULER, 'ang', jl, n))
    for k in range(len(m.tips)):
        for c in range(3):
            tracks.append(Track(K_TIP, 'tip', k, c))
    for jl, s in enumerate(m.specs):
        if s.kind == 0:
            var = m.var_of.get(s.node, -1)
            if s.node not in m.derived:
                kind = K_CHAIN if var >= 0 else K_FREE
                for slot in (0, 1):
                    t = Track(kind, 'ang', jl, slot)
                    t.var = var
                    tracks.append(t)
            t = Track(K_PSI, 'ang', jl, 2)
            if m.revision == 2:
                t.var = var
            if s.node in m.derived:
                t.derived_tip = m.derived[s.node]
            tracks.append(t)
    for t in tracks:
        if t.where == 'ang' and t.a in m.fixed:
            t.fixed = m.fixed[t.a][t.b]
        t.w = m.w_tip if t.kind == K_TIP else m.w
    return tracks


def _steps(m, step, reach, exps):
    M = 0.0
    for i, n in enumerate(m.skel.nodes):
        if n.parent < 0 and reach[i] > M:
            M = reach[i]
    ref = max(M * 0.5, 1e-9)
    for t, e in zip(m.tracks, exps):
        if t.kind in (K_POS, K_EULER):
            unit = step
        elif t.kind == K_TIP:
            unit = (step * RAD) * ref
        else:
            unit = step * RAD
        t.step = unit * exp2q(e)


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


def _pred_linear(vals, f, w):
    """10.4's 0.0, x1, 2.0 * x1 - x2 (10.7: x1 + w * (x1 - x2))."""
    if f == 0:
        return 0.0
    if f == 1:
        return vals[f - 1]
    return extrapolate(vals[f - 1], vals[f - 2], w)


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
    rule = stream.position_rule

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
        a = start_angles(mdl, angles, f)
        row = _position_row(skel, positions[f])
        Ws, ps = full_pose(mdl, row, rule, a)
        if mdl.revision == 2:
            return ikbp_rev2.predict(mdl, a, Ws, ps, row, rule, tips[f], lam)
        return predict_rev1(mdl, a, ps, tips[f], lam)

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
            if tr.fixed is not None:
                pred = tr.fixed
            elif tr.var >= 0 and f >= 1:
                if ik is None:
                    ik = ik_prediction(f)
                pred = ik[tr.var][tr.b]
            elif kind in (K_CHAIN, K_PSI):
                pred = 0.0 if f == 0 else v[f - 1]
            else:
                pred = _pred_linear(v, f, tr.w)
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
            pred = _pred_linear(vals[i], f, tr.w)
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
