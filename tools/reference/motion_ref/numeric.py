"""Small exact helpers shared by the codecs (format.md 0).

API
  c_round(x) -> float        C round(): halves away from zero, keeps the sign of zero
  c_llround(x) -> int        C llround()
  exp2q(e) -> float          exp2(e / 4.0) for integer e in -127..127, correctly rounded (table of format 0)
  POW10[k]                   10.0 ** k as exact doubles, k = 0..22
  wrap_near(x, near, period) -> float   x + period * round((near - x) / period): x moved by
                                        whole periods next to near (degrees: 360, radians: 2 pi)
"""
import math

_Q = (1.0, float.fromhex("0x1.306fe0a31b715p+0"), float.fromhex("0x1.6a09e667f3bcdp+0"),
      float.fromhex("0x1.ae89f995ad3adp+0"))

POW10 = [float(10 ** k) for k in range(23)]


def c_llround(x):
    t = math.trunc(x)
    f = x - t
    if f >= 0.5:
        t += 1
    elif f <= -0.5:
        t -= 1
    return t


def c_round(x):
    if not math.isfinite(x):
        return x
    if abs(x) >= 4503599627370496.0:
        return x
    return math.copysign(float(c_llround(x)), x)


def exp2q(e):
    return math.ldexp(_Q[e % 4], e // 4)


def wrap_near(x, near, period):
    return x + period * c_round((near - x) / period)
