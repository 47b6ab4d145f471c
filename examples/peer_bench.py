"""wbv against its Python peer, pandas + phonometry, on the same log in the same run (issue #14).

Not part of CI. Needs Python >= 3.13 for phonometry; install locally:

    python3.13 -m venv /tmp/peer && /tmp/peer/bin/pip install pandas phonometry
    cargo build --release
    /tmp/peer/bin/python examples/peer_bench.py [HOURS] [RATE_HZ] [WBV_BINARY]

1. writes an HOURS-long (default 1) tri-axial log at RATE_HZ (default 1000),
   ``time,x,y,z`` (tones plus noise, gravity on z; the layout of
   examples/analyze_bench.rs);
2. runs ``wbv analyze LOG --format json`` and the peer pipeline (pandas.read_csv,
   phonometry.apply_weighting Wd/Wd/Wk, r.m.s. a_w, MTVV of the 1 s running
   r.m.s., VDV, crest factor, vector sum, A(8)) each in its own process under
   /usr/bin/time, alternately, 3 times, and reports the minimum wall and CPU
   time (user + system) and the peak RSS of each, with the ratios;
3. prints a_w, VDV and MTVV of both side by side (the peer weights by FFT, wbv
   by IIR, so they agree to the ISO 8041-1 tolerance, not to the last digit).
"""

import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np


def write_log(path, hours, fs):
    """Broadband noise plus a few tones on each axis, gravity on z."""
    n = int(hours * 3600 * fs)
    rng = np.random.default_rng(0x9E3779B9)
    with open(path, "w") as f:
        f.write(f"# wbv peer benchmark log, {hours} h at {fs} Hz\n")
        f.write("time,x,y,z\n")
        chunk = 500_000
        for s in range(0, n, chunk):
            m = min(chunk, n - s)
            t = (s + np.arange(m)) / fs
            x = 0.4 * np.sin(2 * np.pi * 1.3 * t) + 0.2 * rng.standard_normal(m)
            y = 0.3 * np.sin(2 * np.pi * 0.7 * t) + 0.2 * rng.standard_normal(m)
            z = 9.81 + 0.8 * np.sin(2 * np.pi * 4.1 * t) + 0.4 * rng.standard_normal(m)
            block = np.column_stack([t, x, y, z])
            np.savetxt(f, block, fmt=["%.3f", "%.5f", "%.5f", "%.5f"], delimiter=",")
    return n


PEER = r"""
import json, sys
import numpy as np, pandas as pd, phonometry as p
path, fs = sys.argv[1], float(sys.argv[2])
df = pd.read_csv(path, comment="#")
out = {}
for axis, w in (("x", "Wd"), ("y", "Wd"), ("z", "Wk")):
    a = df[axis].to_numpy(dtype=float)
    a = a - a.mean()
    aw_t = p.apply_weighting(a, fs, w)
    aw = float(np.sqrt(np.mean(aw_t ** 2)))
    out[axis] = {
        "a_w": aw,
        "vdv": p.vibration_dose_value(aw_t, fs),
        "mtvv": p.mtvv(aw_t, fs),
        "crest_factor": p.crest_factor(aw_t),
    }
out["a_v"] = p.vibration_total_value([out[k]["a_w"] for k in "xyz"], k=[1.4, 1.4, 1.0])
out["basis"] = p.wbv_exposure_basis(out["x"]["a_w"], out["y"]["a_w"], out["z"]["a_w"])
out["a8"] = p.daily_exposure(out["basis"], len(df) / fs)
print(json.dumps(out))
"""


def timed(cmd):
    """Run under /usr/bin/time -v: (wall s, CPU s, peak RSS MB, stdout)."""
    r = subprocess.run(["/usr/bin/time", "-v", *cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{cmd[0]} failed:\n{r.stderr[-2000:]}")

    def field(name):
        m = re.search(rf"{re.escape(name)}: ([0-9.:]+)", r.stderr)
        return m.group(1)

    parts = [float(x) for x in field("Elapsed (wall clock) time (h:mm:ss or m:ss)").split(":")]
    wall = sum(v * 60 ** i for i, v in enumerate(reversed(parts)))
    cpu = float(field("User time (seconds)")) + float(field("System time (seconds)"))
    rss = float(field("Maximum resident set size (kbytes)")) / 1024
    return wall, cpu, rss, r.stdout


def main():
    hours = float(sys.argv[1]) if len(sys.argv) > 1 else 1.0
    fs = float(sys.argv[2]) if len(sys.argv) > 2 else 1000.0
    here = os.path.dirname(os.path.abspath(__file__))
    wbv = sys.argv[3] if len(sys.argv) > 3 else os.path.join(here, "..", "target", "release", "wbv")
    with tempfile.TemporaryDirectory() as d:
        log = os.path.join(d, "peer.csv")
        n = write_log(log, hours, fs)
        print(f"log: {n} rows, {os.path.getsize(log) / 1e6:.0f} MB ({hours} h at {fs} Hz)")
        runs = {"wbv": [], "peer": []}
        outs = {}
        for _ in range(3):
            w = timed([wbv, "analyze", log, "--format", "json"])
            runs["wbv"].append(w[:3])
            outs["wbv"] = json.loads(w[3])
            p = timed([sys.executable, "-c", PEER, log, str(fs)])
            runs["peer"].append(p[:3])
            outs["peer"] = json.loads(p[3])
    best = {k: (min(r[0] for r in v), min(r[1] for r in v), max(r[2] for r in v)) for k, v in runs.items()}
    for k, label in (("wbv", "wbv analyze"), ("peer", "pandas + phonometry")):
        wall, cpu, rss = best[k]
        print(f"{label:22s} wall {wall:6.2f} s  CPU {cpu:6.2f} s  peak RSS {rss:7.1f} MB  (min of 3)")
    (ww, wc, wr), (pw, pc, pr) = best["wbv"], best["peer"]
    print(f"ratio peer / wbv: wall {pw / ww:.1f}x, CPU {pc / wc:.1f}x, memory {pr / wr:.0f}x")
    print("axis  metric   wbv        peer       rel. diff")
    for axis in "xyz":
        for m in ("a_w", "vdv", "mtvv"):
            a = outs["wbv"]["axes"][axis]["aw" if m == "a_w" else m]
            b = outs["peer"][axis][m]
            print(f"{axis:5s} {m:7s} {a:10.5f} {b:10.5f} {(a - b) / b:+.2%}")


if __name__ == "__main__":
    main()
