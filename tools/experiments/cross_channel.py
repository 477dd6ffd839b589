#!/usr/bin/python3
"""How much could prediction from other channels save in lossless mode?

For each moving channel of a clip (values parsed as printed), the residual of
the better of last-value and linear prediction; then a least-squares predictor
of that residual from residuals the decoder already has in the same frame (the
K channels coded just before it, K = 3: mostly the same joint's other axes) and
from its own previous residual. Fitted on the first half of the frames and
measured on the second (an encoder could send the coefficients; this is the
optimistic side of what it would gain). For a Laplacian residual the coded size
changes by log2 of the ratio of mean absolute residuals, which is what this
prints, in bits per value, averaged over the moving channels.

  /usr/bin/python3 tools/experiments/cross_channel.py FILE.bvh... [--neighbours K]
"""
import argparse

import numpy as np


def frames_of(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        lines = f.read().split("\n")
    at = next(i for i, line in enumerate(lines) if line.strip().lower().startswith("frame time"))
    return np.array([[float(x) for x in line.split()] for line in lines[at + 1:] if line.strip()])


def bits_saved(values, neighbours):
    moving = values[:, values.std(axis=0) > 1e-3]
    last = moving[2:] - moving[1:-1]
    linear = moving[2:] - 2 * moving[1:-1] + moving[:-2]
    better_last = np.abs(last).mean(axis=0) < np.abs(linear).mean(axis=0)
    r = np.where(better_last[None, :], last, linear)
    half = len(r) // 2
    previous = np.vstack([np.zeros((1, r.shape[1])), r[:-1]])
    saved = []
    for c in range(r.shape[1]):
        cols = [r[:, max(0, c - neighbours):c], previous[:, [c]], np.ones((len(r), 1))]
        a = np.hstack(cols)
        coef, *_ = np.linalg.lstsq(a[:half], r[:half, c], rcond=None)
        before = np.abs(r[half:, c]).mean() + 1e-12
        after = np.abs(r[half:, c] - a[half:] @ coef).mean() + 1e-12
        saved.append(np.log2(before / after))
    return np.array(saved), moving.shape[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--neighbours", type=int, default=3)
    args = ap.parse_args()
    print("clip,moving_channels,mean_bits_saved_per_value,median")
    for path in args.files:
        saved, n = bits_saved(frames_of(path), args.neighbours)
        print(f"{path.split('/')[-1]},{n},{saved.mean():.3f},{np.median(saved):.3f}")


if __name__ == "__main__":
    main()
