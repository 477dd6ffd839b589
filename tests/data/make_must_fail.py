#!/usr/bin/env python3
"""Writes the stream files of tests/data/must_fail/ (docs/reliability.md, "Corruption").

usage: make_must_fail.py MOTION [OUT_DIR]

MOTION is the command line (build/bin/motion). The streams come from the
project's synthetic walk (`motion demo`, CMU style), its first 18 frames,
encoded by MOTION in segments of 8 frames, then damaged here, one way each.
Where the damage has to reach a check behind the header CRC, the header CRC
(and, for damaged chunks, the chunk's CRC in the index) is recomputed. The BVH
files beside them are written by hand; the expected error of every file is in
MANIFEST.tsv, which this script does not write: after a change here, run it,
then `ctest -R MustFail` says what each file gives now.

IKBP streams are lossy (step), so that their chunk heads (the tip stream and its CRC) are covered.
"""
import os
import struct
import subprocess
import sys
import tempfile

FRAMES = 18
SEGMENT = 8


def crc32c(data):
    crc = 0xFFFFFFFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ (0x82F63B78 if crc & 1 else 0)
    return crc ^ 0xFFFFFFFF


def varint(v):
    out = bytearray()
    while v >= 0x80:
        out.append((v & 0x7F) | 0x80)
        v >>= 7
    out.append(v)
    return bytes(out)


class Reader:
    def __init__(self, data, pos):
        self.data, self.pos = data, pos

    def take(self, n):
        b = self.data[self.pos:self.pos + n]
        self.pos += n
        return b

    def varint(self):
        v, shift = 0, 0
        while True:
            b = self.data[self.pos]
            self.pos += 1
            v |= (b & 0x7F) << shift
            shift += 7
            if b < 0x80:
                return v


class Stream:
    """A stream taken apart (docs/format.md, 1-2) so that fields can be changed and put back."""

    def __init__(self, data):
        header_size = struct.unpack_from("<I", data, 8)[0]
        self.magic, self.version, self.codec = data[0:4], data[4], data[5]
        self.flags = struct.unpack_from("<H", data, 6)[0]
        r = Reader(data, 12)
        self.mode, self.rule = r.take(1)[0], r.take(1)[0]
        self.coding = r.take(32)  # step, max_error, shell, lambda
        self.frames = r.varint()
        self.frame_time = r.take(8)
        self.segment = r.varint()
        self.levels = r.take(1)[0]
        self.layer_table = b""  # version 2, flag bit 0: layers, their steps, the error table (15.3)
        if self.version >= 2 and self.flags & 1:
            start = r.pos
            layers = r.take(1)[0]
            for _ in range(layers):
                r.varint()
            r.take((self.levels + 1) * layers * 8)
            self.layer_table = data[start:r.pos]
        self.skeleton = r.take(r.varint())
        self.params = r.take(r.varint())
        self.index = []  # [first_frame, frames, level, size, crc, key]; key: version 2 only
        for _ in range(r.varint()):
            first, frames, level = r.varint(), r.varint(), r.take(1)[0]
            key = r.take(1)[0] if self.version >= 2 else None
            self.index.append([first, frames, level, r.varint(), struct.unpack("<I", r.take(4))[0], key])
        assert r.pos == header_size - 4, "not a canonical stream"
        self.chunks = []
        at = header_size
        for e in self.index:
            self.chunks.append(bytearray(data[at:at + e[3]]))
            at += e[3]
        self.skeleton_size = None  # when set, written instead of len(skeleton)
        self.chunk_count = None    # when set, written instead of len(index)
        self.extra = b""         # bytes after the chunk index, inside the header

    def body(self):
        b = bytearray([self.mode, self.rule]) + self.coding + varint(self.frames) + self.frame_time
        b += varint(self.segment) + bytes([self.levels]) + self.layer_table
        b += varint(len(self.skeleton) if self.skeleton_size is None else self.skeleton_size) + self.skeleton
        b += varint(len(self.params)) + self.params
        b += varint(len(self.index) if self.chunk_count is None else self.chunk_count)
        for first, frames, level, size, crc, key in self.index:
            b += varint(first) + varint(frames) + bytes([level]) + (b"" if key is None else bytes([key]))
            b += varint(size) + struct.pack("<I", crc)
        return b + self.extra

    def repair_chunk_crcs(self):
        for e, c in zip(self.index, self.chunks):
            e[3], e[4] = len(c), crc32c(c)

    def bytes(self):
        """The stream, with its header size and header CRC recomputed."""
        head = bytearray(self.magic) + bytes([self.version, self.codec]) + struct.pack("<H", self.flags)
        body = self.body()
        head += struct.pack("<I", 12 + len(body) + 4) + body
        head += struct.pack("<I", crc32c(head))
        return bytes(head) + b"".join(bytes(c) for c in self.chunks)


def synthetic_walk(motion, tmp):
    """The first FRAMES frames of the demo's CMU-style walk, as BVH text."""
    subprocess.run([motion, "demo", os.path.join(tmp, "demo")], check=True, stdout=subprocess.DEVNULL)
    text = open(os.path.join(tmp, "demo", "walk_cmu.bvh")).read()
    head, motion_part = text.split("MOTION\n", 1)
    lines = motion_part.splitlines()
    assert lines[0].startswith("Frames:") and lines[1].startswith("Frame Time:")
    cut = os.path.join(tmp, "walk18.bvh")
    with open(cut, "w") as f:
        f.write(head + "MOTION\n" + f"Frames: {FRAMES}\n" + lines[1] + "\n" + "\n".join(lines[2:2 + FRAMES]) + "\n")
    return cut


def encode(motion, bvh, tmp, codec, *options):
    out = os.path.join(tmp, codec + ".mot")
    subprocess.run([motion, "encode", bvh, out, "--codec", codec, "--segment", str(SEGMENT), *options],
                   check=True, stdout=subprocess.DEVNULL)
    return open(out, "rb").read()


def patched(data, offset, value):
    b = bytearray(data)
    b[offset] = value
    return bytes(b)


def header_cases(spblf):
    """Damage to the prefix and the header, on the SPBLF stream."""
    s = Stream(spblf)
    header_size = struct.unpack_from("<I", spblf, 8)[0]
    frame_time_at = 12 + 2 + 32 + len(varint(s.frames))
    out = {
        "bad_magic": b"MOTX" + spblf[4:],
        "bad_version": patched(spblf, 4, 3),  # 2 is a version this reader reads
        "version_zero": patched(spblf, 4, 0),
        "unknown_codec": patched(spblf, 5, 9),
        "truncated_prefix": spblf[:10],
        "truncated_header": spblf[:header_size - 10],
        "empty": b"",
        # The frame time's last byte: the header CRC no longer matches.
        "header_crc": patched(spblf, frame_time_at + 7, spblf[frame_time_at + 7] ^ 0x01),
        "header_size_small": spblf[:8] + struct.pack("<I", 8) + spblf[12:],
        "header_size_huge": spblf[:8] + struct.pack("<I", 0x7FFFFFFF) + spblf[12:],
    }

    def changed(**fields):
        t = Stream(spblf)
        for k, v in fields.items():
            setattr(t, k, v)
        return t.bytes()

    # Behind a recomputed header CRC.
    out["flags"] = changed(flags=1)
    out["unknown_mode"] = changed(mode=3)
    out["unknown_position_rule"] = changed(rule=2)
    out["zero_frames"] = changed(frames=0)
    out["frames_2pow31"] = changed(frames=2 ** 31)
    out["negative_frame_time"] = changed(frame_time=struct.pack("<d", -1.0 / 120))
    out["nan_step"] = changed(coding=struct.pack("<d", float("nan")) + s.coding[8:])
    # 2^31 - 1 frames claimed; the index still covers 18.
    out["frames_max_index_short"] = changed(frames=2 ** 31 - 1)
    # 2^31 - 1 frames claimed by a single chunk of a few hundred bytes.
    t = Stream(spblf)
    t.frames = 2 ** 31 - 1
    t.index = [[0, 2 ** 31 - 1, 0, t.index[0][3], t.index[0][4], t.index[0][5]]]
    t.chunks = t.chunks[:1]
    out["frames_max_tiny_body"] = t.bytes()
    out["chunk_count_huge"] = changed(chunk_count=2 ** 40)
    out["chunk_count_short"] = changed(chunk_count=2)
    out["index_trailing_bytes"] = changed(extra=b"\x00")

    def index_with(i, first=0, frames=0, level=None):
        """The chunk index with entry i's first frame and frame count moved, its level replaced."""
        index = [list(e) for e in s.index]
        index[i][0] += first
        index[i][1] += frames
        if level is not None:
            index[i][2] = level
        return index

    out["level_beyond_levels"] = changed(index=index_with(0, level=1))
    out["chunk_gap"] = changed(index=index_with(1, first=1, frames=-1))
    out["chunk_past_end"] = changed(index=index_with(len(s.index) - 1, frames=1))
    # The skeleton section claims more bytes than the header holds.
    out["skeleton_size_huge"] = changed(skeleton_size=2 ** 20)
    return out


def chunk_cases(name, data):
    """Damage to the chunks of one codec's stream."""
    s = Stream(data)
    header_size = len(data) - sum(len(c) for c in s.chunks)
    second = header_size + len(s.chunks[0])
    out = {}
    # A byte of chunk 1 changed: its CRC in the index no longer matches.
    out[name + "_chunk_crc"] = patched(data, second + 5, data[second + 5] ^ 0x80)
    # The last chunk cut in half.
    out[name + "_truncated_chunk"] = data[:len(data) - len(s.chunks[-1]) // 2]
    # Chunk 1's values checksum changed, its CRC recomputed: the decoder runs,
    # then finds values that do not match.
    t = Stream(data)
    t.chunks[1][0] ^= 0x01
    t.repair_chunk_crcs()
    out[name + "_values_checksum"] = t.bytes()
    # Chunk 1's coded data overwritten with 0xFF, its CRC recomputed.
    t = Stream(data)
    t.chunks[1][4:] = b"\xff" * (len(t.chunks[1]) - 4)
    t.repair_chunk_crcs()
    out[name + "_coded_data_ff"] = t.bytes()
    # Chunk 1 is its checksum alone.
    t = Stream(data)
    t.chunks[1] = t.chunks[1][:4]
    t.repair_chunk_crcs()
    out[name + "_chunk_checksum_only"] = t.bytes()
    return out


def params_cases(streams):
    """Parameter blocks that do not fit their skeleton (header CRC recomputed):
    the errors name the offset inside the stream (docs/format.md, 7)."""
    out = {}
    for name in ("spblf", "ikbp", "dwt"):
        t = Stream(streams[name])
        t.params = bytes(t.params[:-1])  # the last step exponent missing
        out[name + "_params_short"] = t.bytes()
    t = Stream(streams["spblf"])
    t.params = varint(3) + bytes(t.params[1:])  # channel count 3
    out["spblf_params_channels"] = t.bytes()
    return out


def ikbp_cases(data):
    """The chunk head of a lossy IKBP stream (docs/format.md, 6)."""
    out = {}
    # The tip stream's CRC changed, the chunk CRC recomputed: decode_stream checks it too.
    t = Stream(data)
    c = t.chunks[1]
    tip_size = Reader(bytes(c), 4).varint()
    at = 4 + len(varint(tip_size)) + tip_size
    c[at] ^= 0x01
    t.repair_chunk_crcs()
    out["ikbp_tip_crc"] = t.bytes()
    # The tip stream size beyond the chunk.
    t = Stream(data)
    c = t.chunks[1]
    tip_size = Reader(bytes(c), 4).varint()
    t.chunks[1] = c[:4] + bytearray(varint(len(c) * 2)) + c[4 + len(varint(tip_size)):]
    t.repair_chunk_crcs()
    out["ikbp_tip_size"] = t.bytes()
    return out


def progressive_cases(name, data):
    """The chunk order and segment geometry of FKBC and DWT (docs/format.md, 6a)."""
    out = {}
    # Chunk 3 (level 1 of segment 0) moved before chunk 1 (level 2 of segment
    # 1), index entry and bytes: each level still covers the frames in order,
    # but the chunks are no longer level-major.
    t = Stream(data)
    for seq in (t.index, t.chunks):
        seq.insert(1, seq.pop(3))
    out[name + "_chunk_order"] = t.bytes()
    # A segment length that is not a multiple of 2^levels.
    t = Stream(data)
    t.segment = 6
    out[name + "_segment_not_multiple"] = t.bytes()
    # One chunk fewer than segments x (levels + 1): the last, of level 0, merged into its neighbour.
    t = Stream(data)
    t.index[-2][1] += t.index[-1][1]
    t.index = t.index[:-1]
    t.chunks = t.chunks[:-2] + [t.chunks[-2] + t.chunks[-1]]
    t.repair_chunk_crcs()
    out[name + "_chunk_count"] = t.bytes()
    return out


def layer_cases(data):
    """The chunk keys of a layered FKBC stream (docs/format.md 15.3): 2 layers."""
    out = {}
    # A chunk of layer 5 in a stream of 2 layers.
    t = Stream(data)
    t.index[0][5] = (t.index[0][5] & 0xF0) | 5
    out["fkbc_layer_beyond"] = t.bytes()
    # A missing layer: the header says 3 layers (steps 64, 8, 1; errors 0), the chunks are those of 2.
    t = Stream(data)
    layers = t.layer_table[0]
    t.layer_table = bytes([layers + 1]) + varint(64) + varint(8) + varint(1) + bytes((t.levels + 1) * (layers + 1) * 8)
    out["fkbc_layer_missing"] = t.bytes()
    # Layers out of order: layer 1's chunks first (each layer still covers the frames in order).
    t = Stream(data)
    n = len(t.index) // 2
    t.index = t.index[n:] + t.index[:n]
    t.chunks = t.chunks[n:] + t.chunks[:n]
    out["fkbc_layer_order"] = t.bytes()
    return out


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    motion = os.path.abspath(sys.argv[1])
    here = os.path.dirname(os.path.abspath(__file__))
    out_dir = sys.argv[2] if len(sys.argv) == 3 else os.path.join(here, "must_fail")
    os.makedirs(out_dir, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        walk = synthetic_walk(motion, tmp)
        streams = {
            "spblf": encode(motion, walk, tmp, "spblf", "--step", "0.5"),
            "ibkf": encode(motion, walk, tmp, "ibkf", "--step", "0.5"),
            "fkbc": encode(motion, walk, tmp, "fkbc", "--step", "0.5", "--levels", "2"),
            "dwt": encode(motion, walk, tmp, "dwt", "--step", "0.5", "--levels", "2"),
            "ikbp": encode(motion, walk, tmp, "ikbp", "--step", "0.5"),
        }
        layered = encode(motion, walk, tmp, "fkbc", "--step", "0.5", "--levels", "2", "--layers", "2",
                         "--layer-steps", "8,1", "-f")
    files = {"stream_" + k: v for k, v in header_cases(streams["spblf"]).items()}
    for name, data in streams.items():
        files.update({"stream_" + k: v for k, v in chunk_cases(name, data).items()})
    files.update({"stream_" + k: v for k, v in params_cases(streams).items()})
    files.update({"stream_" + k: v for k, v in ikbp_cases(streams["ikbp"]).items()})
    for name in ("fkbc", "dwt"):
        files.update({"stream_" + k: v for k, v in progressive_cases(name, streams[name]).items()})
    files.update({"stream_" + k: v for k, v in layer_cases(layered).items()})
    for name, data in sorted(files.items()):
        with open(os.path.join(out_dir, name + ".mot"), "wb") as f:
            f.write(data)
    print(f"wrote {len(files)} streams to {out_dir}")


if __name__ == "__main__":
    main()
