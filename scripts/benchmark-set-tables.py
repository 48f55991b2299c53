#!/usr/bin/env python3
"""The results tables of docs/integration.md section 8 from a CSV that
build/bench/BenchmarkSetBench wrote (--csv): per model, wall time [s] / RMS
tip error [% of the peak] for every method and accuracy ("failed" for a run
that failed, "-" for one not run; the spinning body's largest angular
momentum drift in brackets).

    python3 scripts/benchmark-set-tables.py docs/images/benchmark-set.csv
"""
import csv
import math
import sys

MODELS = {
    "flagship": "8 s", "spinup": "20 s", "swing": "5 s", "fold": "4 s",
    "lift": "2 s", "spinning": "2 s", "pendulum": "2 s",
}


def g(x):
    return "%.3g" % x


def main(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    models = []
    for r in rows:
        if r["model"] not in models:
            models.append(r["model"])
    for m in models:
        mr = [r for r in rows if r["model"] == m]
        ref = [r for r in mr if r["status"] == "reference"]
        accs = sorted({float(r["accuracy"]) for r in mr if r["status"] != "reference"},
                      reverse=True)
        methods = []
        for r in mr:
            if r["status"] != "reference" and r["method"] not in methods:
                methods.append(r["method"])
        head = "**%s** (%s simulated" % (m, MODELS.get(m, r["simulated_s"] + " s"))
        if ref:
            head += "; reference %s %s: %s s, %s steps" % (
                ref[0]["method"].replace("rk-merson", "RK-Merson"),
                "%.0e" % float(ref[0]["accuracy"]), g(float(ref[0]["wall_s"])),
                ref[0]["steps"])
        head += "). Wall time [s] / RMS error of the tip history [% of the peak]"
        drift = m == "spinning"
        if drift:
            head += "; the largest angular momentum drift |H - H0| / |H0| in brackets"
        print(head + ":\n")
        print("| method | " + " | ".join("%.0e" % a for a in accs) + " |")
        print("|---|" + "---|" * len(accs))
        for meth in methods:
            cells = []
            for a in accs:
                c = [r for r in mr if r["method"] == meth and float(r["accuracy"]) == a]
                if not c:
                    cells.append("")
                    continue
                r = c[0]
                if r["status"] == "ok":
                    cell = "%s / %s" % (g(float(r["wall_s"])), g(100 * float(r["rms_error"])))
                    d = float(r["momentum_drift"])
                    if drift and math.isfinite(d):
                        cell += " (%.1e)" % d
                elif r["status"] == "skipped":
                    cell = "-"
                else:
                    cell = r["status"]
                cells.append(cell)
            print("| %s | %s |" % (meth, " | ".join(cells)))
        print()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: benchmark-set-tables.py FILE.csv")
    main(sys.argv[1])
