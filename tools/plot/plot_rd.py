#!/usr/bin/env python3
"""Rate-distortion curves from `motion bench rd` CSV: `motion bench plot CSV OUT.png`.

One column of panels per clip: mean position error (top) and mean angle error
(bottom) against bits per angle, one curve per codec and mode (the paper's
Figures 7 and 8). Uses python3-matplotlib (installed by scripts/setup).
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"ikbp": "o-", "fkbc": "s-", "spblf": "^-", "ibkf": "d-", "dwt": "v-"}


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_rd.py CSV OUT.png\n")
        return 2
    with open(argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.stderr.write("plot_rd.py: %s has no rows\n" % argv[1])
        return 1
    for need in ("clip", "codec", "mode", "bits_per_angle", "mean_position_error", "mean_angle_error"):
        if need not in rows[0]:
            sys.stderr.write("plot_rd.py: %s has no column '%s' (is it `motion bench rd` output?)\n" % (argv[1], need))
            return 1
    curves = defaultdict(list)
    clips = []
    for r in rows:
        if r["clip"] not in clips:
            clips.append(r["clip"])
        curves[(r["clip"], r["codec"], r["mode"])].append(
            (float(r["bits_per_angle"]), float(r["mean_position_error"]), float(r["mean_angle_error"])))
    fig, axes = plt.subplots(2, len(clips), figsize=(4.2 * len(clips), 7.5), squeeze=False)
    for col, clip in enumerate(clips):
        top, bottom = axes[0][col], axes[1][col]
        for (c, codec, mode), pts in sorted(curves.items()):
            if c != clip:
                continue
            pts.sort()
            label = codec if mode == "step" else "%s (%s)" % (codec, mode)
            style = STYLE.get(codec, "x-")
            top.plot([p[0] for p in pts], [p[1] for p in pts], style, label=label, markersize=4)
            bottom.plot([p[0] for p in pts], [p[2] for p in pts], style, label=label, markersize=4)
        top.set_title(clip, fontsize=9)
        for ax, what in ((top, "mean position error (file units)"), (bottom, "mean angle error (degrees)")):
            ax.set_yscale("log")
            ax.set_xlabel("bits per angle")
            ax.grid(True, which="both", alpha=0.3)
            if col == 0:
                ax.set_ylabel(what)
        top.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
