#!/usr/bin/env python3
"""SRM-0 against SRM-30 oedometer runs on a common stress range (seed 001, section 4).

Usage: mixture_contrast.py LO_PA HI_PA [--hull] --a NAME DIR [DIR ...] --b NAME DIR [DIR ...]

Each DIR is a `softgrain oedometer` run directory (timeseries.csv, summary.json).
Per run: void ratio at t1 and t2, sigma_v, K0 and Z at t2, the deepest
contact during the run over d (4 cm), the largest inertial number, and the
compaction index -de/dlog10(sigma_v) (least squares on the records with
LO <= sigma_v <= HI), so that both mixtures are compared over the same
stresses even when they stop at different ones. The void ratio is the box
one of summary.json's compaction index (piston height), or with --hull the
convex-hull one of seed 001. Per group: mean and
sample std; then the ratio of the mean indices B / A with the spread of the
per-seed ratios (runs paired in the given order). Standard library only.
"""
import csv
import json
import math
import statistics
import sys

D = 0.04  # [m] grain diameter of seed 001


def index_over(rows, lo, hi):
    pts = [(math.log10(s), e) for s, e in rows if lo <= s <= hi]
    if len(pts) < 3:
        return float("nan"), len(pts)
    mx = statistics.fmean(x for x, _ in pts)
    my = statistics.fmean(y for _, y in pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    sxy = sum((x - mx) * (y - my) for x, y in pts)
    return -sxy / sxx, len(pts)


def run_stats(path, lo, hi, column):
    with open(path + "/timeseries.csv") as f:
        rows = [(float(r["sigma_v_Pa"]), float(r[column])) for r in csv.DictReader(f)]
    with open(path + "/summary.json") as f:
        s = json.load(f)
    t1, t2 = s["t1"], s["t2"]
    rows_e = {"void_ratio": "void_ratio", "void_ratio_hull": "void_ratio_hull"}[column]
    ci, n = index_over(rows, lo, hi)
    return {
        "run": path, "stop": s["stop_reason"], "e_t1": t1[rows_e], "e_t2": t2[rows_e],
        "sigma_t2_kPa": t2["sigma_v_Pa"] / 1e3, "K0_t2": t2["K0"], "Z_t2": t2["z"], "Z_t1": t1["z"],
        "depth_over_d": s["max_penetration_during_run_m"] / D, "I_max": s["max_inertial_number"],
        "ci": ci, "points": n, "wall_s": s["wall_clock_s"],
    }


def mean_std(v):
    return statistics.fmean(v), (statistics.stdev(v) if len(v) > 1 else 0.0)


def main(argv):
    if len(argv) < 7 or "--a" not in argv or "--b" not in argv:
        sys.exit(__doc__)
    lo, hi = float(argv[1]), float(argv[2])
    column = "void_ratio_hull" if "--hull" in argv else "void_ratio"
    ia, ib = argv.index("--a"), argv.index("--b")
    groups = {argv[ia + 1]: argv[ia + 2:ib], argv[ib + 1]: argv[ib + 2:]}
    keys = ["e_t1", "e_t2", "sigma_t2_kPa", "K0_t2", "Z_t1", "Z_t2", "depth_over_d", "I_max", "ci", "wall_s"]
    means = {}
    print(f"compaction index over {lo / 1e3:g}-{hi / 1e3:g} kPa ({column})")
    print("| run | stop | " + " | ".join(keys) + " |")
    print("|---" * (len(keys) + 2) + "|")
    for name, dirs in groups.items():
        stats = [run_stats(d, lo, hi, column) for d in dirs]
        for r in stats:
            print(f"| {r['run']} | {r['stop']} | " + " | ".join(f"{r[k]:.4g}" for k in keys) + " |")
        ms = {k: mean_std([r[k] for r in stats]) for k in keys}
        print(f"| **{name}** mean +- std | | " + " | ".join(f"{m:.4g} +- {s:.2g}" for m, s in ms.values()) + " |")
        means[name] = [r["ci"] for r in stats]
    a, b = (means[n] for n in groups)
    ratios = [y / x for x, y in zip(a, b)]
    rm, rs = mean_std(ratios)
    print(f"ratio of mean indices {list(groups)[1]} / {list(groups)[0]}: {statistics.fmean(b) / statistics.fmean(a):.3f};"
          f" per-seed ratios {', '.join(f'{r:.3f}' for r in ratios)} (mean {rm:.3f} +- {rs:.3f})")


if __name__ == "__main__":
    main(sys.argv)
