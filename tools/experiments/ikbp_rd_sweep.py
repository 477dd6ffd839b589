#!/usr/bin/python3
"""Rate-distortion sweep of IKBP's correction (issue 21): lambda, the velocity weight and the
tip predictor, per clip, bytes against mean and max position error, compared at equal error.

    /usr/bin/python3 tools/experiments/ikbp_rd_sweep.py CLIP... [--motion build/bin/motion]
        [--out build/ikbp_rd] [--steps 0.1,0.2,0.5,1,2] [--lambdas 0.01,0.05,0.2,1]
        [--velocities 0.5,0.8,1] [--tip-velocities 0,1]

Configurations: revision 1 at its default lambda (today's codec, the reference), SPBLF, and
revision 2 at every (lambda x skeleton height, velocity weight, tip velocity weight) of the
grid. Each is encoded in step mode at every --steps; bytes and the encoder's reported mean and
max position error go to OUT/rd.csv. For each clip and configuration the curve
log(bytes)-log(error) is interpolated at the reference's errors where both cover them; the
geometric mean of bytes / reference bytes over those points is the configuration's size at
equal error (OUT/equal_error.csv, one row per clip, configuration and error kind; below 1 is
smaller than today). OUT/equal_error.png plots, per clip, bytes against mean error for the
reference, SPBLF and the best revision-2 configuration. Nothing from the clips is written
into the repository; the small aggregate tables may be.
"""
import argparse
import collections
import csv
import json
import math
import os
import subprocess
import sys


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("ikbp_rd_sweep.py: %s failed: %s" % (" ".join(cmd), p.stderr.strip()))
    return p.stdout


def encode(exe, clip, out, args):
    rep = json.loads(run([exe, "encode", clip, out] + args))
    return rep


def skeleton_height(exe, clip):
    """The vertical extent of frame 0's world positions (the codec's skeleton height)."""
    ys = [float(line.split(",")[3]) for line in run([exe, "positions", clip, "--to", "0"]).splitlines()[1:]]
    return max(ys) - min(ys)


def interpolate(points, error):
    """log-log interpolation of bytes at `error` on a curve of (error, bytes), or None outside it."""
    pts = sorted(points)
    for (e0, b0), (e1, b1) in zip(pts, pts[1:]):
        if e0 <= error <= e1 and e1 > e0:
            t = (math.log(error) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp((1 - t) * math.log(b0) + t * math.log(b1))
    return None


def equal_error_ratio(curve, reference):
    """Geometric mean of curve bytes / reference bytes at the reference's errors both cover."""
    logs = []
    for e, b in reference:
        other = interpolate(curve, e)
        if other is not None and e > 0:
            logs.append(math.log(other / b))
    return (math.exp(sum(logs) / len(logs)), len(logs)) if logs else (None, 0)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clips", nargs="+")
    ap.add_argument("--motion", default=os.path.join(root, "build", "bin", "motion"))
    ap.add_argument("--out", default=os.path.join(root, "build", "ikbp_rd"))
    ap.add_argument("--steps", default="0.1,0.2,0.5,1,2")
    ap.add_argument("--lambdas", default="0.01,0.05,0.2,1")
    ap.add_argument("--velocities", default="0.5,0.8,1")
    ap.add_argument("--tip-velocities", default="0,1")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    steps = [float(s) for s in a.steps.split(",")]
    stream = os.path.join(a.out, "x.mot")
    rows = []
    for clip in a.clips:
        name = os.path.basename(os.path.dirname(clip)) + "/" + os.path.basename(clip)
        height = skeleton_height(a.motion, clip)
        configs = [("ikbp r1", ["--codec", "ikbp"], "", "", ""), ("spblf", ["--codec", "spblf"], "", "", "")]
        for lam in a.lambdas.split(","):
            for w in a.velocities.split(","):
                for tw in a.tip_velocities.split(","):
                    configs.append(("ikbp r2 l=%s w=%s tw=%s" % (lam, w, tw),
                                    ["--codec", "ikbp", "--ikbp-revision", "2", "--lambda",
                                     repr(float(lam) * height), "--ik-velocity", w, "--ik-tip-velocity", tw],
                                    lam, w, tw))
        for label, args, lam, w, tw in configs:
            for step in steps:
                rep = encode(a.motion, clip, stream, args + ["--step", repr(step)])
                rows.append({"clip": name, "config": label, "lambda_fraction": lam, "velocity": w,
                             "tip_velocity": tw, "step": step, "bytes": rep["bytes"],
                             "mean_position_error": rep["mean_position_error"],
                             "max_position_error": rep["max_position_error"]})
                print(",".join(str(v) for v in rows[-1].values()))
                sys.stdout.flush()
    with open(os.path.join(a.out, "rd.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    curves = collections.defaultdict(lambda: collections.defaultdict(lambda: {"mean": [], "max": []}))
    for r in rows:
        for kind in ("mean", "max"):
            curves[r["clip"]][r["config"]][kind].append((r[kind + "_position_error"], r["bytes"]))
    summary = []
    for clip, by_config in curves.items():
        for config, c in by_config.items():
            for kind in ("mean", "max"):
                ratio, n = equal_error_ratio(c[kind], by_config["ikbp r1"][kind])
                summary.append({"clip": clip, "config": config, "error": kind,
                                "bytes_vs_r1_at_equal_error": "" if ratio is None else "%.4f" % ratio, "points": n})
    with open(os.path.join(a.out, "equal_error.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(summary[0].keys()))
        w.writeheader()
        w.writerows(summary)
    plot(curves, summary, os.path.join(a.out, "equal_error.png"))


def plot(curves, summary, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib: no plot")
        return
    clips = sorted(curves)
    fig, axes = plt.subplots(1, len(clips), figsize=(5 * len(clips), 4), squeeze=False)
    for ax, clip in zip(axes[0], clips):
        ranked = [s for s in summary if s["clip"] == clip and s["error"] == "mean" and
                  s["config"].startswith("ikbp r2") and s["bytes_vs_r1_at_equal_error"]]
        ranked.sort(key=lambda s: float(s["bytes_vs_r1_at_equal_error"]))
        shown = ["ikbp r1", "spblf"] + [s["config"] for s in ranked[:1]]
        for config in shown:
            pts = sorted(curves[clip][config]["mean"])
            ax.loglog([e for e, _ in pts], [b for _, b in pts], marker="o", label=config)
        ax.set_title(clip)
        ax.set_xlabel("mean position error")
        ax.set_ylabel("bytes")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=90)


if __name__ == "__main__":
    main()
