#!/usr/bin/env python3
"""Tables of the effect-size scripts (standard library only).

table.py k0 OUT: K0 at 10 and 100 kPa against mu_w, mean +- std over packings.
table.py hertz OUT: for each linear k_n, the SSE of the change of e against the
Hertz truth's mean on the calibration ranges (0.5-5 and 1-10 kPa) and the RMS
misfit on the held-out ranges (2-20 and 5-50 kPa), as diagnose compares them
(compare = "change": e minus e at the series' first stress).
"""
import csv
import glob
import math
import statistics as st
import sys


def at(rows, key, stress):
    """key at sigma_v = stress [Pa], linear between the rows that bracket it."""
    prev = None
    for r in rows:
        s = float(r["sigma_v_Pa"])
        if s >= stress and prev is not None:
            s0 = float(prev["sigma_v_Pa"])
            f = (stress - s0) / (s - s0)
            return float(prev[key]) + f * (float(r[key]) - float(prev[key]))
        if s < stress:
            prev = r
    return math.nan


def runs(out, tag):
    return [list(csv.DictReader(open(f))) for f in sorted(glob.glob(f"{out}/o_{tag}_*/timeseries.csv"))]


def pm(xs):
    return f"{st.mean(xs):.3f} +- {st.stdev(xs):.3f}"


def k0_table(out):
    walls = sorted({p.split("/o_")[1].rsplit("_", 1)[0] for p in glob.glob(out + "/o_*/timeseries.csv")}, key=float)
    print("| mu_w | K0 at 10 kPa | K0 at 100 kPa | e(10 kPa) - e(100 kPa) | packings |\n|---|---|---|---|---|")
    for w in walls:
        rs = runs(out, w)
        k10 = [at(r, "sigma_h_Pa", 1e4) / 1e4 for r in rs]
        k100 = [at(r, "sigma_h_Pa", 1e5) / 1e5 for r in rs]
        de = [at(r, "void_ratio", 1e4) - at(r, "void_ratio", 1e5) for r in rs]
        print(f"| {w} | {pm(k10)} | {pm(k100)} | {pm(de)} | {len(rs)} |")


def log_grid(lo, hi):
    return [lo * (hi / lo) ** (i / 8) for i in range(9)]


SERIES = {"lo": log_grid(500, 5000), "mid": log_grid(1000, 10000), "hi": log_grid(2000, 20000), "hi50": log_grid(5000, 50000)}


def mean_change(rs, name):
    """The mean over packings of e(sigma) - e(first sigma) on a series' stresses."""
    curves = [[at(r, "void_ratio", s) - at(r, "void_ratio", SERIES[name][0]) for s in SERIES[name]] for r in rs]
    return [sum(c[i] for c in curves) / len(curves) for i in range(9)], curves


def rms(a, b):
    """nan where a run stopped below the range (the penetration bound)."""
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)) / len(a))


def hertz_table(out):
    truth = runs(out, "hertz_3.34e7")
    ref = {k: mean_change(truth, k) for k in SERIES}
    for k, (_, curves) in ref.items():
        sd = st.stdev([c[-1] for c in curves])
        print(f"Hertz truth {k}: change of e over the series {ref[k][0][-1]:.4f}, std over {len(curves)} packings {sd:.4f}")
    tags = sorted({p.split("/o_")[1].rsplit("_", 1)[0] for p in glob.glob(out + "/o_linear_*/timeseries.csv")},
                  key=lambda t: float(t.split("_")[1]))
    print("| linear k_n | SSE on 0.5-5 and 1-10 kPa | RMS misfit 2-20 kPa | RMS misfit 5-50 kPa |\n|---|---|---|---|")
    for t in tags:
        rs = runs(out, t)
        m = {k: mean_change(rs, k)[0] for k in SERIES}
        sse = sum((x - y) ** 2 for k in ("lo", "mid") for x, y in zip(m[k], ref[k][0]))
        print(f"| {t.split('_')[1]} | {sse:.3g} | {rms(m['hi'], ref['hi'][0]):.4f} | {rms(m['hi50'], ref['hi50'][0]):.4f} |")


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("k0", "hertz"):
        sys.exit("usage: table.py k0|hertz OUT")
    (k0_table if sys.argv[1] == "k0" else hertz_table)(sys.argv[2])
