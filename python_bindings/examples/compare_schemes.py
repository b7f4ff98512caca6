#!/usr/bin/env python3
"""Compares the subdivision schemes: geometric and normal error against face count.

Runs subdivkit.compare() (the sweep behind `subdivkit compare`) over the chosen schemes and
levels and plots, on log-log axes, the exact largest distance from the mesh to the sphere and
the largest angular error of the interpolated (Phong) normals, against the number of faces.

    PYTHONPATH=build/python /usr/bin/python3 python_bindings/examples/compare_schemes.py \
        --schemes midpoint,centroid,incenter,osd-loop --levels 0-5 -o schemes.png

Needs matplotlib (Debian: python3-matplotlib); draws without a display (Agg backend).
"""

from __future__ import annotations

import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import subdivkit  # noqa: E402


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--schemes", default="ours",
                        help="comma-separated scheme names, 'ours', 'reference' or 'all'")
    parser.add_argument("--base", default="tetrahedron", help="base solid")
    parser.add_argument("--levels", default="0-5", help="N or A-B")
    parser.add_argument("--normals", default="angle",
                        help="vertex-normal method whose interpolated error is plotted "
                             "(uniform, area, angle, max or analytic)")
    parser.add_argument("-o", "--output", default="compare_schemes.png", help="PNG to write")
    parser.add_argument("--csv", help="also write the rows as CSV here")
    args = parser.parse_args(argv)

    rows = subdivkit.compare(schemes=args.schemes, bases=args.base, levels=args.levels,
                             normals=args.normals)
    if args.csv:
        with open(args.csv, "w") as f:
            f.write(subdivkit.compare_report(schemes=args.schemes, bases=args.base,
                                             levels=args.levels, normals=args.normals))
    table = subdivkit.compare_array(rows)
    normal_column = f"normal_{args.normals}_interior_max_deg"

    fig, (ax_dev, ax_normal) = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    markers = "os^vDP*X"
    for k, scheme in enumerate(dict.fromkeys(table["scheme"])):
        r = table[(table["scheme"] == scheme) & (table["level"] > 0)]
        # reference schemes dashed; markers differ so that coinciding curves stay visible
        style = dict(marker=markers[k % len(markers)], label=scheme,
                     linestyle="-" if r["family"][0] == "ours" else "--")
        ax_dev.loglog(r["faces"], r["max_dev"], **style)
        ax_normal.loglog(r["faces"], r[normal_column], **style)
        print(f"{scheme:>12}: " + ", ".join(
            f"{f} faces -> {d:.2e}" for f, d in zip(r["faces"], r["max_dev"])))
    ax_dev.set(xlabel="faces", ylabel="max distance to the sphere (radius 1)",
               title=f"Geometric error, {args.base} base")
    ax_normal.set(xlabel="faces", ylabel="max interpolated normal error (degrees)",
                  title=f"Phong normal error, {args.normals} vertex normals")
    for ax in (ax_dev, ax_normal):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.savefig(args.output, dpi=100)
    print(f"wrote {args.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
