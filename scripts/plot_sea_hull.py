#!/usr/bin/python3
"""Pictures for docs/sea_hull.md, and the STL test meshes of config/boat/meshes/.

  scripts/plot_sea_hull.py --dump BUILD/tests/bench/sea/sea_hull_dump [--bench BENCH.json]
  scripts/plot_sea_hull.py --meshes        # rewrites config/boat/meshes/*.stl

Run from the repository root. The dump program (tests/bench/sea/sea_hull_dump.cpp) writes the
voxelised hulls, sea components and height grids as CSV; --bench takes the JSON of
`sea_bench --benchmark_format=json` for the speed plot.

Meshes: box_2x1x05.stl (ASCII, 2.0 x 1.0 x 0.5 m, x in [0, 2], y in [-0.5, 0.5], z in [-0.5, 0]);
simple_hull.stl (ASCII) and simple_hull_bin.stl (binary, same triangles): a 4 m V-bottom hull.
"""
import argparse
import csv
import json
import math
import os
import struct
import subprocess
import tempfile

import math
import struct


def box(x0, x1, y0, y1, z0, z1):
    v = [(x, y, z) for x in (x0, x1) for y in (y0, y1) for z in (z0, z1)]
    idx = lambda i, j, k: 4 * i + 2 * j + k
    quads = []
    for a in range(3):
        for s in (0, 1):
            cs = []
            for p in ((0, 0), (1, 0), (1, 1), (0, 1)):
                c = [0, 0, 0]
                c[a] = s
                c[(a + 1) % 3], c[(a + 2) % 3] = p
                cs.append(idx(*c))
            if s == 0:
                cs.reverse()
            quads.append(cs)
    tris = []
    for q in quads:
        tris += [(q[0], q[1], q[2]), (q[0], q[2], q[3])]
    return v, tris


def simple_hull(length=4.0, half_beam=0.8, depth=0.7, deadrise_deg=20.0, stations=12):
    tb = math.tan(math.radians(deadrise_deg))
    v, tris, rings = [], [], []
    for s in range(stations):
        x = length * 0.8 * s / (stations - 1)           # parallel-ish body, then the bow
        w = half_beam * (1.0 - (max(0.0, x - 0.45 * length) / (0.55 * length)) ** 2)
        keel = -0.25 * (max(0.0, x - 0.5 * length) / (0.5 * length)) ** 2
        ring = [(x, 0.0, keel), (x, w, keel - w * tb), (x, w, -depth), (x, -w, -depth), (x, -w, keel - w * tb)]
        rings.append(list(range(len(v), len(v) + 5)))
        v += ring
    bow = len(v)
    v.append((length, 0.0, -0.6 * depth))
    r0 = rings[0]
    tris += [(r0[0], r0[i + 1], r0[i]) for i in range(1, 4)]            # transom cap
    for a, b in zip(rings, rings[1:]):
        for i in range(5):
            j = (i + 1) % 5
            tris += [(a[i], a[j], b[j]), (a[i], b[j], b[i])]
    rl = rings[-1]
    tris += [(rl[i], rl[(i + 1) % 5], bow) for i in range(5)]
    return v, tris


def normal(v, t):
    a, b, c = (v[i] for i in t)
    u = [b[k] - a[k] for k in range(3)]
    w = [c[k] - a[k] for k in range(3)]
    n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
    m = math.sqrt(sum(x * x for x in n)) or 1.0
    return [x / m for x in n]


def write_ascii(path, v, tris):
    with open(path, "w") as f:
        f.write("solid wavecue_test\n")
        for t in tris:
            n = normal(v, t)
            f.write("  facet normal %.9g %.9g %.9g\n    outer loop\n" % tuple(n))
            for i in t:
                f.write("      vertex %.9g %.9g %.9g\n" % v[i])
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid wavecue_test\n")


def write_binary(path, v, tris):
    with open(path, "wb") as f:
        f.write(b"wavecue binary test mesh".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", *normal(v, t)))
            for i in t:
                f.write(struct.pack("<3f", *v[i]))
            f.write(struct.pack("<H", 0))




def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def plot_hull(plt, data, out):
    from matplotlib.patches import Rectangle
    fig, axes = plt.subplots(3, 2, figsize=(13, 9))
    for col, name in enumerate(("549", "4000")):
        d = data["hull_" + name]
        h = d["h"][0]
        views = (("side (x, -z)", "x", "z", -1), ("top (x, y)", "x", "y", 1), ("front (y, -z)", "y", "z", -1))
        for row, (title, a, b, sb) in enumerate(views):
            ax = axes[row][col]
            # draw the cubes furthest from the viewer first
            other = ({"x", "y", "z"} - {a, b}).pop()
            order = sorted(range(len(d["x"])), key=lambda i: d[other][i])
            for i in order:
                colour = "#f28e2b" if d["region"][i] == 0 else "#4e79a7"
                ax.add_patch(Rectangle((d[a][i] - h / 2, sb * d[b][i] - h / 2), h, h, fc=colour, ec="k", lw=0.2))
            ax.set_xlim(min(d[a]) - h, max(d[a]) + h)
            lo, hi = min(sb * v for v in d[b]), max(sb * v for v in d[b])
            ax.set_ylim(lo - h, hi + h)
            ax.set_aspect("equal")
            ax.set_title("%s cubes (h = %.3f m): %s" % (len(d["x"]), h, title), fontsize=9)
            ax.set_xlabel(a + " [m]")
            ax.set_ylabel(("-" if sb < 0 else "") + b + " [m]")
    fig.suptitle("Brio 620 hull of cubes (orange: tubes 150 kg/m3, blue: rigid 500 kg/m3)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "hull_views.png"), dpi=110)
    plt.close(fig)


def plot_convergence(plt, d, out):
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].semilogx(d["cubes"], d["mass_kg"], "o-", label="all cubes")
    ax[0].semilogx(d["cubes"], d["tube_mass_kg"], "s-", label="tubes")
    ax[0].set_xlabel("cubes")
    ax[0].set_ylabel("mass [kg]")
    ax[0].grid(True, which="both", alpha=0.3)
    ax[0].legend()
    ax[1].semilogx(d["cubes"], d["cm_x"], "o-", label="CoM x")
    ax[1].semilogx(d["cubes"], [-z for z in d["cm_z"]], "s-", label="CoM height above keel (-z)")
    ax[1].set_xlabel("cubes")
    ax[1].set_ylabel("[m]")
    ax[1].grid(True, which="both", alpha=0.3)
    ax[1].legend()
    fig.suptitle("Voxelised RIB (no point masses) against cube count")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "hull_convergence.png"), dpi=110)
    plt.close(fig)


def plot_sea(plt, data, out):
    import numpy as np
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    for ax, name in zip(axes, ("state3", "state4", "state6")):
        g = data["sea_%s_grid" % name]
        n = int(round(math.sqrt(len(g["x"]))))
        z = np.array(g["eta"]).reshape(n, n).T  # CSV: x fastest -> [iy][ix]; rows must be x
        im = ax.imshow(z, origin="lower", extent=(min(g["y"]), max(g["y"]), min(g["x"]), max(g["x"])), cmap="ocean")
        # image rows are x (north, up the page), columns y (east)
        ax.set_xlabel("y east [m]")
        ax.set_ylabel("x north [m]")
        ax.set_title("%s: eta at t = 10 s (range %.2f m)" % (name, z.max() - z.min()), fontsize=9)
        fig.colorbar(im, ax=ax, shrink=0.8, label="eta [m]")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sea_surface.png"), dpi=110)
    plt.close(fig)
    p = data["sea_profile"]
    fig, ax = plt.subplots(figsize=(11, 3.2))
    ax.plot(p["x"], p["eta_q0"], label="Q = 0 (sum of sines)")
    ax.plot(p["x"], p["eta_q1"], label="Q = 1 (Gerstner: horizontal displacement, q_i = min(1, Q/(k_i A_i N)))")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("eta [m]")
    ax.set_title("Long-crested JONSWAP sea, Hs 2 m, Tp 7 s, 16 components: height at fixed x (4 fixed-point iterations)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sea_profile.png"), dpi=110)
    plt.close(fig)


def plot_spectrum(plt, data, out):
    import numpy as np
    c = data["sea_state4_components"]
    hs, tp, gamma = 1.875, 6.85, 3.3      # config/sea/state4.yaml
    wp = 2 * math.pi / tp
    w = np.linspace(0.3 * wp, 4 * wp, 800)

    def pm(w):
        return 5.0 / 16.0 * hs ** 2 * wp ** 4 / w ** 5 * np.exp(-1.25 * (wp / w) ** 4)

    def js(w):
        sig = np.where(w <= wp, 0.07, 0.09)
        return pm(w) * gamma ** np.exp(-((w - wp) ** 2) / (2 * sig ** 2 * wp ** 2))

    wf = np.linspace(0.1 * wp, 20 * wp, 200000)
    norm = np.trapz(pm(wf), wf) / np.trapz(js(wf), wf)
    om = np.array(c["omega"])
    a = np.array(c["amplitude_m"])
    dw = (3.0 - 0.6) * wp / len(om)
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(w, js(w) * norm, label="JONSWAP S(w), gamma 3.3 (normalised to Hs)")
    ax.plot(w, pm(w), "--", label="Pierson-Moskowitz S(w), same Hs, Tp")
    ax.bar(om, a ** 2 / (2 * dw), width=dw * 0.8, alpha=0.5, color="C2", label="components: A^2 / (2 dw)")
    hs_c = 4 * math.sqrt(sum(x * x / 2 for x in a))
    ax.set_title("Sea state 4: Hs %.3f m, Tp %.2f s; %d components give Hs %.3f m" % (hs, tp, len(a), hs_c))
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel("S [m^2 s]")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sea_spectrum.png"), dpi=110)
    plt.close(fig)


def plot_bench(plt, path, out):
    with open(path) as f:
        runs = json.load(f)["benchmarks"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for n in (549, 20000):
        for it in (0, 2):
            xs, ys = [], []
            for r in runs:
                parts = r["name"].split("/")
                if parts[0] == "BM_Gerstner" and int(parts[1]) == n and int(parts[3]) == it:
                    xs.append(int(parts[2]))
                    ys.append(r["items_per_second"] / 1e6)
            if xs:
                ax.loglog(xs, ys, "o-", label="direct, %d points, %d iterations" % (n, it))
    xs, ys = [], []
    for r in runs:
        parts = r["name"].split("/")
        if parts[0] == "BM_PatchUpdateAndInterpolate" and int(parts[1]) == 20000:
            xs.append(int(parts[2]))
            ys.append(r["items_per_second"] / 1e6)
    if xs:
        ax.loglog(xs, ys, "s--", label="SeaPatch 36x16 + interpolation, 20000 points")
    ax.set_xlabel("wave components")
    ax.set_ylabel("points per second [millions] (CPU time)")
    ax.set_title("Sea evaluation speed (one core, loaded machine)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sea_bench.png"), dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dump", help="path of the sea_hull_dump executable")
    ap.add_argument("--bench", help="sea_bench JSON output")
    ap.add_argument("--meshes", action="store_true", help="rewrite config/boat/meshes/*.stl")
    ap.add_argument("--out", default="docs/img")
    args = ap.parse_args()
    if args.meshes:
        write_ascii("config/boat/meshes/box_2x1x05.stl", *box(0.0, 2.0, -0.5, 0.5, -0.5, 0.0))
        hv, ht = simple_hull()
        write_ascii("config/boat/meshes/simple_hull.stl", hv, ht)
        write_binary("config/boat/meshes/simple_hull_bin.stl", hv, ht)
    if not args.dump and not args.bench:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(args.out, exist_ok=True)
    if args.dump:
        tmp = tempfile.mkdtemp(prefix="sea_hull_")
        subprocess.run([args.dump, tmp, os.getcwd()], check=True)
        data = {f[:-4]: read_csv(os.path.join(tmp, f)) for f in os.listdir(tmp) if f.endswith(".csv")}
        plot_hull(plt, data, args.out)
        plot_convergence(plt, data["hull_convergence"], args.out)
        plot_sea(plt, data, args.out)
        plot_spectrum(plt, data, args.out)
    if args.bench:
        plot_bench(plt, args.bench, args.out)


if __name__ == "__main__":
    main()
