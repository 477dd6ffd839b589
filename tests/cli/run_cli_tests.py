#!/usr/bin/env python3
"""Command-line tests for `motion`: stdout, stderr and exit codes.

usage: run_cli_tests.py MOTION CORPUS_DIR

Cases with fixed expected output live in cases/NAME.{args,stdout,stderr,status}
(args: one argument per line; "{tmp}" and "{cases}" are substituted). The rest
are property checks written below. Corpus checks run when CORPUS_DIR exists and
fail under CI (CI set to anything) when it does not.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

MOTION = sys.argv[1]
CORPUS = sys.argv[2]
HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(HERE, "cases")

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from checks import Checks, in_ci  # noqa: E402

checks = Checks()
check = checks.check


def run(*args, timeout=120):
    return checks.run(MOTION, *args, timeout=timeout)




def golden_cases(tmp):
    for name in sorted(os.listdir(CASES)):
        if not name.endswith(".args"):
            continue
        base = os.path.join(CASES, name[:-5])
        with open(base + ".args") as f:
            args = [a.replace("{tmp}", tmp).replace("{cases}", CASES) for a in f.read().splitlines() if a]
        p = run(*args)
        for ext, got in (("stdout", p.stdout), ("stderr", p.stderr.replace(tmp, "{tmp}").replace(CASES, "{cases}"))):
            path = f"{base}.{ext}"
            want = open(path).read() if os.path.exists(path) else ""
            check(got == want, f"{name[:-5]}: {ext} differs\n--- want\n{want}--- got\n{got}")
        want_status = int(open(base + ".status").read()) if os.path.exists(base + ".status") else 0
        check(p.returncode == want_status, f"{name[:-5]}: exit {p.returncode}, want {want_status}")


MALFORMED = {
    "empty": "",
    "garbage": "\x00\x01binary\xff",
    "no_motion": "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 0\n}\n",
    "bad_number": "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\nabc\n",
    "short_row": "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Yrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1\n",
    "huge_frames": "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1000000000000\nFrame Time: 0.1\n1\n",
    "unbalanced": "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\nMOTION\nFrames: 1\nFrame Time: 0.1\n1\n",
}


def malformed_cases(tmp):
    pattern = re.compile(r"^motion: .+:(\d+):(\d+): .+\n$")
    for name, text in MALFORMED.items():
        path = os.path.join(tmp, name + ".bvh")
        with open(path, "w", encoding="latin-1") as f:
            f.write(text)
        for cmd in (["info", path], ["convert", path, os.path.join(tmp, "out.bvh")], ["positions", path]):
            p = run(*cmd)
            check(p.returncode == 1, f"{cmd[0]} {name}: exit {p.returncode}, want 1")
            check(pattern.match(p.stderr) is not None, f"{cmd[0]} {name}: stderr not 'motion: FILE:LINE:COL: msg': {p.stderr!r}")
            check(p.stdout == "", f"{cmd[0]} {name}: wrote stdout on failure")


def usage_cases():
    for args in ([], ["nosuch"], ["info"], ["info", "a", "b"], ["positions", "x.bvh", "--bogus"],
                 ["positions", "x.bvh", "--from"], ["compare", "a.bvh"]):
        p = run(*args)
        check(p.returncode == 2, f"motion {' '.join(args)}: exit {p.returncode}, want 2")
        check("usage: motion" in p.stderr, f"motion {' '.join(args)}: no usage line in stderr")
    p = run("info", "/nonexistent/file.bvh")
    check(p.returncode == 1 and p.stderr.startswith("motion: /nonexistent/file.bvh: "), "missing file: " + p.stderr)


def builtin_cases(tmp):
    demo = os.path.join(tmp, "demo")
    p = run("demo", demo)
    check(p.returncode == 0 and "exact" in p.stdout and "MISMATCH" not in p.stdout, "demo failed:\n" + p.stdout + p.stderr)
    walk = os.path.join(demo, "walk_cmu.bvh")
    info = json.loads(run("info", walk).stdout)
    check(list(info) == ["format", "frames", "frame_time", "joints", "channels", "end_effectors", "height",
                         "position_channels"], f"info keys: {list(info)}")
    check(info["format"] == "bvh" and info["frames"] == 480 and info["joints"] == 27 and info["channels"] == 84,
          f"info values: {info}")
    # positions: header, row count, End Site names, range.
    out = run("positions", walk, "--from", "10", "--to", "12").stdout.splitlines()
    check(out[0] == "frame,joint,x,y,z", "positions header: " + out[0])
    nodes = info["joints"] + 5  # 5 End Sites in the CMU-style skeleton
    check(len(out) == 1 + 3 * nodes, f"positions rows: {len(out) - 1}, want {3 * nodes}")
    check(out[1].startswith("10,Hips,") and out[-1].startswith("12,"), "positions frames: " + out[1] + " / " + out[-1])
    check(any(",Head_end," in r for r in out), "positions: no Head_end row")
    p = run("positions", walk, "--from", "5", "--to", "480")
    check(p.returncode == 1 and "outside" in p.stderr, "positions out of range: " + p.stderr)
    # compare: identical files give zero error; JSON shape.
    copy = os.path.join(tmp, "copy.bvh")
    check(run("convert", walk, copy).returncode == 0, "convert failed")
    check(open(walk).read() == open(copy).read(), "convert of a written file is not byte-identical")
    c = json.loads(run("compare", walk, copy).stdout)
    for k in ("frames", "mean_position_error", "max_position_error", "max_at", "mean_angle_error", "per_joint"):
        check(k in c, f"compare: no key {k}")
    check(c["max_position_error"] == 0 and c["mean_angle_error"] == 0, f"compare of identical clips: {c}")
    check(set(c["max_at"]) == {"frame", "joint"}, f"compare max_at: {c['max_at']}")
    other = os.path.join(demo, "walk_bandai.bvh")
    p = run("compare", walk, other)
    check(p.returncode == 1 and "different skeletons" in p.stderr, "compare of different skeletons: " + p.stderr)


def codec_cases(tmp):
    demo = os.path.join(tmp, "demo")
    walk = os.path.join(demo, "walk_cmu.bvh")
    mot = os.path.join(tmp, "walk.mot")
    p = run("encode", walk, mot, "--codec", "spblf", "--lossless")
    check(p.returncode == 0, "encode --lossless: " + p.stderr)
    if p.returncode != 0:
        return
    rep = json.loads(p.stdout)
    for k in ("codec", "bytes", "bits_per_value", "entropy_bits_per_value", "max_position_error", "mean_position_error"):
        check(k in rep, f"encode: no key {k}")
    check(rep["codec"] == "spblf" and rep["max_position_error"] == 0 and rep["bytes"] == os.path.getsize(mot),
          f"encode report: {rep}")
    out = os.path.join(tmp, "back.bvh")
    check(run("decode", mot, out).returncode == 0, "decode failed")
    check(open(out).read() == open(walk).read(), "lossless decode is not byte-identical to the written BVH")
    info = json.loads(run("info", mot).stdout)
    for k in ("format", "codec", "frames", "frame_time", "joints", "segments", "bytes", "mode"):
        check(k in info, f"info .mot: no key {k}")
    check(info["format"] == "motion" and info["frames"] == 480 and info["mode"] == "lossless", f"info .mot: {info}")
    p = run("decode", mot, out, "--from", "100", "--to", "109", "-f")
    check(p.returncode == 0 and json.loads(run("info", out).stdout)["frames"] == 10, "decode --from/--to: " + p.stderr)
    t = run("trajectory", mot, "LeftToeBase", "--from", "3", "--to", "5").stdout.splitlines()
    check(t[0] == "frame,x,y,z" and len(t) == 4 and t[1].startswith("3,"), f"trajectory: {t}")
    pos = [r for r in run("positions", walk, "--from", "3", "--to", "5").stdout.splitlines() if ",LeftToeBase," in r]
    check([r.split(",", 2)[2] for r in pos] == [r.split(",", 1)[1] for r in t[1:]], "trajectory differs from positions")
    p = run("trajectory", mot, "NoSuchJoint")
    check(p.returncode == 1 and "no joint named" in p.stderr, "trajectory of an unknown joint: " + p.stderr)
    p = run("encode", walk, os.path.join(tmp, "e.mot"), "--codec", "spblf", "--max-error", "0.05")
    rep = json.loads(p.stdout) if p.returncode == 0 else {}
    check(rep.get("max_position_error", 1) <= 0.05 and rep.get("max_shell_error", 1) <= 0.05, f"max-error: {rep} {p.stderr}")
    p = run("encode", walk, os.path.join(tmp, "e.mot"), "--codec", "nosuch")
    check(p.returncode == 2 and "--codec must be one of" in p.stderr, "unknown codec: " + p.stderr)
    p = run("encode", walk, os.path.join(tmp, "e.mot"), "--lossless", "--step", "1")
    check(p.returncode == 2, "two modes accepted")
    data = bytearray(open(mot, "rb").read())
    cut = os.path.join(tmp, "cut.mot")
    open(cut, "wb").write(data[: len(data) // 2])
    p = run("decode", cut, out, "-f")
    check(p.returncode == 1 and "stream offset" in p.stderr, "truncated stream: " + p.stderr)
    data[len(data) // 2] ^= 0x10
    open(cut, "wb").write(data)
    p = run("decode", cut, out, "-f")
    check(p.returncode == 1 and "checksum" in p.stderr, "corrupted stream: " + p.stderr)
    p = run("decode", walk, out, "-f")
    check(p.returncode == 1 and "bad magic" in p.stderr, "BVH given to decode: " + p.stderr)


def bench_cases(tmp):
    """`motion bench archive` on a small clip: the columns side by side, numbers that add
    up, and clear errors for bad numbers (no exception escapes)."""
    clip = os.path.join(CASES, "tiny.bvh")
    p = run("bench", "archive", clip)
    check(p.returncode == 0, f"bench archive: {p.stderr}")
    lines = p.stdout.strip().splitlines()
    head = lines[0].split(",") if lines else []
    want = ["file", "bvh_bytes", "motion_bytes", "xz_bytes", "zstd_bytes", "motion_vs_xz", "motion_encode_s",
            "xz_encode_s", "zstd_encode_s", "motion_decode_s", "zstd_decode_s", "ikbp_step_encode_s",
            "spblf_step_encode_s", "frames", "fkbc_bytes", "fkbc_decode_s", "fkbc_rans_bytes", "fkbc_rans_decode_s"]
    check(head == want, f"bench archive columns: {head}")
    rows = [dict(zip(head, line.split(","))) for line in lines[1:]]
    check([r["file"] for r in rows] == ["tiny.bvh", "TOTAL"], f"bench archive rows: {lines[1:]}")
    if len(rows) == 2:
        one, total = rows
        check(one["bvh_bytes"] == str(os.path.getsize(clip)), f"bvh_bytes {one['bvh_bytes']}")
        # Sizes are counts: positive, and the TOTAL row adds them up (one file: equal).
        sizes = want[1:5]
        check(all(one[k].isdigit() and int(one[k]) > 0 for k in sizes), f"bench archive sizes: {one}")
        check(all(total[k] == one[k] for k in sizes), f"bench archive TOTAL sizes: {total} vs {one}")
        if all(one[k].isdigit() and int(one[k]) > 0 for k in sizes):
            ratio = int(one["motion_bytes"]) / int(one["xz_bytes"])
            check(one["motion_vs_xz"] == f"{ratio:.4f}", f"motion_vs_xz {one['motion_vs_xz']} vs {ratio:.4f}")
        # Times are seconds printed with 4 decimals: how long they are is for benchmarks, not
        # for this test (a fast machine prints 0.0000); the TOTAL row's equal the file's.
        times = [k for k in want[6:] if k.endswith("_s")]
        check(all(re.fullmatch(r"[0-9]+\.[0-9]{4}", r[k] or "") for r in rows for k in times),
              f"bench archive times: {rows}")
        check(all(total[k] == one[k] for k in times), f"bench archive TOTAL times: {total} vs {one}")
        # The FKBC columns: frames and sizes are counts the TOTAL row adds up (one file: equal).
        counts = ["frames", "fkbc_bytes", "fkbc_rans_bytes"]
        check(all(one[k].isdigit() and int(one[k]) > 0 and total[k] == one[k] for k in counts),
              f"bench archive FKBC counts: {one} / {total}")
    for args, what in ((("archive", clip, "--step", "x"), "--step takes a number"),
                       (("rd", clip, "--steps", "0.5,abc"), "--steps takes a number"),
                       (("rd", clip, "--max-errors", "-1"), "--max-errors takes a number")):
        p = run("bench", *args)
        check(p.returncode == 2 and what in p.stderr, f"bench {' '.join(args[2:])}: rc {p.returncode}: {p.stderr}")


def corpus_cases(tmp):
    if not os.path.isdir(CORPUS):
        check(not in_ci(), f"CI is set but the corpus is missing: {CORPUS}")
        return
    files = []
    for root, _, names in os.walk(CORPUS):
        files += [os.path.join(root, n) for n in names if n.endswith(".bvh")]
    stride = max(1, int(os.environ.get("MOTION_CORPUS_STRIDE", "1") or 1))  # every Nth in the sanitizer run
    for path in sorted(files)[::stride]:
        p = run("info", path)
        ok = p.returncode == 0
        check(ok, f"info {path}: {p.stderr}")
        if ok:
            info = json.loads(p.stdout)
            want = "replace" if "/bandai1/" in path else "add"
            check(info["position_channels"] == want, f"{path}: position_channels {info['position_channels']}")
    check(len(files) == 178, f"corpus has {len(files)} clips, want 178")


def main():
    with tempfile.TemporaryDirectory() as tmp:
        golden_cases(tmp)
        malformed_cases(tmp)
        usage_cases()
        builtin_cases(tmp)
        codec_cases(tmp)
        bench_cases(tmp)
        corpus_cases(tmp)
    return checks.summary()


if __name__ == "__main__":
    sys.exit(main())
