#!/usr/bin/python3
"""Leg forces against time from a certification report's <scenario>_forces.csv (wavecue certify
with a `forces:` block, or WAVECUE_CERTIFY_FORCES=all), for docs/platsim.md.

usage: plot_platsim.py REPORT_DIR SCENARIO OUT.png [--t0 S --t1 S]
Reads REPORT_DIR/summary.json (limit, source) and REPORT_DIR/SCENARIO_forces.csv (the model's
leg forces, pose and specific force at the head, every cycle) and REPORT_DIR/SCENARIO.csv (the
emitted setpoints, for the state)."""
import argparse, csv, json, math, os, sys

import numpy as np


def load(path):
    with open(path) as f:
        r = csv.DictReader(f)
        rows = list(r)
    out = {}
    for k in rows[0]:
        try:
            out[k] = np.array([float(x[k]) for x in rows])
        except ValueError:
            out[k] = np.array([x[k] for x in rows])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("report")
    ap.add_argument("scenario")
    ap.add_argument("out")
    ap.add_argument("--t0", type=float, default=None)
    ap.add_argument("--t1", type=float, default=None)
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    summary = json.load(open(os.path.join(a.report, "summary.json")))
    sc = [s for s in summary["scenarios"] if s["name"] == a.scenario]
    if not sc or "forces" not in sc[0]:
        sys.exit("%s: no scenario %s with a force check" % (a.report, a.scenario))
    s = sc[0]
    lim = s["forces"]["limit_N"]
    f = load(os.path.join(a.report, s["forces"]["csv"]))
    t = f["t_s"]
    m = np.ones_like(t, dtype=bool)
    if a.t0 is not None:
        m &= t >= a.t0
    if a.t1 is not None:
        m &= t <= a.t1
    fig, ax = plt.subplots(3, 1, figsize=(11, 9), sharex=True, gridspec_kw=dict(height_ratios=[3, 1.4, 1.4]))
    for i in range(6):
        ax[0].plot(t[m], f["f%d_N" % i][m] / 1e3, lw=0.9, label="leg %d (max |F| %.2f kN)" % (i, s["forces"]["legs"][i]["max_abs_N"] / 1e3))
    ax[0].axhline(lim / 1e3, color="r", ls="--", lw=0.9, label="limit +-%.1f kN" % (lim / 1e3))
    ax[0].axhline(-lim / 1e3, color="r", ls="--", lw=0.9)
    ax[0].set_ylabel("actuator force, kN (+ pushes)")
    ax[0].legend(fontsize=7, ncol=2, loc="upper right")
    ax[0].set_title("%s: leg forces from the Simbody platform model (500 kg payload)" % s["name"], fontsize=10)
    ax[0].grid(alpha=0.3)
    for k, lab in (("x_m", "surge"), ("y_m", "sway"), ("z_m", "heave")):
        ax[1].plot(t[m], f[k][m] * 1e3, lw=0.9, label=lab)
    ax[1].set_ylabel("model pose, mm")
    ax[1].legend(fontsize=7, loc="upper right")
    ax[1].grid(alpha=0.3)
    for k, lab in (("roll_rad", "roll"), ("pitch_rad", "pitch"), ("yaw_rad", "yaw")):
        ax[2].plot(t[m], f[k][m] * 180 / math.pi, lw=0.9, label=lab)
    ax[2].set_ylabel("model attitude, deg")
    ax[2].set_xlabel("t, s")
    ax[2].legend(fontsize=7, loc="upper right")
    ax[2].grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
