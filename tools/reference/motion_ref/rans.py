"""Coder 1: static-table interleaved rANS (format.md 15.2).

API
  class RansDecoder(data: bytes, start: int, contexts: int, limits=None)
      parses the coded data of a coder-1 chunk from data[start:] (tables, raw-bit section,
      word count, the four states); raises FormatError on any refusal of 15.2; limits[c]:
      the most symbols context c's table may have (default 30, the wavelet alphabet)
      .residual(context) -> int     the next residual (the alphabet of 15.2, escapes included)
      .symbol(context) -> int       the next symbol, as it is (15.4)
      .length_residual(context)     the next residual of the length alphabet (15.4)
      .bits(n) -> int               n raw bits, the first read being bit 0
      .finish()                     the end checks of 15.2 (states, words, raw bits)
"""
from .container import ByteReader, FormatError

PRECISION = 4096            # frequencies sum to 2^12
STATE_LOW = 1 << 16         # states live in [2^16, 2^32)
MAX_SYMBOLS = 30            # 0, +-1 .. +-14, escape
ESCAPE = 29
DIRECT = 14                 # magnitudes coded as symbols


class _Table:
    """One context's frequencies, and start_s of each symbol."""
    __slots__ = ("freq", "start")

    def __init__(self, freq):
        self.freq = freq
        self.start = []
        s = 0
        for f in freq:
            self.start.append(s)
            s += f

    def symbol(self, slot):
        for s in range(len(self.freq) - 1, -1, -1):
            if self.freq[s] and self.start[s] <= slot:
                return s
        raise FormatError("rans: no symbol for slot %d" % slot)


def _read_table(r, limit):
    """n and the frequencies of one table (the varints after `context`)."""
    at = r.pos
    n = r.varint()
    if not 1 <= n <= limit:
        raise FormatError("chunk offset %d: rans table: symbol count %d" % (at, n))
    freq = []
    while len(freq) < n:
        at = r.pos
        v = r.varint()
        if v > PRECISION:
            raise FormatError("chunk offset %d: rans table: frequency %d" % (at, v))
        if v:
            freq.append(v)
            continue
        z = r.varint()
        if len(freq) + z + 1 > n - 1:
            raise FormatError("chunk offset %d: rans table: zero run reaches the last symbol" % at)
        freq.extend([0] * (z + 1))
    if sum(freq) != PRECISION:
        raise FormatError("chunk offset %d: rans table: frequencies sum to %d" % (at, sum(freq)))
    return _Table(freq)


class RansDecoder:
    def __init__(self, data, start, contexts, limits=None):
        r = ByteReader(data, start)
        at = r.pos
        T = r.varint()
        if T > contexts:
            raise FormatError("chunk offset %d: rans: %d tables for %d contexts" % (at, T, contexts))
        self.tables = [None] * contexts
        last = -1
        for _ in range(T):
            at = r.pos
            c = r.varint()
            if c >= contexts or c <= last:
                raise FormatError("chunk offset %d: rans: context %d out of order" % (at, c))
            self.tables[c] = _read_table(r, limits[c] if limits else MAX_SYMBOLS)
            last = c
        R = r.count("chunk offset %d: rans: raw-bit section longer than the chunk" % r.pos)
        self.raw = r.take(R)
        self.raw_pos = 0                       # in bits
        at = r.pos
        W = r.varint()
        if W > r.left() // 2:
            raise FormatError("chunk offset %d: rans: %d words, more than the chunk holds" % (at, W))
        if 16 + 2 * W > r.left():
            raise FormatError("chunk offset %d: rans: states and words truncated" % at)
        self.states = []
        for _ in range(4):
            at = r.pos
            x = r.u32()
            if x < STATE_LOW:
                raise FormatError("chunk offset %d: rans: state below 2^16" % at)
            self.states.append(x)
        self.words = [r.u16() for _ in range(W)]
        self.word_pos = 0
        self.count = 0                         # symbols decoded so far

    def symbol(self, context):
        t = self.tables[context]
        if t is None:
            raise FormatError("rans: symbol in context %d, which has no table" % context)
        lane = self.count & 3
        self.count += 1
        x = self.states[lane]
        slot = x % PRECISION
        s = t.symbol(slot)
        x = t.freq[s] * (x // PRECISION) + slot - t.start[s]
        if x < STATE_LOW:
            if self.word_pos >= len(self.words):
                raise FormatError("rans: words exhausted")
            x = (x << 16) | self.words[self.word_pos]
            self.word_pos += 1
        self.states[lane] = x
        return s

    def bits(self, n):
        """n raw bits, the first read being the value's bit 0."""
        if self.raw_pos + n > 8 * len(self.raw):
            raise FormatError("rans: raw bits exhausted")
        v = 0
        for k in range(n):
            p = self.raw_pos + k
            v |= ((self.raw[p >> 3] >> (p & 7)) & 1) << k
        self.raw_pos += n
        return v

    def residual(self, context):
        s = self.symbol(context)
        if s != ESCAPE:
            return (s + 1) // 2 if s & 1 else -(s // 2)
        n = self.bits(6)
        if not 1 <= n <= 62:
            raise FormatError("rans: escape length %d" % n)
        v = (1 << (n - 1)) | self.bits(n - 1)
        mag = v + DIRECT
        return -mag if self.bits(1) else mag

    def length_residual(self, context):
        n = self.symbol(context)
        if n == 0:
            return 0
        mag = (1 << (n - 1)) | self.bits(n - 1)
        return -mag if self.bits(1) else mag

    def finish(self):
        if any(x != STATE_LOW for x in self.states):
            raise FormatError("rans: final states are not 2^16")
        if self.word_pos != len(self.words):
            raise FormatError("rans: %d words left" % (len(self.words) - self.word_pos))
        if (self.raw_pos + 7) // 8 != len(self.raw):
            raise FormatError("rans: raw bytes left")
        if self.raw_pos & 7 and self.raw[-1] >> (self.raw_pos & 7):
            raise FormatError("rans: unused raw bits are not zero")
