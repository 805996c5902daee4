#!/usr/bin/env python3
"""Step time against cube count (docs/img/physics_step_time.png) from lines
'NAME/ARG cpu_us cubes' (the CPU-time column of bench_physics_step's console output)."""
import sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

series = {}
for line in open(sys.argv[1]):
    name, us, cubes = line.split()
    series.setdefault(name.split("/")[0], []).append((float(cubes), float(us)))
fig, ax = plt.subplots(figsize=(7, 5))
for k, v in series.items():
    ax.loglog([c for c, _ in v], [u for _, u in v], "o--" if "before" in k else "o-", label=k,
              alpha=0.5 if "before" in k else 1.0)
ax.axhline(1000, color="r", ls="--", label="1 kHz budget (1 ms)")
ax.axhline(500, color="orange", ls=":", label="target 20,000 cubes (500 us)")
ax.plot([549], [20], "k*", ms=12, label="target 549 cubes (20 us)")
ax.set_xlabel("cubes")
ax.set_ylabel("CPU time per 1 ms step [us]")
ax.grid(True, which="both", alpha=0.3)
ax.legend()
ax.set_title("BoatModel::step, one core (machine shared with other builds)")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
