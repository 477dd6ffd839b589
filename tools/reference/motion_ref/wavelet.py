"""CDF 9/7 lifting transform and band layout, format.md 11.2 and 11.3."""
import math

ALPHA = -1.586134342059924
BETA = -0.052980118572961
GAMMA = 0.882911075530934
DELTA = 0.443506852043971
KAPPA = 1.230174104914001
assert ALPHA == -float.fromhex("0x1.960ce67635b8dp+0")
assert BETA == -float.fromhex("0x1.b2035c937d7fbp-5")
assert GAMMA == float.fromhex("0x1.c40ceba55cf3cp-1")
assert DELTA == float.fromhex("0x1.c626a90452b46p-2")
assert KAPPA == float.fromhex("0x1.3aecb0acfde08p+0")


def _mirror(j, n):
    if j < 0:
        return -j
    if j >= n:
        return 2 * (n - 1) - j
    return j


def lift(x, n, first, c):
    for i in range(first, n, 2):
        x[i] = x[i] + c * (x[_mirror(i - 1, n)] + x[_mirror(i + 1, n)])


def forward_level(x, n):
    if n < 2:
        return
    lift(x, n, 1, ALPHA)
    lift(x, n, 0, BETA)
    lift(x, n, 1, GAMMA)
    lift(x, n, 0, DELTA)
    lows = (n + 1) // 2
    a = [x[2 * i] / KAPPA for i in range(lows)]
    d = [x[2 * i + 1] * KAPPA for i in range(n // 2)]
    x[0:n] = a + d


def inverse_level(x, n):
    if n < 2:
        return
    lows = (n + 1) // 2
    a = x[0:lows]
    d = x[lows:n]
    for i in range(lows):
        x[2 * i] = a[i] * KAPPA
    for i in range(n // 2):
        x[2 * i + 1] = d[i] / KAPPA
    lift(x, n, 0, -DELTA)
    lift(x, n, 1, -GAMMA)
    lift(x, n, 0, -BETA)
    lift(x, n, 1, -ALPHA)


def level_lengths(n, levels):
    out = []
    ln = n
    for _ in range(levels):
        if ln < 2:
            break
        out.append(ln)
        ln = (ln + 1) // 2
    return out


def inverse(x, n, levels):
    for ln in reversed(level_lengths(n, levels)):
        inverse_level(x, ln)


def forward(x, n, levels):
    for ln in level_lengths(n, levels):
        forward_level(x, ln)


def floor_log2(n):
    return n.bit_length() - 1 if n >= 1 else 0


class Bands:
    """Band layout of a segment of n frames with Ks levels (11.3)."""

    def __init__(self, n, stream_levels):
        self.n = n
        self.Ks = Ks = min(stream_levels, floor_log2(n))
        ln = n
        details = []
        for _ in range(Ks):
            details.append(ln // 2)
            ln = (ln + 1) // 2
        self.sizes = [ln] + list(reversed(details))   # approx, detail(Ks), ..., detail(1)
        self.starts = []
        s = 0
        for sz in self.sizes:
            self.starts.append(s)
            s += sz
        self.gains = []
        for b in range(len(self.sizes)):
            x = [0.0] * n
            x[self.starts[b] + self.sizes[b] // 2] = 1.0
            inverse(x, n, Ks)
            acc = 0.0
            for v in x:
                acc = acc + v * v
            self.gains.append(math.sqrt(acc))

    def band_of_level(self, l, stream_levels):
        """Band index held by the chunk of transform level l, or None."""
        if l == stream_levels:
            return 0
        if l < self.Ks:
            return self.Ks - l
        return None

    def support(self, b, k):
        n = self.n
        Ks = self.Ks
        if b == 0:
            centre = k * (1 << Ks)
            reach = 3 * ((1 << Ks) - 1)
        else:
            l = Ks - b + 1
            h = 1 << (l - 1)
            centre = (2 * k + 1) * h
            reach = 4 * h + 3 * (h - 1)
        return max(0, centre - reach), min(n - 1, centre + reach)
