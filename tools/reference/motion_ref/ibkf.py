"""IBKF lossy (format.md 12): key frames + PCHIP.

API
  parse_params(stream) -> dict {'C', 'steps', 'classes'}
  decode_segment(stream, chunk_index) -> rows   F lists of C floats; checks the value checksum
  pchip_slopes(xs, ys) -> list ; pchip_eval(t, a, b, ya, yb, da, db) -> float
"""
from .container import FormatError
from .range_coder import RangeDecoder
from .residual import decode_residual, bucket, model_array
from .channels import (channel_classes, read_channel_count, read_steps, chunk_head,
                       check_values, decode_quantised_row)


def parse_params(stream):
    return stream.cached("ibkf", _build_params)


def _build_params(stream):
    r, C = read_channel_count(stream)
    return {"C": C, "classes": channel_classes(stream.skeleton), "steps": read_steps(r, stream, C)}


def _sign(v):
    return 1 if v > 0 else (-1 if v < 0 else 0)


def _interior(hb, db, ha, dA):
    if _sign(db) == 0 or _sign(db) != _sign(dA):
        return 0.0
    w1 = 2.0 * ha + hb
    w2 = ha + 2.0 * hb
    return (w1 + w2) / (w1 / db + w2 / dA)


def _end(h0, d0, h1, d1):
    e = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
    if _sign(e) != _sign(d0):
        return 0.0
    if _sign(d0) != _sign(d1) and abs(e) > abs(3.0 * d0):
        return 3.0 * d0
    return e


def pchip_slopes(xs, ys):
    n = len(xs)
    if n == 1:
        return [0.0]
    delta = [(ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]) for k in range(n - 1)]
    if n == 2:
        return [delta[0], delta[0]]
    d = [0.0] * n
    d[0] = _end(xs[1] - xs[0], delta[0], xs[2] - xs[1], delta[1])
    d[n - 1] = _end(xs[n - 1] - xs[n - 2], delta[n - 2], xs[n - 2] - xs[n - 3], delta[n - 3])
    for i in range(1, n - 1):
        d[i] = _interior(xs[i] - xs[i - 1], delta[i - 1], xs[i + 1] - xs[i], delta[i])
    return d


def pchip_eval(t, a, b, ya, yb, da, db):
    h = float(b) - float(a)
    s = (float(t) - float(a)) / h
    u = 1.0 - s
    h01 = (s * s) * (3.0 - 2.0 * s)
    h10 = (s * u) * u
    h11 = -((s * s) * u)
    return (ya + (yb - ya) * h01) + h * (da * h10 + db * h11)


def decode_segment(stream, chunk_index):
    e, data, crc = chunk_head(stream, chunk_index)
    p = parse_params(stream)
    C, classes, steps = p["C"], p["classes"], p["steps"]
    F = e.frames
    rc = RangeDecoder(data, 4)
    gap = model_array(6)
    value = model_array(3, 6, 6)
    keys = [0]
    b = 0
    while keys[-1] < F - 1:
        k = keys[-1]
        g = decode_residual(rc, gap[b])
        rc.check()
        if not 0 <= g <= F - 2 - k:
            raise FormatError("stream offset %d: bad key gap" % e.offset)
        keys.append(k + g + 1)
        b = bucket(g)
    qprev = [0] * C
    bprev = [0] * C
    kv = [decode_quantised_row(rc, value, classes, steps, qprev, bprev, e)
          for _ in keys]   # per key, C values
    rows = [[0.0] * C for _ in range(F)]
    for ki, k in enumerate(keys):
        rows[k] = list(kv[ki])
    xs = [float(k) for k in keys]
    for c in range(C):
        ys = [kv[ki][c] for ki in range(len(keys))]
        d = pchip_slopes(xs, ys)
        for ki in range(len(keys) - 1):
            a, bb = keys[ki], keys[ki + 1]
            for t in range(a + 1, bb):
                rows[t][c] = pchip_eval(t, a, bb, ys[ki], ys[ki + 1], d[ki], d[ki + 1])
    check_values(rows, crc, e)
    return rows
