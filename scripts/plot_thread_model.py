#!/usr/bin/python3
"""Draws docs/img/rt_threads.png: the controller's threads, cores and hand-overs."""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import FancyBboxPatch  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "docs/img/rt_threads.png"
fig, ax = plt.subplots(figsize=(12, 6.5))
ax.set_xlim(0, 12)
ax.set_ylim(0, 6.5)
ax.axis("off")


def box(x, y, w, h, text, color):
    ax.add_patch(FancyBboxPatch((x, y), w, h, boxstyle="round,pad=0.05", fc=color, ec="k", lw=1))
    ax.text(x + w / 2, y + h / 2, text, ha="center", va="center", fontsize=8.5)


def arrow(x0, y0, x1, y1, text="", dy=0.12):
    ax.annotate("", xy=(x1, y1), xytext=(x0, y0), arrowprops=dict(arrowstyle="->", lw=1.2))
    if text:
        ax.text((x0 + x1) / 2, (y0 + y1) / 2 + dy, text, ha="center", fontsize=7.5, style="italic")


# Cores
ax.add_patch(FancyBboxPatch((0.2, 3.2), 7.6, 3.1, boxstyle="round,pad=0.05", fc="#fff4e6", ec="#c07000", lw=1.5, ls="--"))
ax.text(0.35, 6.1, "core 1 (isolated on a rig): SCHED_FIFO, mlockall, prefaulted stacks", fontsize=9, color="#c07000")
ax.add_patch(FancyBboxPatch((0.2, 0.2), 11.6, 2.6, boxstyle="round,pad=0.05", fc="#eef5ff", ec="#2060c0", lw=1.5, ls="--"))
ax.text(0.35, 2.6, "core 0 (housekeeping): normal scheduling, may block and allocate", fontsize=9, color="#2060c0")

box(0.5, 4.3, 2.6, 1.4, "physics thread\nprio 80, 1 kHz, phase 0\ncatch-up policy\nhelm -> BoatModel::step", "#ffd8a8")
box(4.6, 4.3, 3.0, 1.4, "motion thread\nprio 81, 1 kHz, phase +0.5 ms\nskip policy\nCAN in -> washout -> safety(IK)\n-> CANopen master -> CAN out", "#ffc078")
box(8.6, 4.5, 3.1, 1.0, "SocketCAN vcan0 / can0\nSYNC + 6 RPDO (1 sendmmsg)\n6 TPDO in (recvmmsg)", "#e9ecef")
arrow(3.1, 5.0, 4.6, 5.0, "Seqlock<PhysicsOut>")
arrow(7.6, 5.15, 8.6, 5.15, "")
arrow(8.6, 4.85, 7.6, 4.85, "")

box(0.5, 0.5, 2.0, 1.4, "helm\nscenario (in physics)\nevdev thread\nCAN frame (motion)", "#d0ebff")
box(2.9, 0.5, 2.0, 1.4, "console thread\nUnix socket 0660\nwavecue ctl", "#d0ebff")
box(5.3, 0.5, 2.0, 1.4, "recorder thread\nfile (WVCREC01)\nflush on SIGINT/TERM", "#d0ebff")
box(7.7, 0.5, 2.0, 1.4, "shm publisher\n250 Hz, POSIX shm 0640\nseqlock -> image gen.", "#d0ebff")
box(10.1, 0.5, 1.6, 1.4, "main thread\nlive status\npark + stop", "#d0ebff")

arrow(1.5, 1.9, 1.5, 4.3, "HelmSeqlock", dy=0)
arrow(3.9, 1.9, 5.2, 4.3, "SPSC OpRing", dy=0)
arrow(5.6, 4.3, 4.3, 1.9, "SPSC replies", dy=-0.25)
arrow(3.6, 1.9, 2.6, 4.3, "SPSC EnvRing", dy=0)
arrow(6.4, 4.3, 6.3, 1.9, "SPSC RecordRing", dy=0)
arrow(7.2, 4.3, 8.7, 1.9, "Seqlock<Snapshot>", dy=0)
ax.text(6.0, 3.45, "RT side: no allocation, lock, exception or blocking call after start-up;\n"
        "every hand-over is wait-free for the RT thread (seqlock write / SPSC push-pop)",
        ha="center", fontsize=8)
fig.tight_layout()
fig.savefig(out, dpi=110)
print(f"wrote {out}")
