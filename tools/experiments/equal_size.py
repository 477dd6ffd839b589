#!/usr/bin/python3
"""IKBP against SPBLF at equal coded size (issue 3's paper claim), from a
`motion bench rd` CSV that holds both codecs at several settings per clip.

For each clip, each codec's (bytes, error) points form a curve, interpolated
linearly in log(bytes)-log(error). At three sizes spread (log-evenly) over the
range both curves cover, the two errors are compared; a clip counts for IKBP
when the geometric mean of its three ratios IKBP / SPBLF is below 1.

  /usr/bin/python3 tools/experiments/equal_size.py CSV [--error mean|max]

Prints the per-point and per-clip counts, the median ratio and the clips IKBP
loses, worst first.
"""
import argparse
import collections
import csv
import math
import statistics
import sys


def curves(path, error):
    """clip -> codec -> sorted [(bytes, error)]."""
    out = collections.defaultdict(lambda: collections.defaultdict(list))
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            e = float(r[f"{error}_position_error"])
            if e > 0:
                out[r["clip"]][r["codec"]].append((float(r["bytes"]), e))
    for by_codec in out.values():
        for points in by_codec.values():
            points.sort()
    return out


def error_at(points, size):
    """log-log interpolation of the curve at `size` (inside its range)."""
    for (b0, e0), (b1, e1) in zip(points, points[1:]):
        if b0 <= size <= b1 and b1 > b0:
            t = (math.log(size) - math.log(b0)) / (math.log(b1) - math.log(b0))
            return math.exp((1 - t) * math.log(e0) + t * math.log(e1))
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--error", choices=("mean", "max"), default="mean")
    ap.add_argument("--a", default="ikbp")
    ap.add_argument("--b", default="spblf")
    args = ap.parse_args()
    points = wins = clips = clip_wins = 0
    ratios, losers = [], []
    for clip, by_codec in sorted(curves(args.csv, args.error).items()):
        a, b = by_codec.get(args.a, []), by_codec.get(args.b, [])
        if len(a) < 2 or len(b) < 2:
            continue
        lo, hi = max(a[0][0], b[0][0]), min(a[-1][0], b[-1][0])
        if not lo < hi:
            continue
        logs = []
        for k in range(3):
            size = math.exp(math.log(lo) + (k + 0.5) / 3 * (math.log(hi) - math.log(lo)))
            ea, eb = error_at(a, size), error_at(b, size)
            if ea is None or eb is None:
                continue
            points += 1
            wins += ea < eb
            ratios.append(ea / eb)
            logs.append(math.log(ea / eb))
        if not logs:
            continue
        clips += 1
        g = math.exp(sum(logs) / len(logs))
        if g < 1:
            clip_wins += 1
        else:
            losers.append((g, clip))
    if not clips:
        sys.exit(f"{args.csv}: no clip with both {args.a} and {args.b} at two or more settings")
    print(f"{args.error} position error at equal size, {args.a} / {args.b}:")
    print(f"  points: {args.a} lower on {wins} of {points}; median ratio {statistics.median(ratios):.3f}")
    print(f"  clips:  {args.a} lower on {clip_wins} of {clips} ({100.0 * clip_wins / clips:.0f} %)")
    for g, clip in sorted(losers, reverse=True):
        print(f"  {args.a} higher on {clip}: ratio {g:.3f}")


if __name__ == "__main__":
    main()
