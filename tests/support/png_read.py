"""A small PNG reader for the tests (8-bit RGB or RGBA, not interlaced: what cairo and
Chromium write), so that no imaging package is needed.

    read_png(path or bytes) -> (width, height, channels, rows)   rows: list of bytearray
    pixel(image, x, y) -> (r, g, b)
    stats(image) -> {"mean": ..., "stddev": ..., "non_background": fraction unlike the corner pixel}
"""
import struct
import zlib


def read_png(src):
    data = src if isinstance(src, (bytes, bytearray)) else open(src, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, head = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            head = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    width, height, depth, color, _, _, interlace = head
    if depth != 8 or color not in (2, 6) or interlace:
        raise ValueError(f"unsupported PNG: depth {depth}, color type {color}, interlace {interlace}")
    ch = 3 if color == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * ch
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - ch] if i >= ch else 0
            b = prev[i]
            c = prev[i - ch] if i >= ch else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, ch, rows


def pixel(image, x, y):
    _, _, ch, rows = image
    r = rows[y]
    return tuple(r[x * ch:x * ch + 3])


def stats(image):
    width, height, ch, rows = image
    bg = pixel(image, 0, 0)
    n = width * height
    total = total2 = other = 0
    for y in range(height):
        r = rows[y]
        for x in range(width):
            p = tuple(r[x * ch:x * ch + 3])
            v = sum(p) / 3
            total += v
            total2 += v * v
            other += p != bg
    mean = total / n
    return {"mean": mean, "stddev": max(total2 / n - mean * mean, 0) ** 0.5, "non_background": other / n}
