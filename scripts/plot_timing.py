#!/usr/bin/python3
"""Plots for the real-time controller (docs/realtime.md).

  scripts/plot_timing.py hist HIST.json OUT.png [--title T]
      wake-latency histograms (log scale, as cyclictest --histogram shows them) of the
      physics and motion threads beside the plain clock_nanosleep floor, from
      `wavecue run --bench S --hist HIST.json`.
  scripts/plot_timing.py record RUN.rec OUT_PREFIX
      from a recording (`wavecue run`): OUT_PREFIX_track.png (boat track), _platform.png
      (commanded pose and legs vs time), _timing.png (wake latency per cycle).

The recording format is read here directly with numpy (header: magic, version, record size,
field count, schema "name:type,..."; then fixed-size records of 8-byte fields).
"""
import json
import struct
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_recording(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"WVCREC01":
        raise SystemExit(f"{path}: not a wavecue recording")
    version, rec_size, nfields, schema_len = struct.unpack_from("<4I", data, 8)
    schema = data[24:24 + schema_len].decode()
    fields = [s.split(":") for s in schema.split(",")]
    dt = np.dtype([(n, {"d": "<f8", "i": "<i8", "u": "<u8"}[t]) for n, t in fields])
    body = data[24 + schema_len:]
    n = len(body) // rec_size
    return np.frombuffer(body[:n * rec_size], dtype=dt)


def plot_hist(path, out, title):
    h = json.load(open(path))
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for name, style in (("floor", "k-"), ("motion", "C0-"), ("physics", "C1-")):
        if name not in h:
            continue
        bins = np.array(h[name]["wake_bins_us"][:-1], dtype=float)
        over = h[name]["wake_bins_us"][-1]
        last = max(np.nonzero(bins)[0].max() + 2 if bins.any() else 10, 10)
        x = np.arange(last)
        total = bins.sum() + over
        cum = np.cumsum(bins) / max(total, 1)
        p99 = int(np.searchsorted(cum, 0.99)) + 1
        label = f"{name}: n={int(total)}, p99 {p99} us, max {last - 1} us"
        if over:
            label += f", {over} >= 10 ms"
        ax.step(x, np.maximum(bins[:last], 0.5), style, where="post", label=label, lw=1)
    ax.set_yscale("log")
    ax.set_xscale("symlog", linthresh=100)
    ax.set_xlabel("wake latency (us): actual wake - programmed deadline")
    ax.set_ylabel("cycles")
    ax.set_title(title)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


def plot_record(path, prefix):
    r = read_recording(path)
    if len(r) == 0:
        raise SystemExit(f"{path}: no records")
    t = r["sim_time_ns"] * 1e-9
    fig, ax = plt.subplots(figsize=(6, 6))
    ax.plot(r["boat_y_m"], r["boat_x_m"], lw=1)
    step = max(1, int(5.0 / max(np.median(np.diff(t)), 1e-6))) if len(t) > 1 else 1
    ax.plot(r["boat_y_m"][::step], r["boat_x_m"][::step], "o", ms=3, label="every 5 s")
    ax.set_xlabel("east y (m)")
    ax.set_ylabel("north x (m)")
    ax.set_aspect("equal", "datalim")
    ax.set_title("boat track (scripted helm)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(prefix + "_track.png", dpi=110)
    fig, axs = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    axs[0].plot(t, r["throttle"], label="throttle")
    axs[0].plot(t, np.degrees(r["rudder_rad"]) / 30, label="rudder / 30 deg")
    axs[0].plot(t, r["boat_speed_m_s"] / 0.514444 / 40, label="speed / 40 kn")
    axs[0].legend(fontsize=8)
    for k, n in (("cmd_roll_rad", "roll"), ("cmd_pitch_rad", "pitch"), ("cmd_yaw_rad", "yaw")):
        axs[1].plot(t, np.degrees(r[k]), label=f"{n} (deg)")
    axs[1].plot(t, r["cmd_z_m"] * 100, label="heave (cm, +down)")
    axs[1].legend(fontsize=8)
    axs[1].set_ylabel("platform command")
    for i in range(6):
        axs[2].plot(t, r[f"leg{i}_m"], lw=1, label=f"leg {i} cmd")
        act = np.where(r[f"act{i}_m"] > 0, r[f"act{i}_m"], np.nan)  # 0 = no feedback yet
        if np.isfinite(act).any():
            axs[2].plot(t, act, "--", lw=0.8, color=f"C{i}")
    axs[2].set_ylabel("leg length (m)\n(dashed: drive feedback)")
    axs[2].set_xlabel("sim time (s)")
    fig.tight_layout()
    fig.savefig(prefix + "_platform.png", dpi=110)
    fig, ax = plt.subplots(figsize=(10, 3.5))
    lat = (r["wake_ns"] - r["deadline_ns"]) / 1e3
    ax.plot(r["cycle"], lat, ",", alpha=0.6)
    ax.set_yscale("symlog", linthresh=100)
    ax.set_xlabel("motion cycle")
    ax.set_ylabel("wake latency (us)")
    ax.set_title(f"motion thread: p50 {np.percentile(lat, 50):.0f} us, p99 {np.percentile(lat, 99):.0f} us, max {lat.max():.0f} us")
    fig.tight_layout()
    fig.savefig(prefix + "_timing.png", dpi=110)
    print(f"wrote {prefix}_track.png {prefix}_platform.png {prefix}_timing.png")


def main(argv):
    if len(argv) >= 4 and argv[1] == "hist":
        title = argv[5] if len(argv) > 5 and argv[4] == "--title" else "wake latency, 1 kHz"
        plot_hist(argv[2], argv[3], title)
    elif len(argv) >= 4 and argv[1] == "record":
        plot_record(argv[2], argv[3])
    else:
        print(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
