#!/usr/bin/env python3
"""Tables of the effect-size scripts (standard library only).

table.py k0 OUT: K0 at 10 and 100 kPa against mu_w, mean +- std over packings.
table.py visc OUT: the change of e from 10 to 30 and to 100 kPa of elastic and Maxwell rubber
(tau 0.01, 0.1, 1 s) at 3 and 30 cm/s, mean +- std over packings, and its difference from the
elastic rubber's on the same packing at the same speed (rubber_viscosity.sh).
table.py defo OUT: the change of e from 10 kPa of EFG rubber and of disc rubber at each
contact.disk.kn, 20/40/60% rubber (deformable_rubber.sh); for each k_n, the SSE against the EFG
mean on the 20% curve and the RMS misfit on the 40% and 60% curves (compare = "change").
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
    """mean +- std; runs that stopped below the stress (nan) are left out, and counted."""
    ok = [x for x in xs if not math.isnan(x)]
    if len(ok) < 2:
        return f"({len(ok)} of {len(xs)} reached it)"
    tail = "" if len(ok) == len(xs) else f" ({len(ok)} of {len(xs)})"
    return f"{st.mean(ok):.3f} +- {st.stdev(ok):.3f}{tail}"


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


SERIES = {"lo": log_grid(500, 5000), "mid": log_grid(1000, 10000), "hi": log_grid(2000, 20000), "hi50": log_grid(5000, 50000),
          "defo": log_grid(1e4, 1e5)}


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


RUBBERS = (("e", "elastic"), ("0.01", "tau 0.01 s"), ("0.1", "tau 0.1 s"), ("1", "tau 1 s"))


def vs_elastic(out, values, header):
    """One row per speed and rubber: values(tag) gives each packing's list of numbers; the
    cells are their mean +- std, then their difference from the elastic rubber's on the same
    packing at the same speed."""
    n = len(header)
    print("| speed [m/s] | rubber | " + " | ".join(header) + " |\n|---|---|" + "---|" * n)
    for v in ("0.03", "0.3"):
        elastic = values(f"{v}_e")
        for tag, name in RUBBERS:
            d = values(f"{v}_{tag}")
            cells = [pm([x[i] for x in d]) if d else "" for i in range(n // 2)]
            diff = ["" if tag == "e" else pm([x[i] - y[i] for x, y in zip(d, elastic)]) for i in range(n // 2)]
            print(f"| {v} | {name} | " + " | ".join(cells + diff) + " |")


def visc_table(out):
    def drops(tag):
        return [[at(r, "void_ratio", 1e4) - at(r, "void_ratio", s) for s in (3e4, 1e5)] for r in runs(out, tag)]

    def creeps(tag):  # with a hold (HOLD_STRESS): e at its start minus e at its end
        hs = [[float(x["void_ratio"]) for x in r if x["branch"] == "hold"] for r in runs(out, tag)]
        return [[h[0] - h[-1]] for h in hs if h]

    vs_elastic(out, drops, ["e(10) - e(30 kPa)", "e(10) - e(100 kPa)", "minus elastic's, same packing: 10-30", "10-100"])
    if creeps("0.03_e"):
        vs_elastic(out, creeps, ["creep in the hold, e(start) - e(end)", "minus elastic's, same packing"])
    fast, slow = drops("0.3_e"), drops("0.03_e")
    print("elastic rubber, 30 minus 3 cm/s on the same packing: 10-30 kPa %s, 10-100 kPa %s (%d packings)" %
          (pm([x[0] - y[0] for x, y in zip(fast, slow)]), pm([x[1] - y[1] for x, y in zip(fast, slow)]), len(fast)))


def defo_table(out):
    fractions = ("0.2", "0.4", "0.6")
    truth = {f: mean_change(runs(out, f"soft_{f}"), "defo") for f in fractions}
    print("| rubber | " + " | ".join(f"{f}: e(100) - e(10 kPa)" for f in fractions) + " | SSE on 20% | RMS misfit 40% | 60% |")
    print("|---|---|---|---|---|---|---|")
    print("| EFG | " + " | ".join(pm([c[-1] for c in truth[f][1]]) for f in fractions) + " | | | |")
    kns = sorted({p.split("/o_disk")[1].split("_")[0] for p in glob.glob(out + "/o_disk*/timeseries.csv")}, key=float)
    for k in kns:
        m = {f: mean_change(runs(out, f"disk{k}_{f}"), "defo") for f in fractions}
        sse = sum((x - y) ** 2 for x, y in zip(m["0.2"][0], truth["0.2"][0]))
        print(f"| disc k_n {k} | " + " | ".join(pm([c[-1] for c in m[f][1]]) for f in fractions) +
              f" | {sse:.3g} | {rms(m['0.4'][0], truth['0.4'][0]):.4f} | {rms(m['0.6'][0], truth['0.6'][0]):.4f} |")


if __name__ == "__main__":
    tables = {"k0": k0_table, "hertz": hertz_table, "visc": visc_table, "defo": defo_table}
    if len(sys.argv) != 3 or sys.argv[1] not in tables:
        sys.exit("usage: table.py k0|hertz|visc|defo OUT")
    tables[sys.argv[1]](sys.argv[2])
