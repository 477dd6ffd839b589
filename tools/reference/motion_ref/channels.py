"""The channel coder (format.md 7): SPBLF in every mode, and every lossless (mode 0) stream.

API
  parse_params(stream) -> dict   {'C', 'steps' (modes 1,2), 'classes', 'triples'} (cached in stream.cache)
  channel_classes(skel) -> list  0 root position, 1 other position, 2 rotation
  rotation_triples(skel) -> list of (channels[3], axes[3])
  decode_segment(stream, chunk_index) -> rows   F lists of C floats; checks the value checksum
Shared with IBKF (12):
  read_channel_count(stream) -> (reader, C) ; read_steps(r, stream, C) -> steps   params fields
  chunk_head(stream, chunk_index) -> (entry, data, value checksum)
  check_values(rows, checksum, entry)            FormatError on a value checksum mismatch
  decode_quantised_row(rc, value, classes, steps, qprev, bprev, entry) -> row   one row of 7.1
"""
import math

from .container import ByteReader, FormatError, crc32c_doubles
from .range_coder import RangeDecoder, new_models
from .residual import ResidualModel, decode_residual, bucket, model_array
from .numeric import c_llround, exp2q, POW10, wrap_near
from .libm import atan2
from .kinematics import (DEG, dot, cross, unit, mat_mul, mat_vec, matT_mat, mat_mul_T, rot,
                         euler_matrix)
from .converted import euler

L58 = 1 << 58
L58_10 = L58 // 10
L60 = 1 << 60

STATS = None   # debugging: set to a list to collect the plans of each lossless chunk


def channel_classes(skel):
    out = []
    for c in range(skel.C):
        node = skel.nodes[skel.channel_node[c]]
        if skel.channel_ids[c] >= 3:
            out.append(2)
        elif node.parent < 0:
            out.append(0)
        else:
            out.append(1)
    return out


def rotation_triples(skel):
    out = []
    for n in skel.nodes:
        rc = [n.first_channel + k for k, ch in enumerate(n.channels) if ch >= 3]
        if len(rc) == 3:
            axes = [skel.channel_ids[c] - 3 for c in rc]
            if len(set(axes)) == 3:
                out.append((rc, axes))
    return out


def read_channel_count(stream):
    """A reader over the params after their channel count C, and C (= the skeleton's)."""
    r = ByteReader(stream.params)
    C = r.varint()
    if C != stream.skeleton.C:
        raise FormatError("params: channel count %d != skeleton's %d" % (C, stream.skeleton.C))
    return r, C


def read_steps(r, stream, C):
    if not stream.step > 0:
        raise FormatError("params: step must be > 0")
    exps = [r.i8() for _ in range(C)]
    return [stream.step * exp2q(e) for e in exps]


def parse_params(stream):
    return stream.cached("channels", _build_params)


def _build_params(stream):
    skel = stream.skeleton
    r, C = read_channel_count(stream)
    p = {"C": C, "classes": channel_classes(skel), "triples": rotation_triples(skel)}
    if stream.mode != 0:
        p["steps"] = read_steps(r, stream, C)
    return p


def chunk_head(stream, chunk_index):
    e = stream.chunks[chunk_index]
    data = stream.chunk_bytes(chunk_index)
    if len(data) < 4:
        raise FormatError("stream offset %d: chunk too short" % e.offset)
    return e, data, int.from_bytes(data[0:4], "little")


def check_values(rows, crc, e):
    if crc32c_doubles([v for row in rows for v in row]) != crc:
        raise FormatError("stream offset %d: value checksum mismatch" % e.offset)


def decode_segment(stream, chunk_index):
    e, data, crc = chunk_head(stream, chunk_index)
    p = parse_params(stream)
    F = e.frames
    if stream.mode == 0:
        rows = _decode_lossless(stream, p, data, F, e)
    else:
        rows = _decode_quantised(p, data, F, e)
    check_values(rows, crc, e)
    return rows


# ------------------------------------------------------------------ 7.1
_LIM52 = 1 << 52


def decode_quantised_row(rc, value, classes, steps, qprev, bprev, e):
    """One row of 7.1 (IBKF: one key row); updates qprev and bprev in place."""
    C = len(steps)
    bl = 0
    row = [0.0] * C
    for c in range(C):
        r = decode_residual(rc, value[classes[c]][bprev[c]][bl])
        rc.check()
        Q = qprev[c] + r
        if abs(r) > _LIM52 or abs(Q) > _LIM52:
            raise FormatError("stream offset %d: residual out of range" % e.offset)
        row[c] = float(Q) * steps[c]
        qprev[c] = Q
        bprev[c] = bl = bucket(r)
    return row


def _decode_quantised(p, data, F, e):
    C = p["C"]
    rc = RangeDecoder(data, 4)
    value = model_array(3, 6, 6)
    qprev = [0] * C
    bprev = [0] * C
    return [decode_quantised_row(rc, value, p["classes"], p["steps"], qprev, bprev, e)
            for _ in range(F)]


# ------------------------------------------------------------------ 7.2
def _hist_value(v, k):
    if not math.isfinite(v):
        return 0
    x = v * POW10[k]
    if not math.fabs(x) < 2.8e17:
        return 0
    return c_llround(x)


def _rescale(n, frm, to):
    if to >= frm:
        for _ in range(to - frm):
            if n > L58_10:
                return L58
            if n < -L58_10:
                return -L58
            n *= 10
        return n
    div = 1
    for _ in range(frm - to):
        if div > L58_10:
            break
        div *= 10
    q = abs(n) // div
    if n < 0:
        q = -q
    rem = n - q * div
    if 2 * abs(rem) >= div:
        return q + (-1 if n < 0 else 1)
    return q


def _about(a, frm, to):
    u = unit(a)
    df = dot(u, frm)
    dt = dot(u, to)
    fr = [frm[i] - u[i] * df for i in range(3)]
    t = [to[i] - u[i] * dt for i in range(3)]
    return atan2(dot(u, cross(fr, t)), dot(fr, t)) * DEG


class _RotPredictor:
    """7.3 for one triple at one frame."""

    def __init__(self, chans, axes, row1, row2):
        self.chans = chans
        self.axes = axes
        e1 = [row1[c] for c in chans]
        e2 = [row2[c] for c in chans]
        R1 = euler_matrix(axes, e1)
        R2 = euler_matrix(axes, e2)
        self.T = mat_mul(mat_mul_T(R1, R2), R1)
        self.near = [2.0 * e1[k] - e2[k] for k in range(3)]

    def predict(self, k, row):
        i0, i1, i2 = self.axes
        T = self.T
        if k == 0:
            return euler(T, self.axes, self.near)[0]
        Mk = matT_mat(rot(i0, row[self.chans[0]]), T)
        if k == 1:
            p = _about(i1, unit(i2), mat_vec(Mk, unit(i2)))
            return wrap_near(p, self.near[1], 360.0)
        Nk = matT_mat(rot(i1, row[self.chans[1]]), Mk)
        o = (i2 + 1) % 3
        p = _about(i2, unit(o), mat_vec(Nk, unit(o)))
        return wrap_near(p, self.near[2], 360.0)


class _RangeSource:
    """The decisions of 7.2 from coder 0 (adaptive models)."""

    def __init__(self, data):
        self.rc = RangeDecoder(data, 4)
        self.value = model_array(3, 6, 6)
        self.scale_m = model_array(3)
        self.plan_scale_m = ResidualModel()
        self.exc_m = ResidualModel()
        self.plan_mode_m = new_models(1)
        self.plan_order_m = new_models(3)
        self.negz = new_models(3)

    def plan_mode(self):
        return self.rc.bit(self.plan_mode_m, 0)

    def plan_scale(self):
        return decode_residual(self.rc, self.plan_scale_m)

    def plan_order(self, i):
        return self.rc.bit(self.plan_order_m, i)

    def exceptions(self):
        return decode_residual(self.rc, self.exc_m)

    def word(self):
        return self.rc.direct(32)

    def scale(self, cls):
        return decode_residual(self.rc, self.scale_m[cls])

    def value_residual(self, cls, bprev, bl):
        return decode_residual(self.rc, self.value[cls][bprev][bl])

    def negative_zero(self, cls):
        return self.rc.bit(self.negz, cls)

    def check(self):
        self.rc.check()

    def finish(self):
        pass


# Coder 1's contexts for lossless chunks (format.md 15.4) and their symbol limits.
_PLAN_MODE, _PLAN_SCALE, _PLAN_ORDER, _EXCEPTIONS, _NEG_ZERO, _SCALE, _VALUE = 0, 1, 2, 5, 6, 9, 12
_CONTEXTS = 21
_LIMITS = [2 if c in (0, 2, 3, 4, 6, 7, 8) else 63 for c in range(_CONTEXTS)]


class _RansSource:
    """The decisions of 7.2 from coder 1 (format.md 15.4)."""

    def __init__(self, data):
        from .rans import RansDecoder
        self.d = RansDecoder(data, 4, _CONTEXTS, _LIMITS)

    def plan_mode(self):
        return self.d.symbol(_PLAN_MODE)

    def plan_scale(self):
        return self.d.length_residual(_PLAN_SCALE)

    def plan_order(self, i):
        return self.d.symbol(_PLAN_ORDER + i)

    def exceptions(self):
        return self.d.length_residual(_EXCEPTIONS)

    def word(self):
        return self.d.bits(32)

    def scale(self, cls):
        return self.d.length_residual(_SCALE + cls)

    def value_residual(self, cls, bprev, bl):
        g = 0 if bprev == 0 else (1 if bprev <= 3 else 2)
        return self.d.length_residual(_VALUE + 3 * cls + g)

    def negative_zero(self, cls):
        return self.d.symbol(_NEG_ZERO + cls)

    def check(self):
        pass

    def finish(self):
        self.d.finish()


def _decode_lossless(stream, p, data, F, e):
    C = p["C"]
    classes = p["classes"]
    src = _RansSource(data) if e.coder == 1 else _RangeSource(data)
    rc = src
    off = e.offset

    def bad(msg):
        raise FormatError("stream offset %d: %s" % (off, msg))

    triple_of = {}
    for t, (chans, axes) in enumerate(p["triples"]):
        for k, c in enumerate(chans):
            triple_of[c] = (t, k)

    # 1. plans
    modes = [0] * C
    scales = [0] * C
    orders = [0] * C
    prev_scale = 0
    for c in range(C):
        m = src.plan_mode()
        ds = src.plan_scale()
        rc.check()
        if not -64 <= ds <= 64:
            bad("plan scale step out of range")
        sc = prev_scale + ds
        if m == 0 and not 0 <= sc <= 22:
            bad("fixed scale out of range")
        if m == 1 and not 1 <= sc <= 17:
            bad("relative digits out of range")
        prev_scale = sc
        order = src.plan_order(0)
        if order == 1:
            order = 1 + src.plan_order(1)
        if order == 2 and c in triple_of:
            order = 2 + src.plan_order(2)
        modes[c], scales[c], orders[c] = m, sc, order
    rc.check()
    if STATS is not None:
        STATS.append(("plans", list(zip(modes, scales, orders))))

    # 2. exceptions
    X = src.exceptions()
    rc.check()
    if not (0 <= X <= F * C and X <= (len(data) - 4) // 8 + 1):
        bad("exception count out of range")
    exceptions = {}
    idx = -1
    for _ in range(X):
        g = src.exceptions()
        if g < 0:
            bad("negative exception gap")
        idx = idx + g + 1
        if idx >= F * C:
            bad("exception index out of range")
        hi = src.word()
        lo = src.word()
        rc.check()
        exceptions[idx] = _bits_to_double((hi << 32) | lo)

    # 3. values
    hist = [[] for _ in range(C)]        # newest first, (n, k)
    last_scale = [scales[c] if modes[c] == 0 else scales[c] - 1 for c in range(C)]
    bprev = [0] * C
    need_rot = set()
    for t, (chans, axes) in enumerate(p["triples"]):
        if any(orders[c] == 3 for c in chans):
            need_rot.add(t)
    rows = []
    lim53 = 1 << 53
    lim61 = 1 << 61
    for f in range(F):
        preds = {}
        if f >= 2:
            for t in need_rot:
                chans, axes = p["triples"][t]
                preds[t] = _RotPredictor(chans, axes, rows[f - 1], rows[f - 2])
        row = [0.0] * C
        bl = 0
        for c in range(C):
            ix = f * C + c
            h = hist[c]
            if ix in exceptions:
                v = exceptions[ix]
                row[c] = v
                h.insert(0, (_hist_value(v, last_scale[c]), last_scale[c]))
                del h[3:]
                continue
            cls = classes[c]
            if modes[c] == 0:
                k = scales[c]
            else:
                dk = src.scale(cls)
                rc.check()
                if not -64 <= dk <= 64:
                    bad("scale step out of range")
                k = last_scale[c] + dk
                if not 0 <= k <= 22:
                    bad("scale out of range")
            r = src.value_residual(cls, bprev[c], bl)
            rc.check()
            if abs(r) > lim61:
                bad("residual out of range")
            order = orders[c]
            if order == 3 and f >= 2:
                t, kk = triple_of[c]
                pred = _hist_value(preds[t].predict(kk, row), k)
            else:
                have = len(h)
                hs = [nn if kk == k else _rescale(nn, kk, k) for nn, kk in h]
                o = min(1 if order == 3 else order, have - 1)
                if o < 0:
                    pred = 0
                elif o == 0:
                    pred = hs[0]
                elif o == 1:
                    pred = 2 * hs[0] - hs[1]
                else:
                    pred = 3 * hs[0] - 3 * hs[1] + hs[2]
                if pred > L60:
                    pred = L60
                elif pred < -L60:
                    pred = -L60
            n = pred + r
            if not abs(n) < lim53:
                bad("value out of range")
            v = float(n) / POW10[k]
            if n == 0:
                if src.negative_zero(cls):
                    v = -0.0
                rc.check()
            row[c] = v
            bprev[c] = bl = bucket(r)
            h.insert(0, (n, k))
            del h[3:]
            last_scale[c] = k
        rows.append(row)
    src.finish()
    return rows


def _bits_to_double(b):
    import struct
    return struct.unpack("<d", struct.pack("<Q", b))[0]
