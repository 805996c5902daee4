#!/usr/bin/env python3
"""Plots of one `wavecue maneuver` run: track x-y with a marker every few seconds (as the
paper's figures 3 and 4), speed, rpm and attitude against time.

usage: plot_maneuver.py RUN.csv NAME    -> RUN_track.png, RUN_time.png beside the CSV
"""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    path, name = sys.argv[1], sys.argv[2]
    d = read(path)
    if not d:
        sys.exit(f"{path}: no samples")
    base = path[:-4]
    t = d["time_s"]
    T = t[-1] - t[0]
    marker_every = 1.0 if T < 30 else (2.0 if T < 90 else 5.0)

    # Track: NED x north (up on the plot), y east (right).
    fig, ax = plt.subplots(figsize=(7, 7))
    ax.plot(d["y_m"], d["x_m"], "b-", lw=1, label="track")
    mk = [i for i, ti in enumerate(t) if abs((ti / marker_every) - round(ti / marker_every)) < 1e-6
          or (i > 0 and int(t[i - 1] / marker_every) != int(ti / marker_every))]
    ax.plot([d["y_m"][i] for i in mk], [d["x_m"][i] for i in mk], "bo", ms=3,
            label=f"every {marker_every:g} s")
    buoys = base + "_buoys.csv"
    if os.path.exists(buoys):
        b = read(buoys)
        ax.plot(b["y_m"], b["x_m"], "o", color="orange", ms=5, label="buoys")
    ax.set_xlabel("y east [m]")
    ax.set_ylabel("x north [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    ax.set_title(f"{name}: track")
    fig.tight_layout()
    fig.savefig(base + "_track.png", dpi=110)
    plt.close(fig)

    fig, axs = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    axs[0].plot(t, d["speed_kn"], "b-")
    axs[0].set_ylabel("speed [kn]")
    axs[1].plot(t, d["rpm"], "r-")
    axs[1].set_ylabel("engine [rpm]")
    axs[2].plot(t, d["roll_deg"], label="roll")
    axs[2].plot(t, d["pitch_deg"], label="pitch (bow up +)")
    axs[2].set_ylabel("attitude [deg]")
    axs[2].legend(loc="best")
    ax3 = axs[3]
    ax3.plot(t, d["throttle"], "k-", label="throttle")
    ax3.set_ylabel("throttle [-1..1]")
    ax3b = ax3.twinx()
    ax3b.plot(t, d["rudder_deg"], "g-", label="rudder")
    ax3b.set_ylabel("rudder [deg]", color="g")
    axs[3].set_xlabel("time [s]")
    for a in axs:
        a.grid(True, alpha=0.3)
    axs[0].set_title(f"{name}: speed, rpm, attitude, helm")
    fig.tight_layout()
    fig.savefig(base + "_time.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
