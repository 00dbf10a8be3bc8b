#!/usr/bin/env python3
"""Does the t2 pore size distribution lie left of t1? (seed 001, section 5)

Usage: pore_shift.py COMPARE_DIR [COMPARE_DIR ...]

Each COMPARE_DIR is the output of `softgrain pores --compare t1.h5 t2.h5 -o DIR`
(DIR/a/pores.csv is t1, DIR/b/pores.csv is t2). The counted pores of all
directories are pooled per state. Printed: pore counts, mean and median
inscribed radius [mm], the share below 2 mm, the one-sided KS statistic
D+ = max(F_t2 - F_t1) (> 0: t2 has more small pores), and one-sided
permutation p-values (20000 label shuffles, seeded) for the median and for
D+. Standard library only.
"""
import bisect
import csv
import random
import statistics
import sys


def radii_mm(path):
    with open(path) as f:
        return [float(r["r_m"]) * 1e3 for r in csv.DictReader(f) if r["counted"] == "1"]


def d_plus(t1, t2):
    s1, s2 = sorted(t1), sorted(t2)
    return max(bisect.bisect_right(s2, x) / len(s2) - bisect.bisect_right(s1, x) / len(s1) for x in s1 + s2)


def main(dirs):
    t1 = [r for d in dirs for r in radii_mm(d + "/a/pores.csv")]
    t2 = [r for d in dirs for r in radii_mm(d + "/b/pores.csv")]
    med = statistics.median(t1) - statistics.median(t2)
    dp = d_plus(t1, t2)
    rng = random.Random(1)
    pool, n, shuffles = t1 + t2, len(t1), 20000
    above_med = above_dp = 0
    for _ in range(shuffles):
        rng.shuffle(pool)
        a, b = pool[:n], pool[n:]
        above_med += statistics.median(a) - statistics.median(b) >= med
        above_dp += d_plus(a, b) >= dp
    for name, r in (("t1", t1), ("t2", t2)):
        below = sum(x < 2 for x in r) / len(r)
        print(f"{name}: {len(r)} pores, mean {statistics.mean(r):.3f} mm, median {statistics.median(r):.3f} mm, "
              f"below 2 mm {100 * below:.1f}%")
    print(f"median t1 - t2 = {med:.3f} mm (one-sided permutation p = {above_med / shuffles:.4f})")
    print(f"D+ = max(F_t2 - F_t1) = {dp:.3f} (one-sided permutation p = {above_dp / shuffles:.4f})")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
