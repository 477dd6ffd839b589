"""Residuals (format.md section 6).

API
  class ResidualModel()                 a fresh residual model (zero, sign, length[1..63], high[2..64][0..2])
  decode_residual(rc: RangeDecoder, m: ResidualModel) -> int   signed residual
  bucket(r: int) -> int                 min(bit length of |r|, 5)
  model_array(*dims) -> nested lists of fresh ResidualModel, e.g. model_array(3, 6, 6)[cls][b_prev][b_left]
"""

ZERO = 0
SIGN = 1
LEN0 = 2 - 1          # length[n] at LEN0 + n, n = 1..63  -> 2..64
HIGH0 = 65            # high[n][k] at HIGH0 + (n - 2) * 3 + k
NPROB = HIGH0 + 63 * 3


class ResidualModel:
    __slots__ = ("p",)

    def __init__(self):
        self.p = [2048] * NPROB


def decode_residual(rc, m):
    p = m.p
    if rc.bit(p, ZERO) == 0:
        return 0
    negative = rc.bit(p, SIGN) == 1
    n = 1
    while n < 64 and rc.bit(p, LEN0 + n) == 1:
        n += 1
    mag = 1
    rest = n - 1
    if rest >= 1:
        base = HIGH0 + (n - 2) * 3
        b1 = rc.bit(p, base)
        mag = (mag << 1) | b1
        rest -= 1
        if rest >= 1:
            b2 = rc.bit(p, base + 1 + b1)
            mag = (mag << 1) | b2
            rest -= 1
    if rest > 32:
        mag = (mag << (rest - 32)) | rc.direct(rest - 32)
        rest = 32
    if rest > 0:
        mag = (mag << rest) | rc.direct(rest)
    r = -mag if negative else mag
    # 64-bit two's complement (only matters for n = 64, mag = 2^63..2^64-1)
    r &= 0xFFFFFFFFFFFFFFFF
    if r >= 1 << 63:
        r -= 1 << 64
    return r


def bucket(r):
    a = r if r >= 0 else -r
    n = a.bit_length()
    return n if n < 5 else 5


def model_array(*dims):
    if not dims:
        return ResidualModel()
    return [model_array(*dims[1:]) for _ in range(dims[0])]
