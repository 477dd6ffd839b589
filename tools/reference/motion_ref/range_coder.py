"""LZMA-style binary range decoder (format.md section 5).

API
  new_models(n) -> list[int]            n fresh bit models (every p0 = 2048)
  class RangeDecoder(data: bytes, start: int = 0, end: int = None)
      reads data[start:end] as one range-coder stream (5 bytes consumed at start)
      .bit(models: list, i: int) -> int   decode one bit with adaptive model models[i] (updated in place)
      .direct(count: int) -> int          `count` equiprobable bits, most significant first
      .overrun -> bool                    True once more bytes were consumed than the stream has
      .check(what="")                     raise FormatError if overrun
A "bit model" is simply a slot of a Python list of ints (the p0 value, 1..4095).
"""
from .container import FormatError


def new_models(n):
    return [2048] * n


class RangeDecoder:
    __slots__ = ("data", "pos", "end", "range", "code")

    def __init__(self, data, start=0, end=None):
        self.data = data
        self.pos = start
        self.end = len(data) if end is None else end
        self.range = 0xFFFFFFFF
        self.code = 0
        self._next()
        for _ in range(4):
            self.code = ((self.code << 8) | self._next()) & 0xFFFFFFFF

    def _next(self):
        p = self.pos
        self.pos = p + 1
        if p < self.end:
            return self.data[p]
        return 0

    @property
    def overrun(self):
        return self.pos > self.end

    def check(self, what=""):
        if self.pos > self.end:
            raise FormatError("stream offset %d: range coder stream truncated %s" % (self.end, what))

    def bit(self, models, i):
        p0 = models[i]
        bound = (self.range >> 12) * p0
        if self.code < bound:
            self.range = bound
            models[i] = p0 + ((4096 - p0) >> 5)
            bit = 0
        else:
            self.code -= bound
            self.range -= bound
            models[i] = p0 - (p0 >> 5)
            bit = 1
        while self.range < 0x1000000:
            self.range = (self.range << 8) & 0xFFFFFFFF
            self.code = ((self.code << 8) | self._next()) & 0xFFFFFFFF
        return bit

    def direct(self, count):
        v = 0
        for _ in range(count):
            self.range >>= 1
            if self.code >= self.range:
                self.code -= self.range
                v = (v << 1) | 1
            else:
                v <<= 1
            while self.range < 0x1000000:
                self.range = (self.range << 8) & 0xFFFFFFFF
                self.code = ((self.code << 8) | self._next()) & 0xFFFFFFFF
        return v
