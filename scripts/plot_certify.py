#!/usr/bin/python3
"""Plots and independent re-computation for `wavecue certify` reports.

  plot_certify.py REPORT_DIR [--docs DOCS_IMG_DIR]   one PNG per scenario (every DoF and every
                                                     leg against its limits)
  plot_certify.py --check REPORT_DIR                 recomputes every figure of summary.json from
                                                     the CSVs (differences of the emitted setpoints
                                                     at the cycle period, within enabled spans)
                                                     and exits 1 if any disagrees or any limit is
                                                     exceeded in the CSV.
"""
import argparse, csv, json, math, os, sys

import numpy as np

DOF = ["surge", "sway", "heave", "roll", "pitch", "yaw"]


def load(path):
    with open(path) as f:
        r = csv.DictReader(f)
        rows = list(r)
    cols = {k: np.array([float(x[k]) if k not in ("state", "drive") else 0.0 for x in rows]) for k in rows[0]
            if k not in ("state", "drive")}
    cols["state"] = np.array([x["state"] for x in rows])
    cols["drive"] = np.array([x["drive"] for x in rows])
    return cols


def spans(c):
    """Index ranges of enabled spans (drive != disable), split at span_start."""
    on = c["drive"] != "disable"
    out, start = [], None
    for i in range(len(on)):
        if on[i] and (start is None or c["span_start"][i] == 1):
            if start is not None:
                out.append((start, i))
            start = i
        elif not on[i] and start is not None:
            out.append((start, i))
            start = None
    if start is not None:
        out.append((start, len(on)))
    return out


def diffs(x, T, s0, s1):
    """First/second/third differences of x[s0:s1], the samples before s0 taken equal to x[s0]."""
    seg = np.concatenate([[x[s0]] * 3, x[s0:s1]])
    v = np.diff(seg) / T
    a = np.diff(v) / T
    j = np.diff(a) / T
    return v[2:], a[1:], j


def recompute(c, T):
    peaks = {}
    pose = [c[k] for k in ("x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad")]
    legs = [c["l%d_m" % i] for i in range(6)]
    eng = c["state"] == "ENGAGED"
    for i, d in enumerate(DOF):
        pv = pa = pj = 0.0
        for s0, s1 in spans(c):
            v, a, j = diffs(pose[i], T, s0, s1)
            pv, pa, pj = max(pv, np.abs(v).max()), max(pa, np.abs(a).max()), max(pj, np.abs(j).max())
        peaks[d] = dict(pos=float(np.abs(pose[i][eng]).max()) if eng.any() else 0.0, vel=pv, acc=pa, jerk=pj)
    lmin, lmax, ls, la = 1e9, -1e9, 0.0, 0.0
    for s0, s1 in spans(c):
        for l in legs:
            v, a, _ = diffs(l, T, s0, s1)
            lmin, lmax = min(lmin, l[s0:s1].min()), max(lmax, l[s0:s1].max())
            ls, la = max(ls, np.abs(v).max()), max(la, np.abs(a).max())
    peaks["legs"] = dict(min=lmin, max=lmax, speed=ls, acc=la)
    return peaks


def check(report):
    summary = json.load(open(os.path.join(report, "summary.json")))
    T = summary["period_s"]
    bad = 0
    for s in summary["scenarios"]:
        c = load(os.path.join(report, s["csv"]))
        p = recompute(c, T)
        lim = {r["quantity"]: r for r in s["limits"]}
        pairs = []
        for i, d in enumerate(DOF):
            k = 180 / math.pi if i >= 3 else 1.0
            pairs += [(d + " |position| engaged (Table 1)", p[d]["pos"] * k),
                      (d + " |velocity|", p[d]["vel"] * k),
                      (d + " |acceleration|", p[d]["acc"] * k),
                      (d + " |jerk|", p[d]["jerk"] * k)]
        pairs += [("leg length min (stroke - margin)", p["legs"]["min"]),
                  ("leg length max (stroke - margin)", p["legs"]["max"]),
                  ("leg |speed|", p["legs"]["speed"]), ("leg |acceleration|", p["legs"]["acc"])]
        for q, val in pairs:
            r = lim[q]
            # The C++ monitor and this script difference the same printed samples (17 digits).
            tol = 1e-6 * max(1.0, abs(r["peak"])) + (1e-3 if "jerk" in q else 0.0) * max(1.0, abs(r["peak"]))
            agree = abs(val - r["peak"]) <= tol
            lower = q.startswith("leg length min")
            within = (val >= r["limit"] - 1e-9) if lower else (val <= r["limit"] * (1 + 1e-9) + 1e-12)
            if not agree or not within:
                bad += 1
                print("%s: %s: recomputed %.9g, report %.9g, limit %.9g%s" % (
                    s["name"], q, val, r["peak"], r["limit"], "" if agree else "  DISAGREE"))
    print("check: %d scenarios, %d problems" % (len(summary["scenarios"]), bad))
    return 1 if bad else 0


def plot(report, docs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    summary = json.load(open(os.path.join(report, "summary.json")))
    for s in summary["scenarios"]:
        c = load(os.path.join(report, s["csv"]))
        lim = {r["quantity"]: r for r in s["limits"]}
        t = c["t_s"]
        fig, ax = plt.subplots(4, 2, figsize=(12, 11), sharex=True)
        names = ("x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad")
        cue_names = ("cue_x_m", "cue_y_m", "cue_z_m", "cue_roll_rad", "cue_pitch_rad", "cue_yaw_rad")
        for i, d in enumerate(DOF):
            a = ax[i // 2][i % 2]
            k = 180 / math.pi if i >= 3 else 1.0
            cue = np.clip(np.nan_to_num(c[cue_names[i]] * k, nan=0.0), -3 * lim[d + " |position| engaged (Table 1)"]["limit"],
                          3 * lim[d + " |position| engaged (Table 1)"]["limit"])
            a.plot(t, cue, color="0.75", lw=0.6, label="cue (clipped to 3x for the plot)")
            a.plot(t, c[names[i]] * k, lw=1.0, label="emitted setpoint")
            L = lim[d + " |position| engaged (Table 1)"]["limit"]
            a.axhline(L, color="r", ls="--", lw=0.8)
            a.axhline(-L, color="r", ls="--", lw=0.8, label="Table 1 limit")
            r = lim[d + " |acceleration|"]
            a.set_title("%s (%s): peak acc %.3g / %.3g %s" % (d, "deg" if i >= 3 else "m", r["peak"], r["limit"], r["unit"]), fontsize=9)
            if i == 0:
                a.legend(fontsize=7, loc="upper right")
        a = ax[3][0]
        for i in range(6):
            a.plot(t, c["l%d_m" % i], lw=0.8, label="leg %d" % i)
        a.axhline(lim["leg length min (stroke - margin)"]["limit"], color="r", ls="--", lw=0.8)
        a.axhline(lim["leg length max (stroke - margin)"]["limit"], color="r", ls="--", lw=0.8)
        a.set_title("legs (m) against the usable stroke", fontsize=9)
        a.legend(fontsize=6, ncol=3)
        a.set_xlabel("t (s)")
        a = ax[3][1]
        T = summary["period_s"]
        for i in range(6):
            l = c["l%d_m" % i]
            v = np.concatenate([[0], np.diff(l) / T])
            v[c["drive"] == "disable"] = 0
            v[c["span_start"] == 1] = 0
            a.plot(t, v, lw=0.6)
        Ls = lim["leg |speed|"]["limit"]
        a.axhline(Ls, color="r", ls="--", lw=0.8)
        a.axhline(-Ls, color="r", ls="--", lw=0.8)
        a.set_title("leg speeds (m/s) against the limit", fontsize=9)
        a.set_xlabel("t (s)")
        fig.suptitle("%s — %s — %s" % (s["name"], "PASS" if s["pass"] else "FAIL", s["description"]), fontsize=10)
        fig.tight_layout()
        out = os.path.join(report, s["name"] + ".png")
        fig.savefig(out, dpi=80)
        if docs and s["name"] in ("turn", "steps_corners", "estop_in_turn", "hostile_seed1", "phys_turn", "phys_sea_state5"):
            fig.savefig(os.path.join(docs, "safety_certify_%s.png" % s["name"]), dpi=70)
        plt.close(fig)
    print("plots written to", report)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("report")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--docs", default=None)
    a = ap.parse_args()
    sys.exit(check(a.report) if a.check else plot(a.report, a.docs) or 0)
