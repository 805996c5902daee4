#!/usr/bin/env python3
"""Pictures for docs/kinematics.md, drawn from the real code's output (no kinematics here
except placing the platform joints of a pose for drawing):

  kinematics_geometry.png   base/platform joints and legs at home and at a tilted pose
  kinematics_workspace.png  reachable region of every pair of DoFs in the Table 1 box
  kinematics_corners.png    largest reachable fraction along each of the 64 corner directions

Usage: scripts/plot_workspace.py [--wavecue build-kin/src/app/wavecue] [--config FILE]
                                 [--out docs/img] [--steps 41]
"""
import argparse
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def find_wavecue():
    for d in sorted(os.listdir(ROOT)):
        p = os.path.join(ROOT, d, "src", "app", "wavecue")
        if d.startswith("build") and os.access(p, os.X_OK):
            return p
    sys.exit("wavecue binary not found; pass --wavecue")


def run(exe, args, config):
    cmd = [exe] + args + (["--config", config] if config else [])
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def rot(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def draw_pose(ax, plat, pose_deg, title, ik):
    b = np.array(plat["base_m"])
    a = np.array(plat["platform_m"])
    h = plat["home_height_m"]
    x, y, z, r, p, yw = pose_deg
    R = rot(math.radians(r), math.radians(p), math.radians(yw))
    top = (R @ a.T).T + np.array([x, y, z - h])
    # Plot with "up" = -z so the picture is the right way up (frames are FRD, z down).
    up = lambda v: -v  # noqa: E731
    ax.plot(*np.c_[b[:, 0], b[:, 1], up(b[:, 2])][list(range(6)) + [0]].T, "k-", lw=1)
    ax.plot(*np.c_[top[:, 0], top[:, 1], up(top[:, 2])][list(range(6)) + [0]].T, "b-", lw=1.5)
    ok = ik["check"]["stroke_margin_m"]
    for i in range(6):
        col = "tab:green" if ok[i] > 0 else "tab:red"
        ax.plot([b[i, 0], top[i, 0]], [b[i, 1], top[i, 1]], [up(b[i, 2]), up(top[i, 2])],
                color=col, lw=3)
        mid = 0.5 * (b[i] + top[i])
        ax.text(mid[0], mid[1], up(mid[2]), f" {i}", fontsize=9)
        ax.text(b[i, 0], b[i, 1], up(b[i, 2]) - 0.04, f"b{i}", fontsize=7, color="k")
    ax.quiver(0, 0, 0, 0.3, 0, 0, color="k", arrow_length_ratio=0.15)
    ax.text(0.32, 0, 0, "x fwd", fontsize=8)
    ax.quiver(0, 0, 0, 0, 0.3, 0, color="k", arrow_length_ratio=0.15)
    ax.text(0, 0.32, 0, "y stbd", fontsize=8)
    legs = ", ".join(f"{v:.3f}" for v in ik["legs_m"])
    ax.set_title(f"{title}\nlegs [m]: {legs}\nreachable: {ik['reachable']}", fontsize=9)
    ax.set_xlim(-0.7, 0.7)
    ax.set_ylim(-0.7, 0.7)
    # (x, y, height) is left-handed because F is FRD; inverting y keeps the picture unmirrored
    # (we look from starboard, forward is to the right).
    ax.invert_yaxis()
    ax.set_zlim(0, 0.8)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("height = -z [m]")
    ax.view_init(elev=18, azim=-60)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--wavecue", default=None)
    ap.add_argument("--config", default=None)
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "img"))
    ap.add_argument("--steps", type=int, default=41)
    o = ap.parse_args()
    exe = o.wavecue or find_wavecue()
    os.makedirs(o.out, exist_ok=True)

    plat = run(exe, ["platform"], o.config)
    poses = [((0, 0, 0, 0, 0, 0), "home"), ((0, 0, 0, 0, 25, 0), "pitch +25 deg (front up)"),
             ((0.0, 0.0, 0.03, 15, -15, 20), "roll 15, pitch -15, yaw 20 deg, heave +0.03 m")]
    fig = plt.figure(figsize=(16, 5.5))
    for k, (q, t) in enumerate(poses):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        ik = run(exe, ["ik", "--pose", " ".join(str(v) for v in q)], o.config)
        draw_pose(ax, plat, q, t, ik)
    fig.suptitle(f"{plat['name']}: base (black), platform (blue), legs (green = inside the "
                 "stroke margin, red = outside); leg numbers at mid-leg", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    fig.savefig(os.path.join(o.out, "kinematics_geometry.png"), dpi=110)
    plt.close(fig)

    ws = run(exe, ["workspace", "--steps", str(o.steps)], o.config)
    lim = ws["limits"]
    units = {"surge": "surge_m", "sway": "sway_m", "heave": "heave_m", "roll": "roll_deg",
             "pitch": "pitch_deg", "yaw": "yaw_deg"}
    fig, axs = plt.subplots(3, 5, figsize=(17, 10))
    for ax, pr in zip(axs.flat, ws["pairs"]):
        a, b = pr["dofs"]
        la, lb = lim[units[a]], lim[units[b]]
        g = np.array(pr["grid"])
        ax.imshow(g.T, origin="lower", extent=[-la, la, -lb, lb], aspect="auto",
                  cmap="RdYlGn", vmin=0, vmax=1)
        ax.set_xlabel(f"{a} [{units[a].split('_')[1]}]")
        ax.set_ylabel(f"{b} [{units[b].split('_')[1]}]")
        ax.set_title(f"{a}-{b}: {100 * pr['reachable_fraction']:.0f} % reachable", fontsize=9)
    fig.suptitle("Reachable (green) part of the Table 1 box for every pair of DoFs, the other "
                 "four at zero (stroke with margin, joint cones, leg clearance, condition)",
                 fontsize=11)
    fig.tight_layout()
    fig.savefig(os.path.join(o.out, "kinematics_workspace.png"), dpi=100)
    plt.close(fig)

    fr = [c["max_fraction"] for c in ws["corners"]]
    labels = ["".join("+" if s > 0 else "-" for s in c["signs"]) for c in ws["corners"]]
    order = np.argsort(fr)
    fig, ax = plt.subplots(figsize=(15, 4.5))
    ax.bar(range(64), np.array(fr)[order], color="tab:blue")
    ax.set_xticks(range(64))
    ax.set_xticklabels(np.array(labels)[order], rotation=90, fontsize=6, family="monospace")
    ax.set_ylabel("largest reachable fraction s")
    ax.set_ylim(0, 1)
    ax.axhline(ws["min_corner_fraction"], color="tab:red", ls="--",
               label=f"min {ws['min_corner_fraction']:.3f}")
    ax.set_title("Corners of the Table 1 box (signs of surge sway heave roll pitch yaw): "
                 f"{ws['corners_reachable']} of 64 reachable; s·corner is reachable up to the bar",
                 fontsize=10)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(o.out, "kinematics_corners.png"), dpi=100)
    plt.close(fig)
    print(json.dumps({"corners_reachable": ws["corners_reachable"],
                      "min_corner_fraction": ws["min_corner_fraction"],
                      "pairs": {"-".join(p["dofs"]): round(p["reachable_fraction"], 3)
                                for p in ws["pairs"]}}, indent=1))


if __name__ == "__main__":
    main()
