#!/usr/bin/env python3
"""Reference values of the OpenFAST binary files in crates/platform/tests/data/openfast/,
read by an independent reader: weio (PyPI, `pip install weio`; written with weio 2.0.0).

For every file `X.outb` it writes `X.reference.txt` (tab-separated, `#` comments):

    file, file_id, channels, samples, description   header as weio reads it
    chan  k name unit min max first last s1 s2 sk   for EVERY channel k (0 = Time), full length:
                                                   s1 = sum(x - min), s2 = sum((x - min)^2),
                                                   sk = sum(k * (x - min)) / n   (k = 0..n-1)
    values name x0 x1 ...                           EVERY sample of the listed channels
    stride m                                        then, for every channel,
    subset name x0 x_m x_2m ...                     every m-th sample

The two NREL certification files hold 105 and 99 channels of 4801 samples (half a million values
each); writing every sample of every channel would double the repository's data for no gain, so
they carry every sample of the channels flexdrive uses (rotor speed and torque, generator torque,
the six platform motions and three accelerations), every 25th sample of every channel, and the
full-length sums above, which change by far more than the comparison tolerance if any single
sample of any channel is off by a hundredth of an int16 code (see the test's comments). The small
files written by flexdrive's own writer carry every sample of every channel, with 17 digits.

The sums, extremes and end values are written with 17 significant digits (exact float64 round
trip), samples of the NREL files with 9 (relative rounding below 5e-9, thousands of times finer than the int16
resolution of the NREL files, which is 1/65535 of each channel's range).

Run from the repository root:  python3 validation/tools/openfast_reference.py
"""
import os
import sys

import struct

import numpy as np
import weio.fast_output_file as fof

DATA = os.path.join("crates", "platform", "tests", "data", "openfast")
KEY = ["Time", "RotSpeed", "RotTorq", "GenTq", "PtfmSurge", "PtfmSway", "PtfmHeave",
       "PtfmRoll", "PtfmPitch", "PtfmYaw", "PtfmTAxt", "PtfmTAyt", "PtfmTAzt"]
FILES = {"Test23.outb": KEY, "Test24.outb": KEY,
         "flexdrive_f64.outb": None, "flexdrive_i16.outb": None, "flexdrive_i16_long.outb": None,
         "flexdrive_simulate.outb": None, "fileid1_handmade.outb": None}
STRIDE = 25


def num(x):
    return "%.17g" % x


def sample(x):
    return "%.9g" % x


def reference(path, full):
    # use_buffer=True: weio 2.0.0's unbuffered path cannot broadcast FileID 3's scales
    data, info = fof.load_binary_output(path, use_buffer=True)
    names, units = info["attribute_names"], info["attribute_units"]
    n = data.shape[0]
    k = np.arange(n, dtype=np.float64)
    lines = ["# written by validation/tools/openfast_reference.py from weio's "
             "load_binary_output; do not edit",
             "file\t" + os.path.basename(path), "file_id\t%d" % info["fileID"],
             "channels\t%d" % len(names), "samples\t%d" % n,
             "description\t" + info["description"].replace("\t", " ").replace("\n", " ")]
    for c, (name, unit) in enumerate(zip(names, units)):
        x = data[:, c]
        d = x - x.min()
        lines.append("\t".join(["chan", str(c), name, unit] + [num(v) for v in (
            x.min(), x.max(), x[0], x[-1], d.sum(), (d * d).sum(), (k * d).sum() / n)]))
    fmt = num if full is None else sample  # flexdrive's small files: exact
    for c, name in enumerate(names):
        if full is None or name in full:
            lines.append("\t".join(["values", name] + [fmt(v) for v in data[:, c]]))
    if full is not None:
        lines.append("stride\t%d" % STRIDE)
        for c, name in enumerate(names):
            lines.append("\t".join(["subset", name] + [sample(v) for v in data[::STRIDE, c]]))
    return "\n".join(lines) + "\n"


def write_fileid1(path):
    """A FileID 1 file (int32 time codes; neither flexdrive nor weio writes one) packed here as
    OpenFAST's WrBinFAST does: time range onto [-65536, 65535], channel ranges onto
    [-32768, 32767] with float32 scale and offset, codes rounded to nearest. Non-uniform time."""
    t = np.cumsum(np.r_[0.0, 0.01 + 0.004 * np.sin(np.arange(1, 60))])
    chans = [("RotSpeed", "(rpm)", 12.0 + 0.5 * np.sin(t)), ("RotTorq", "(kN-m)", 4000.0 + 300.0 * np.cos(3 * t)),
             ("PtfmPitch", "(deg)", np.full_like(t, 2.5))]
    t_scl = 131071.0 / (t[-1] - t[0])
    t_off = -65536.0 - t_scl * t[0]
    t_codes = np.rint(np.clip(t_scl * t + t_off, -65536.0, 65535.0)).astype("<i4")
    scl, off, codes = [], [], []
    for _, _, x in chans:
        s_ = np.float32(65535.0 / (x.max() - x.min())) if x.max() > x.min() \
            else np.float32(65535.0 / np.sqrt(np.finfo(np.float32).eps))
        o_ = np.float32(-32768.0 - np.float32(s_) * np.float32(x.min()))
        scl.append(s_)
        off.append(o_)
        codes.append(np.rint(np.clip(np.float32(s_) * x.astype(np.float32) + o_, -32768, 32767)).astype("<i2"))
    desc = b"hand-made FileID 1 file (validation/tools/openfast_reference.py)"
    names = [b"Time"] + [c[0].encode() for c in chans]
    units = [b"(s)"] + [c[1].encode() for c in chans]
    with open(path, "wb") as f:
        f.write(struct.pack("<hii", 1, len(chans), len(t)))
        f.write(struct.pack("<dd", t_scl, t_off))
        f.write(np.array(scl, "<f4").tobytes() + np.array(off, "<f4").tobytes())
        f.write(struct.pack("<i", len(desc)) + desc)
        f.write(b"".join(n.ljust(10) for n in names) + b"".join(u.ljust(10) for u in units))
        f.write(t_codes.tobytes())
        f.write(np.stack(codes, axis=1).astype("<i2").tobytes())


def main():
    write_fileid1(os.path.join(DATA, "fileid1_handmade.outb"))
    for name, full in FILES.items():
        path = os.path.join(DATA, name)
        out = os.path.join(DATA, name.replace(".outb", ".reference.txt"))
        text = reference(path, full)
        tmp = out + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, out)
        print("wrote", out, "(%d bytes)" % len(text.encode("utf-8")))
    return 0


if __name__ == "__main__":
    sys.exit(main())
