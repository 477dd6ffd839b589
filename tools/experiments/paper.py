#!/usr/bin/python3
"""The paper's experiment (Li, Okuda and Takahashi 2008, section 6) rerun on real clips.

    /usr/bin/python3 tools/experiments/paper.py [--motion build/bin/motion] [--corpus ../shared/corpus] [--out docs/results]

Writes, into --out:
  paper_rd.csv / paper_rd.png      RD curves of all five codecs on the five clips (Figures 7 and 8), step mode
  paper_rd_maxerr.csv / .png       the same in max-error mode
  paper_chain.csv                  per-joint mean position error of the right arm at a matched rate (Tables 1-4)
  paper_speed.csv                  encode and decode time per frame at that rate (Table 6)
  paper_ablation_fk.csv            FKBC with and without FK compensation at a matched rate
  paper_ablation_roi.csv           FKBC with and without ROI at one step: constraint joints' max error, bytes
and prints the tables in Markdown. Needs the `motion` binary (bash scripts/setup) and the corpus.
"""
import argparse
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile

CLIPS = [  # (label, path under the corpus, target bits per angle for the matched-rate tables)
    ("walk", "bandai1/dataset-1_walk_normal_001.bvh", 2.0),
    ("dance", "bandai1/dataset-1_dance-short_normal_001.bvh", 2.0),
    ("throw (slash)", "bandai1/dataset-1_slash_normal_001.bvh", 2.0),
    ("kick", "bandai1/dataset-1_kick_normal_001.bvh", 2.0),
    ("cmu 01_01", "cmu/01_01.bvh", 1.0),
]
CODECS = ["ikbp", "fkbc", "spblf", "ibkf", "dwt"]
STEPS = [0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 4]
MAX_ERRORS = [0.03, 0.1, 0.3, 1]
ARMS = {  # the right arm, root side first, in each skeleton's names
    "bandai1": ["Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R", "Hand_R_end"],
    "cmu": ["RightShoulder", "RightArm", "RightForeArm", "RightHand", "RightFingerBase"],
}
CONSTRAINTS = {  # constraint joints for the ROI ablation: hands and feet, and feet alone
    "hands and feet": {"bandai1": ["Hand_L", "Hand_R", "Toes_L", "Toes_R"],
                       "cmu": ["LeftHand", "RightHand", "LeftToeBase", "RightToeBase"]},
    "feet": {"bandai1": ["Toes_L", "Toes_R"], "cmu": ["LeftToeBase", "RightToeBase"]},
}


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("paper.py: %s failed: %s" % (" ".join(cmd), p.stderr.strip()))
    return p.stdout


class Motion:
    def __init__(self, exe, tmp):
        self.exe, self.tmp = exe, tmp
        self.rotations = {}

    def encode(self, clip, codec, step, extra=()):
        out = os.path.join(self.tmp, "x.mot")
        rep = json.loads(run([self.exe, "encode", clip, out, "--codec", codec, "--step", repr(step)] + list(extra)))
        return rep, out

    def compare(self, clip, stream):
        back = os.path.join(self.tmp, "x.bvh")
        run([self.exe, "decode", stream, back])
        return json.loads(run([self.exe, "compare", clip, back]))

    def rotation_values(self, clip):
        if clip not in self.rotations:
            with open(clip) as f:
                text = f.read()
            head = text.split("MOTION")[0]
            rotations = sum(w.endswith("rotation") for w in head.split())
            frames = int(text.split("Frames:")[1].split()[0])
            self.rotations[clip] = rotations * frames
        return self.rotations[clip]

    def bits_per_angle(self, clip, rep):
        return 8.0 * rep["bytes"] / self.rotation_values(clip)

    def matched(self, clip, codec, target, extra=()):
        """The step (by bisection on its logarithm) whose stream has `target` bits per angle."""
        lo, hi = math.log(1e-4), math.log(100.0)
        best = None
        for _ in range(14):
            mid = 0.5 * (lo + hi)
            rep, _ = self.encode(clip, codec, math.exp(mid), extra)
            bpa = self.bits_per_angle(clip, rep)
            if best is None or abs(bpa - target) < abs(best[1] - target):
                best = (math.exp(mid), bpa)
            if abs(bpa - target) < 0.01 * target:
                break
            if bpa > target:
                lo = mid
            else:
                hi = mid
        return best


def markdown(rows, header):
    out = "| " + " | ".join(header) + " |\n|" + "---|" * len(header) + "\n"
    for r in rows:
        out += "| " + " | ".join(str(x) for x in r) + " |\n"
    return out


def main():
    ap = argparse.ArgumentParser()
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    ap.add_argument("--motion", default=os.path.join(root, "build", "bin", "motion"))
    ap.add_argument("--corpus", default=os.path.join(os.path.dirname(root), "shared", "corpus"))
    ap.add_argument("--out", default=os.path.join(root, "docs", "results"))
    ap.add_argument("--codecs", default=",".join(CODECS))
    a = ap.parse_args()
    codecs = a.codecs.split(",")
    os.makedirs(a.out, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="motion-paper-")
    m = Motion(a.motion, tmp)
    clips = [(label, os.path.join(a.corpus, rel), target, rel.split("/")[0]) for label, rel, target in CLIPS]

    # Figures 7 and 8: RD curves in step mode, and the same in max-error mode (each codec's
    # steps re-balanced by the encoder's search).
    def sweep(setting, values, name):
        rd = run([a.motion, "bench", "rd"] + [c[1] for c in clips] +
                 ["--codec", ",".join(codecs), setting, ",".join(str(v) for v in values)])
        rd_csv = os.path.join(a.out, name + ".csv")
        with open(rd_csv, "w") as f:
            f.write(rd)
        run([a.motion, "bench", "plot", rd_csv, os.path.join(a.out, name + ".png")])
        print("wrote", rd_csv, "and", name + ".png")

    sweep("--steps", STEPS, "paper_rd")
    sweep("--max-errors", MAX_ERRORS, "paper_rd_maxerr")

    # Tables 1-4 and 6: per-joint errors of the right arm and speed, at a matched rate.
    chain_rows, speed_rows = [], []
    for label, clip, target, kind in clips:
        for codec in codecs:
            step, bpa = m.matched(clip, codec, target)
            rep, stream = m.encode(clip, codec, step)
            cmp = m.compare(clip, stream)
            per = {j["joint"]: j["mean_position_error"] for j in cmp["per_joint"]}
            chain_rows.append([label, codec, "%.4g" % step, "%.3f" % bpa] +
                              ["%.4f" % per.get(j, float("nan")) for j in ARMS[kind]] +
                              ["%.4f" % cmp["mean_position_error"]])
            bench = list(csv.DictReader(io.StringIO(run([a.motion, "bench", "rd", clip, "--codec", codec,
                                                         "--steps", repr(step)]))))[0]
            speed_rows.append([label, codec, "%.3f" % bpa, "%.3f" % (1000.0 / float(bench["encode_fps"])),
                               "%.3f" % (1000.0 / float(bench["decode_fps"]))])
    with open(os.path.join(a.out, "paper_chain.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["clip", "codec", "step", "bits_per_angle", "joint1", "joint2", "joint3", "joint4", "joint5",
                    "mean_all"])
        w.writerows(chain_rows)
    with open(os.path.join(a.out, "paper_speed.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["clip", "codec", "bits_per_angle", "encode_ms_per_frame", "decode_ms_per_frame"])
        w.writerows(speed_rows)
    print("\n### Right arm, mean position error at a matched rate\n")
    print("Joints, root side first: Bandai " + ", ".join(ARMS["bandai1"]) + "; CMU " + ", ".join(ARMS["cmu"]) + ".\n")
    print(markdown(chain_rows, ["clip", "codec", "step", "bits/angle", "j1", "j2", "j3", "j4", "j5", "all joints"]))
    print("### Encode and decode time per frame\n")
    print(markdown(speed_rows, ["clip", "codec", "bits/angle", "encode ms/frame", "decode ms/frame"]))

    # Ablation: FK compensation, end-effector error at equal rate.
    fk_rows = []
    for label, clip, target, kind in clips:
        row = [label]
        for extra in ((), ("--no-fk-compensation",)):
            step, bpa = m.matched(clip, "fkbc", target, extra)
            rep, stream = m.encode(clip, "fkbc", step, extra)
            cmp = m.compare(clip, stream)
            ee = cmp["end_effectors"]
            row += ["%.3f" % bpa, "%.4f" % (sum(e["mean_position_error"] for e in ee) / len(ee))]
        fk_rows.append(row)
    with open(os.path.join(a.out, "paper_ablation_fk.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["clip", "bits_per_angle_fk", "end_effector_mean_error_fk", "bits_per_angle_nofk",
                    "end_effector_mean_error_nofk"])
        w.writerows(fk_rows)
    print("### FKBC with and without FK compensation\n")
    print(markdown(fk_rows, ["clip", "bits/angle (FK)", "end-effector mean error (FK)", "bits/angle (no FK)",
                             "end-effector mean error (no FK)"]))

    # Ablation: ROI on the hands and feet, same step.
    roi_rows = []
    for (label, clip, target, kind), (group, sets) in [(c, g) for c in clips for g in CONSTRAINTS.items()]:
        step, _ = m.matched(clip, "fkbc", target)
        names = sets[kind]
        out = [label, group, "%.4g" % step]
        results = []
        for extra in ((), ("--roi-joints", ",".join(names))):
            rep, stream = m.encode(clip, "fkbc", step, extra)
            cmp = m.compare(clip, stream)
            per = {j["joint"]: j["max_position_error"] for j in cmp["per_joint"]}
            results.append((rep["bytes"], max(per[n] for n in names)))
        (b0, e0), (b1, e1) = results
        out += [b0, "%.4f" % e0, b1, "%.4f" % e1, "%.3f" % (e1 / e0), "%+.1f%%" % (100.0 * (b1 - b0) / b0)]
        roi_rows.append(out)
    with open(os.path.join(a.out, "paper_ablation_roi.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["clip", "constraint_joints", "step", "bytes", "constraint_max_error", "bytes_roi",
                    "constraint_max_error_roi", "error_ratio", "byte_cost"])
        w.writerows(roi_rows)
    print("### FKBC with and without ROI\n")
    print(markdown(roi_rows, ["clip", "constraint joints", "step", "bytes", "max error", "bytes (ROI)",
                              "max error (ROI)", "error ratio", "byte cost"]))


if __name__ == "__main__":
    main()
