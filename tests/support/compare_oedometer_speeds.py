#!/usr/bin/env python3
"""Quasi-static check of two oedometer runs of one packing at two piston speeds
(docs/oedometer.md "Quasi-static check"): the largest |e - e'| / e' at equal
sigma_v over stated stress ranges, with e read exactly as the validation test
Oedometer.HalvingThePistonSpeedKeepsTheCurve reads it (tests/validation/
test_oedometer.cpp, e_at): sigma_v smoothed by a running mean over +-10
records, e at its first crossing of the stress (linear between records), on a
stress grid of ratio 1.02. Also the inertial number of the first run,
I = (v / H) d sqrt(rho / sigma), at the end's height (its largest at that stress).

    compare_oedometer_speeds.py RUN_FAST RUN_SLOW [--d 0.04] [--rho 2650]
"""
import argparse
import csv
import json
import math


def load(run):
    with open(run + "/timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    with open(run + "/summary.json") as f:
        v = json.load(f)["piston_velocity_m_per_s"]
    return v, [(float(r["sigma_v_Pa"]), float(r["void_ratio"]), float(r["height_m"])) for r in rows]


def e_at(r, sigma, half=10):
    n = len(r)
    s = []
    for k in range(n):
        lo, hi = max(0, k - half), min(n - 1, k + half)
        s.append(sum(r[j][0] for j in range(lo, hi + 1)) / (hi - lo + 1))
    for k in range(1, n):
        if s[k - 1] < sigma <= s[k]:
            t = (sigma - s[k - 1]) / (s[k] - s[k - 1])
            return r[k - 1][1] + t * (r[k][1] - r[k - 1][1])
    return None


def worst(a, b, lo, hi):
    w, s = 0.0, lo
    while s <= hi:
        x, y = e_at(a, s), e_at(b, s)
        if x is not None and y is not None:
            w = max(w, abs(x - y) / y)
        s *= 1.02
    return w


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("fast")
    ap.add_argument("slow")
    ap.add_argument("--d", type=float, default=0.04, help="grain diameter [m]")
    ap.add_argument("--rho", type=float, default=2650, help="grain density [kg/m^3]")
    ap.add_argument("--hi", type=float, default=13.5e3, help="top of the compared ranges [Pa]")
    a = ap.parse_args()
    va, ra = load(a.fast)
    vb, rb = load(a.slow)
    inertial = [va / ra[-1][2] * a.d * math.sqrt(a.rho / s) for s in (1e3, 4e3, a.hi)]
    print("v = %g, %g cm/s; I(v) at 1 / 4 / %g kPa: %s" % (va * 100, vb * 100, a.hi / 1e3,
                                                         " / ".join("%.1e" % i for i in inertial)))
    for lo in (1e3, 2e3, 4e3):
        print("  max |e - e'|/e' over %g-%g kPa: %.1f%%" % (lo / 1e3, a.hi / 1e3, 100 * worst(ra, rb, lo, a.hi)))
    print("  e at %g kPa: %.4f, %.4f" % (a.hi / 1e3, e_at(ra, a.hi), e_at(rb, a.hi)))


if __name__ == "__main__":
    main()
