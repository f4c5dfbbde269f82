#!/usr/bin/env python3
"""The text's checks of the ramp readings (docs/thesis-decisions.md, section 10).

Drift-free: influent pH and the pH-7 base flow at AF = 2 L/min, 298 K, at the start and end
of each reading of Table 6.3 (an independent bisection on the charge balance of SPEC 1.1).
Closed loop: with --pmbc PATH, runs `pmbc run --scenario ramp --ramp-reading R --seed 747`
and averages the base flow over 100-300 s and 1500-1800 s, the influent pH over 0-30 s and
1500-1600 s.

    python3 scripts/ramp_readings.py --pmbc build/app/pmbc
"""
import argparse
import csv
import math
import os
import subprocess
import tempfile

R = 1.987  # cal/(mol K)
START = (0.053, 0.005, 0.0075, 5000.0)
READINGS = {
    "table": (0.041, 0.01, 0.0005, 7000.0),
    "text": (0.053 * (1 - 0.225), 0.005 * (1 + 0.82), 0.0075 * (1 - 0.965), 5000.0 * 1.4),
    "table-ocr": (0.01, 0.01, 0.0005, 7000.0),
}


def kw(t):
    return 10 ** -(38.42818 - 0.1305219 * t + 0.00016287 * t * t)


def ph(wa, sa, salt, base, dg, t=298.0):
    ka, w = math.exp(-dg / (R * t)), kw(t)
    lo, hi = -1.0, 15.0
    for _ in range(200):
        p = 0.5 * (lo + hi)
        h = 10 ** -p
        f = h + base - sa - w / h - (ka * wa - h * salt) / (ka + h)
        lo, hi = (p, hi) if f > 0 else (lo, p)
    return p


def base_flow_for_ph7(wa, sa, salt, dg, af=2.0, bc=0.1):
    lo, hi = 0.0, 5.0
    for _ in range(100):
        bf = 0.5 * (lo + hi)
        d = af / (af + bf)
        if ph(wa * d, sa * d, salt * d, bc * bf / (af + bf), dg) < 7.0:
            lo = bf
        else:
            hi = bf
    return bf


def mean(rows, col, t0, t1):
    v = [float(r[col]) for r in rows if t0 <= float(r["time_s"]) < t1]
    return sum(v) / len(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pmbc", help="path of the pmbc executable (adds the closed-loop figures)")
    args = ap.parse_args()
    b0 = base_flow_for_ph7(*START)
    p0 = ph(*START[:3], 0.0, START[3])
    for name, end in READINGS.items():
        b1 = base_flow_for_ph7(*end)
        p1 = ph(*end[:3], 0.0, end[3])
        line = (f"{name:9s} drift-free: influent pH {p0:.2f} -> {p1:.2f}, "
                f"pH-7 base flow {b0:.4f} -> {b1:.4f} L/min ({100 * (b1 / b0 - 1):+.1f} %)")
        if args.pmbc:
            with tempfile.TemporaryDirectory() as d:
                out = os.path.join(d, "ramp.csv")
                subprocess.run([args.pmbc, "run", "--scenario", "ramp", "--ramp-reading", name,
                                "--seed", "747", "--out", out], check=True, stdout=subprocess.DEVNULL)
                rows = list(csv.DictReader(open(out)))
            bf = mean(rows, "base_flow_lpm", 1500, 1800) / mean(rows, "base_flow_lpm", 100, 300) - 1
            dph = mean(rows, "ph_in", 1500, 1600) - mean(rows, "ph_in", 0, 30)
            line += f"; closed loop seed 747: base flow {100 * bf:+.1f} %, influent pH {dph:+.2f}"
        print(line)


if __name__ == "__main__":
    main()
