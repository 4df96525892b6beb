#!/usr/bin/env python3
"""Makes data/measurements/lab/: the ball3 test as a lab hands its data over (issue 26),
from a raw thorlx-synth run of ball3 at 20 kHz (no noise, no filter; make_lab_example.sh
runs it). Python's standard library only.

What a lab's record carries that the other bundled sets do not:
- 50 ms before time zero (ISO-MME "Time of first sample" -0.05), the leg at rest;
- a zero offset on every transducer channel (load cells, accelerometers: 2 % of the
  channel's peak), which the lab did not remove: SAE J211 zeroing by the pre-event mean is
  the comparison's job;
- white noise (1 % of the peak), 50 Hz mains hum (0.3 %) and a slow drift (0.2 % per 100 ms);
- every channel filtered CFC 60 at 20 kHz (class letter D), then all but the lower tibia
  Fz decimated to 10 kHz: one channel at 20 kHz;
- one glitch sample in the impactor accelerometer (a cable spike at 60 ms);
- the foot accelerometer Ax declared "Data status: defect" by the lab;
- the channels of the bundled ball3 set; those the planar test leaves at zero stay zero.
- a repeat: ball3_1 and ball3_2, the same test twice (other noise, other hum phase, the
  second 0.4 ms later in its record), which the tools read as repeats of ball3 (repeats.h).
"""

import math
import os
import random
import re
import shutil
import sys

PRE = 0.050       # s before time zero
FS = 20000.0      # Hz, the raw run
KEEP_20K = "11TIBILELOTHFOZ"
DEFECT = "11FOOTLE00THACX"


def cfc_filter(x, dt, cfc):
    """SAE J211 / ISO 6487 Butterworth, forward and backward, mirrored padding (reference.md)."""
    wd = 2 * math.pi * cfc * 2.0775
    wa = math.tan(wd * dt / 2)
    d = 1 + math.sqrt(2) * wa + wa * wa
    a0 = wa * wa / d
    a1, a2 = 2 * a0, a0
    b1 = -2 * (wa * wa - 1) / d
    b2 = (-1 + math.sqrt(2) * wa - wa * wa) / d
    pad = min(len(x) - 1, int(round(0.010 / dt)))

    def once(v):
        y = [0.0] * len(v)
        for i in range(len(v)):
            y[i] = a0 * v[i] + (a1 * v[i - 1] if i >= 1 else a1 * v[0]) + (a2 * v[i - 2] if i >= 2 else a2 * v[0])
            y[i] += (b1 * y[i - 1] if i >= 1 else b1 * v[0]) + (b2 * y[i - 2] if i >= 2 else b2 * v[0])
        return y

    ext = [2 * x[0] - x[k] for k in range(pad, 0, -1)] + list(x) + [2 * x[-1] - x[-1 - k] for k in range(1, pad + 1)]
    y = once(ext)
    y = once(y[::-1])[::-1]
    return y[pad:pad + len(x)]


def read_channel(path):
    with open(path, encoding="latin-1") as f:
        lines = f.read().splitlines()
    header, values = [], []
    for line in lines:
        if values or (":" not in line and line.strip()):
            values.append(float(line))
        else:
            header.append(line)
    return header, values


def field(header, name):
    for line in header:
        if line.split(":")[0].strip() == name:
            return line.split(":", 1)[1].strip()
    raise KeyError(name)


def set_field(header, name, value):
    for i, line in enumerate(header):
        if line.split(":")[0].strip() == name:
            header[i] = line.split(":", 1)[0] + ":" + str(value)
            return
    raise KeyError(name)


def make(raw_dir, out_dir, name, seed, hum_phase, late):
    """One repeat; its event `late` raw samples (50 us each) later in its record."""
    rng = random.Random(seed)
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(os.path.join(out_dir, "Channel"))
    with open(os.path.join(raw_dir, "ball3.mme"), encoding="latin-1") as f:
        mme = f.read().replace(":ball3\n", f":{name}\n", 1)
    mme = re.sub(r"Title( *):.*", lambda m: f"Title{m.group(1)}:Ball impact 3 as a lab delivers it ({name})", mme)
    with open(os.path.join(out_dir, name + ".mme"), "w", encoding="latin-1") as f:
        f.write(mme)
    files = sorted(p for p in os.listdir(os.path.join(raw_dir, "Channel")) if re.fullmatch(r"ball3\.\d{3}", p))
    listed = []  # (code, name) of the channel list
    for fname in files:
        header, x = read_channel(os.path.join(raw_dir, "Channel", fname))
        code = field(header, "Channel code")
        k = len(listed) + 1
        listed.append((code[:15] + "D", field(header, "Name of the channel")))
        dt = float(field(header, "Sampling interval"))
        assert abs(dt - 1 / FS) < 1e-12, f"{fname}: the raw run must be at 20 kHz"
        peak = max(abs(v) for v in x)  # 0: an out-of-plane channel, zero as in the bundled sets
        transducer = code[12:14] in ("FO", "MO", "AC")
        n_pre = int(round(PRE * FS))
        x = [x[0]] * (n_pre + late) + x[:len(x) - late]  # the leg at rest before the impact
        y = []
        for i, v in enumerate(x):
            t = -PRE + i / FS
            v += 0.01 * peak * rng.gauss(0, 1)
            v += 0.003 * peak * math.sin(2 * math.pi * 50 * t + hum_phase)
            v += 0.002 * peak * (t + PRE) / 0.1
            if transducer:
                v += 0.02 * peak
            y.append(v)
        y = cfc_filter(y, 1 / FS, 60)
        step = 1 if code.startswith(KEEP_20K) else 2
        y = y[::step]
        if code.startswith("D0IMPA"):
            y[int(round((PRE + 0.060) * FS / step))] -= 20 * peak  # a cable spike at 60 ms
        code = code[:15] + "D"
        for key in ("Laboratory channel code", "Channel code"):
            set_field(header, key, code)
        set_field(header, "Channel frequency class", 60)
        set_field(header, "Sampling interval", f"{step / FS:g}")
        set_field(header, "Time of first sample", f"{-PRE:g}")
        set_field(header, "Number of samples", len(y))
        t0 = -PRE
        imax = max(range(len(y)), key=lambda i: y[i])
        imin = min(range(len(y)), key=lambda i: y[i])
        for key, v in (("First global maximum value", y[imax]), ("Time of maximum value", t0 + imax * step / FS),
                       ("First global minimum value", y[imin]), ("Time of minimum value", t0 + imin * step / FS)):
            set_field(header, key, f"{v:.6g}")
        if code.startswith(DEFECT):
            set_field(header, "Data status", "defect")
        with open(os.path.join(out_dir, "Channel", f"{name}.{k:03d}"), "w", encoding="latin-1") as f:
            f.write("\n".join(header) + "\n" + "\n".join(repr(v) for v in y) + "\n")
    # The channel list: the codes now end in D (filtered CFC 60).
    with open(os.path.join(out_dir, "Channel", name + ".chn"), "w", encoding="latin-1") as f:
        f.write("Instrumentation standard    :SAE J211\n")
        f.write(f"Number of channels          :{len(listed)}\n")
        for k, (code, cname) in enumerate(listed, 1):
            f.write(f"Name of channel {k:03d}         :{code} / {cname}\n")
    mme_path = os.path.join(out_dir, name + ".mme")
    with open(mme_path, encoding="latin-1") as f:
        text = f.read()
    # The .mme names the channels' codes: they now end in D (filtered CFC 60).
    text = re.sub(r"(Channel code[^:]*:\s*)(\S{15})0", lambda m: m.group(1) + m.group(2) + "D", text)
    with open(mme_path, "w", encoding="latin-1") as f:
        f.write(text)


def main(argv):
    if len(argv) != 3:
        print("usage: make_lab_example.py RAW_BALL3_FOLDER OUT_FOLDER", file=sys.stderr)
        return 2
    raw, out = argv[1], argv[2]
    make(raw, os.path.join(out, "ball3_1"), "ball3_1", 31, 0.4, 0)
    make(raw, os.path.join(out, "ball3_2"), "ball3_2", 32, 2.1, 8)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
