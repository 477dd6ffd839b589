"""FKBC (codec 3) and DWT (codec 5), lossy: format.md section 11; coder-1 chunks 15.2; quality
layers 15.3 (layers.py: table, order, the sum of the layers)."""
import math
from types import SimpleNamespace

from .container import ByteReader, FormatError, crc32c_doubles
from .range_coder import RangeDecoder
from .residual import model_array, decode_residual, bucket
from .numeric import exp2q
from .kinematics import RAD
from .converted import read_layout, converted_to_rows
from .wavelet import Bands, inverse_level
from .rans import RansDecoder
from . import layers

LIMIT = 1 << 50
CONTEXTS = 12          # coder-1 contexts of a wavelet chunk (15.2): 4 classes x 3 groups


def get_params(stream):
    return stream.cached("progressive_params", _build_params)


def _build_params(stream):
    skel = stream.skeleton
    p = SimpleNamespace(skel=skel)
    r = ByteReader(stream.params)
    p.B = r.varint()
    p.N0 = r.varint()
    p.S0 = r.varint()
    K = stream.levels
    if p.B > 16 or K + p.B > 30:
        raise FormatError("progressive: bad base level")
    if p.S0 <= 0 or p.S0 % (1 << (K + p.B)) != 0:
        raise FormatError("progressive: bad original segment length")
    if -(-p.N0 // (1 << p.B)) != stream.frames or p.S0 // (1 << p.B) != stream.segment_frames:
        raise FormatError("progressive: geometry does not match the header")
    if stream.segment_frames == 0 or stream.segment_frames % (1 << K) != 0:
        raise FormatError("progressive: bad segment frames")
    if not stream.step > 0:
        raise FormatError("progressive: step must be > 0")
    p.Kp = K + p.B
    p.Sg = -(-stream.frames // stream.segment_frames)
    if len(stream.chunks) != stream.layers * (K + 1) * p.Sg:
        raise FormatError("progressive: chunk count")
    step = stream.step
    # tracks: (class, sample-domain step); and the maps from tracks to values
    p.tracks = []
    pos_ch = skel.position_channels
    if stream.codec == 3:
        p.specs = read_layout(r, skel)
        T = r.count("fkbc params: exponent count")
        exps = [r.i8() for _ in range(T)]
        p.flags = r.u8()
        p.shift = r.u8()
        if p.shift > 16:
            raise FormatError("fkbc params: ROI shift")
        nroi = r.count("fkbc params: ROI node count")
        p.roi_nodes = []
        for _ in range(nroi):
            v = r.varint()
            if v >= len(skel.nodes):
                raise FormatError("fkbc params: ROI node")
            p.roi_nodes.append(v)
        nr = r.count("fkbc params: ROI range count")
        p.ranges = []
        for _ in range(nr):
            a = r.varint()
            b = r.varint()
            if a >= p.N0 or b >= p.N0 or a > b:
                raise FormatError("fkbc params: ROI range")
            p.ranges.append((a, b))
        if r.left():
            raise FormatError("fkbc params: trailing bytes")
        # tracks: ('pos', i) / ('ang', jl, slot)
        p.targets = []
        pos_track = {}
        for i, (ch, node, axis) in enumerate(pos_ch):
            pos_track.setdefault(node, []).append(len(p.targets))
            p.targets.append(('pos', i, 0))
            p.tracks.append(0)
        rot_track = {}
        for jl, s in enumerate(p.specs):
            lst = []
            if s.kind == 1:
                for n in range(len(s.rot_channels)):
                    lst.append(len(p.targets))
                    p.targets.append(('ang', jl, n))
                    p.tracks.append(1)
            else:
                for n, cls in ((0, 2), (1, 2), (2, 3)):
                    lst.append(len(p.targets))
                    p.targets.append(('ang', jl, n))
                    p.tracks.append(cls)
            rot_track[s.node] = lst
        if T != len(p.tracks):
            raise FormatError("fkbc params: %d exponents for %d tracks" % (T, len(p.tracks)))
        p.steps = []
        for cls, e in zip(p.tracks, exps):
            if cls <= 1:
                p.steps.append(step * exp2q(e))
            else:
                p.steps.append((step * RAD) * exp2q(e))
        roi = set()
        for rn in p.roi_nodes:
            for k in skel.chain_to(rn):
                roi.update(pos_track.get(k, []))
                if not skel.nodes[k].is_end and k != rn:
                    roi.update(rot_track.get(k, []))
        p.roi_tracks = roi
    else:
        C = r.varint()
        if C != skel.C:
            raise FormatError("dwt params: channel count")
        exps = [r.i8() for _ in range(C)]
        if r.left():
            raise FormatError("dwt params: trailing bytes")
        ids = []
        for n in skel.nodes:
            ids.extend(n.channels)
        p.tracks = [0 if ch < 3 else 1 for ch in ids]
        p.steps = [step * exp2q(e) for e in exps]
        p.shift = 0
        p.ranges = []
        p.roi_tracks = set()
    return p


def _coef_steps(p, bands, track, seg_first, seg_last):
    """Per coefficient step of one track (11.3)."""
    q = p.steps[track]
    local = []
    for a, b in p.ranges:
        a2 = max(a, seg_first)
        b2 = min(b, seg_last)
        if a2 <= b2:
            local.append((a2 - seg_first, b2 - seg_first))
    is_roi_track = track in p.roi_tracks
    out = []
    for b in range(len(bands.sizes)):
        base = q / bands.gains[b]
        fine = math.ldexp(base, -p.shift)
        steps = []
        for k in range(bands.sizes[b]):
            roi = is_roi_track
            if not roi and local:
                lo, hi = bands.support(b, k)
                for a, bb in local:
                    if lo <= bb and hi >= a:
                        roi = True
                        break
            steps.append(fine if roi else base)
        out.append(steps)
    return out


class _Coder0:
    """11.4: the adaptive range coder, models m[class][prev][parent]."""

    def __init__(self, data):
        self.rc = RangeDecoder(data, 4)
        self.models = model_array(4, 6, 3)

    def residual(self, cls, prev, parent):
        return decode_residual(self.rc, self.models[cls][prev][parent])

    def refinement(self, cls, prev, parent, significant):
        """15.3: a value of a layer >= 1."""
        if significant:
            return decode_residual(self.rc, self.models[cls][0][2])
        return decode_residual(self.rc, self.models[cls][prev][min(parent, 1)])

    def check(self):
        self.rc.check("(progressive)")

    def finish(self):
        pass


class _Coder1:
    """15.2: static-table rANS, context 3 x class + g(prev), no parent."""
    GROUP = (0, 1, 1, 2, 2, 2)

    def __init__(self, data):
        self.dec = RansDecoder(data, 4, CONTEXTS)

    def residual(self, cls, prev, parent):
        return self.dec.residual(3 * cls + self.GROUP[prev])

    def refinement(self, cls, prev, parent, significant):
        """15.3: a value of a layer >= 1."""
        return self.dec.residual(3 * cls + (2 if significant else 0 if prev == 0 else 1))

    def check(self):
        pass

    def finish(self):
        self.dec.finish()


def _band_coder(coder, data):
    """The residual source of a chunk holding a band, by the chunk key's coder id (15.1)."""
    return _Coder1(data) if coder == 1 else _Coder0(data)


def _read_band(coder, bands, b, cls, d, earlier, layer):
    """One track's values d of band b in a chunk of `layer` (11.4; 15.3 for layer >= 1);
    earlier: the track's sum of its earlier layers' values times their steps."""
    st = bands.starts[b]
    sz = bands.sizes[b]
    if b >= 2:
        pst = bands.starts[b - 1]
        psz = bands.sizes[b - 1]
    prev = 0
    for k in range(sz):
        parent = 0 if b < 2 else min(bucket(d[pst + min(k // 2, psz - 1)]), 2)
        i = st + k
        if layer == 0:
            r = coder.residual(cls, prev, parent)
            v = d[i - 1] + r if b == 0 and k > 0 else r
            if r > LIMIT or r < -LIMIT or v > LIMIT or v < -LIMIT:
                raise FormatError("progressive: coefficient out of range")
        else:
            r = coder.refinement(cls, prev, parent, earlier[i] != 0)
            v = r
        coder.check()
        d[i] = v
        prev = bucket(r)


def decode_signals(stream, s, L, layer=None):
    """Level-L signals of every track of segment s, from layers 0..layer (15.3; None: all):
    list (track) of lists (frames)."""
    p = get_params(stream)
    K = stream.levels
    if L < 0 or L > K:
        raise FormatError("progressive: level %d out of range" % L)
    last = layers.decode_layer(stream, layer)
    seg_first = s * p.S0
    seg_last = min(p.N0, (s + 1) * p.S0) - 1
    n = seg_last - seg_first + 1
    bands = Bands(n, p.Kp)
    Ks = bands.Ks
    ntr = len(p.tracks)
    cum = [[0] * n for _ in range(ntr)]      # sum of the layers read so far, times their steps
    steps = [_coef_steps(p, bands, t, seg_first, seg_last) for t in range(ntr)]
    B = p.B
    signal = None
    for j in range(last + 1):
        R = stream.layer_steps[j]
        c = [[0.0] * n for _ in range(ntr)]  # 11.5 from layers 0..j, once per layer
        vals = [[0] * n for _ in range(ntr)]   # this layer's values d_j
        for hl in range(K, L - 1, -1):
            ci = layers.chunk_index(stream, p.Sg, j, hl, s)
            entry = stream.chunks[ci]
            if (entry.level != hl or entry.layer != j
                    or entry.first_frame != s * stream.segment_frames):
                raise FormatError("progressive: chunk %d out of order" % ci)
            data = stream.chunk_bytes(ci)
            if len(data) < 4:
                raise FormatError("progressive: chunk too short")
            checksum = int.from_bytes(data[0:4], "little")
            tl = hl + B
            b = bands.band_of_level(tl, p.Kp)
            if b is not None:
                coder = _band_coder(entry.coder, data)
                st = bands.starts[b]
                sz = bands.sizes[b]
                for t in range(ntr):
                    d = vals[t]
                    _read_band(coder, bands, b, p.tracks[t], d, cum[t], j)
                    if j > 0 and any(x * R > LIMIT or x * R < -LIMIT for x in d[st:st + sz]):
                        raise FormatError("progressive: layer %d value out of range" % j)
                    layers.add_layer(cum[t], d, R, st, sz)
                    ct = c[t]
                    stp = steps[t][b]
                    for k in range(sz):
                        ct[st + k] = float(cum[t][st + k]) * stp[k]
                coder.finish()
            # the signal at transform level tl
            if tl >= Ks:
                sstep = 1 << (tl - Ks)
                signal = [c[t][0:bands.sizes[0]:sstep] for t in range(ntr)]
            else:
                ln = -(-n // (1 << tl))
                for t in range(ntr):
                    inverse_level(c[t], ln)
                signal = [c[t][0:ln] for t in range(ntr)]
            crc = crc32c_doubles([x for sig in signal for x in sig])
            if crc != checksum:
                raise FormatError("stream offset %d: progressive value checksum mismatch (level "
                                  "%d, layer %d)" % (entry.offset, hl, j))
    return signal


def decode_level(stream, s, L, layer=None):
    p = get_params(stream)
    sig = decode_signals(stream, s, L, layer)
    F = len(sig[0]) if sig else 0
    skel = p.skel
    if stream.codec == 5:
        return [[sig[t][f] for t in range(len(sig))] for f in range(F)]
    P = len(skel.position_channels)
    angles = [[[0.0, 0.0, 0.0] for _ in p.specs] for _ in range(F)]
    positions = [[0.0] * P for _ in range(F)]
    for t, (w, a, b) in enumerate(p.targets):
        x = sig[t]
        if w == 'pos':
            for f in range(F):
                positions[f][a] = x[f]
        else:
            for f in range(F):
                angles[f][a][b] = x[f]
    return converted_to_rows(skel, p.specs, angles, positions, F)
