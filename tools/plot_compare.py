#!/usr/bin/python3
"""Plots for `subdivkit compare --plot` and `subdivkit bench --plot` (matplotlib, Debian's
python3-matplotlib). Usage:

    plot_compare.py compare ROWS.csv OUT.png   # error vs faces (log-log), error vs time
    plot_compare.py pareto  BENCH.csv OUT.png  # total time vs error, Pareto front marked

The CSV files are the ones the two commands write (columns named in their headers).
"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# The third panel: the angle-weighted normals (Thürmer & Wüthrich). Max's weights and the
# analytic normals are exact on meshes whose vertices lie on the sphere, so they plot only
# rounding noise.
NORMAL_COL = "normal_angle_interior_max_deg"


def positive(x):
    """Log axes need x > 0; exact zeros (level 0 of an exact quantity) are left out."""
    return x > 0.0


def plot_compare(rows, out):
    series = defaultdict(list)
    for r in rows:
        series[(r["scheme"], r["base"])].append(r)
    bases = sorted({r["base"] for r in rows})
    panels = [("max_dev", "max deviation |‖x−c‖ − r| (exact)"),
              ("rms_dev", "RMS deviation (surface integral)")]
    normal_cols = [c for c in rows[0].keys() if c.startswith("normal_") and c.endswith("_interior_max_deg")]
    fig, axes = plt.subplots(1, 3, figsize=(17, 5.5))
    markers = "osD^vP*Xph"
    for index, ((scheme, base), rs) in enumerate(sorted(series.items())):
        marker = markers[index % len(markers)]
        rs.sort(key=lambda r: int(r["level"]))
        label = scheme if len(bases) == 1 else f"{scheme} ({base})"
        faces = [float(r["faces"]) for r in rs]
        err = [float(r["max_dev"]) for r in rs]
        rms = [float(r["rms_dev"]) for r in rs]
        t = [float(r["t_subdivide_ms"]) for r in rs]
        style = "-" if rs[0]["family"] == "ours" else "--"
        line, = axes[0].loglog(faces, err, style, marker=marker, ms=4, mfc="none", label=label)
        axes[0].loglog(faces, rms, ":", color=line.get_color(), lw=0.8)
        pts = [(ti, e) for ti, e in zip(t, err) if positive(ti) and positive(e)]
        if pts:
            axes[1].loglog(*zip(*pts), style, marker=marker, ms=4, mfc="none", color=line.get_color(),
                           label=label)
        if normal_cols:
            col = NORMAL_COL if NORMAL_COL in rs[0] else normal_cols[0]
            # Below 1e-9 degrees is rounding (levels 0-1 are symmetric, hence exact): left out.
            ang = [(f, float(r[col])) for f, r in zip(faces, rs) if float(r[col]) > 1e-9]
            if ang:
                axes[2].loglog(*zip(*ang), style, marker=marker, ms=4, mfc="none", color=line.get_color(),
                               label=label)
    # A reference slope: error ∝ 1/faces is h² for a uniform refinement (h² ∝ 1/faces).
    f_all = sorted(float(r["faces"]) for r in rows)
    if f_all:
        f0, f1 = f_all[0], f_all[-1]
        e0 = max(float(r["max_dev"]) for r in rows)
        axes[0].loglog([f0, f1], [e0, e0 * f0 / f1], color="grey", lw=0.6, label="∝ 1/faces")
    axes[0].set(xlabel="faces", ylabel="deviation from the unit sphere",
                title="Error against face count (solid: max, dotted: RMS)")
    axes[1].set(xlabel="subdivide time, ms (cumulative from the base)", ylabel="max deviation",
                title="Error against time")
    col_name = (NORMAL_COL if NORMAL_COL in rows[0] else (normal_cols[0] if normal_cols else ""))[7:-17]
    axes[2].set(xlabel="faces", ylabel="degrees",
                title=f"Worst interpolated-normal angle ({col_name} weights)")
    for ax in axes:
        ax.grid(True, which="both", lw=0.3)
    axes[0].legend(fontsize=7, ncol=2)
    fig.suptitle("subdivkit compare: solid lines ours, dashed reference schemes (all projected onto the sphere)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def plot_pareto(rows, out):
    metric = rows[0]["metric"]
    fig, ax = plt.subplots(figsize=(9, 6))
    by_scheme = defaultdict(list)
    for r in rows:
        by_scheme[r["scheme"]].append(r)
    for scheme, rs in sorted(by_scheme.items()):
        pts = [(float(r["t_total_ms"]), float(r["error"])) for r in rs]
        pts = [(t, e) for t, e in pts if positive(t) and positive(e)]
        if pts:
            ax.scatter(*zip(*pts), s=12, label=scheme, alpha=0.7)
    front = sorted(((float(r["t_total_ms"]), float(r["error"]), r) for r in rows if r["pareto"] == "1"),
                   key=lambda x: x[0])
    front = [(t, e, r) for t, e, r in front if positive(t) and positive(e)]
    if front:
        ax.step([t for t, _, _ in front], [e for _, e, _ in front], where="post", color="black", lw=1,
                label="Pareto front")
        for t, e, r in front:
            ax.annotate(f"{r['scheme']} L{r['level']} {r['normals']}", (t, e), fontsize=6,
                        xytext=(3, 3), textcoords="offset points")
    ax.set(xscale="log", yscale="log", xlabel="total time, ms (subdivide + normals + export + render, median)",
           ylabel=metric + (" (degrees)" if metric == "normal" else ""), title="subdivkit bench: time against error")
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(argv):
    if len(argv) != 4 or argv[1] not in ("compare", "pareto"):
        sys.stderr.write(__doc__)
        return 2
    rows = read_rows(argv[2])
    if not rows:
        sys.stderr.write(f"plot_compare.py: {argv[2]} has no rows\n")
        return 1
    (plot_compare if argv[1] == "compare" else plot_pareto)(rows, argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
