"""compare(): rows with the CLI's columns and values, closed forms at level 0, the registry,
reference schemes, the structured array, and the example script."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import subdivkit
from gil import releases_the_gil
from reference import sphere_counts

TIMING = ("t_",)


def test_registry_lists_ours_and_the_references():
    names = {s["name"]: s for s in subdivkit.schemes()}
    assert {"midpoint", "centroid", "incenter", "osd-loop", "cgal-loop", "om-loop"} <= set(names)
    assert names["midpoint"]["family"] == "ours" and names["midpoint"]["face_factor"] == 4
    assert names["incenter"]["face_factor"] == 3 and names["osd-loop"]["family"] == "opensubdiv"


@pytest.mark.parametrize("scheme", ["osd-loop", "cgal-loop", "om-loop", "cgal-sqrt3", "om-butterfly"])
def test_reference_schemes_refine_onto_the_sphere(scheme):
    info = {s["name"]: s for s in subdivkit.schemes()}[scheme]
    mesh = subdivkit.refine(scheme, "octahedron", 2, subdivkit.Sphere(radius=3.0))
    assert mesh.n_faces == 8 * info["face_factor"] ** 2
    assert mesh.is_closed_manifold() and mesh.euler_characteristic() == 2
    np.testing.assert_allclose(np.linalg.norm(mesh.positions, axis=1), 3.0, rtol=1e-14)


def test_rows_have_closed_form_counts_and_level_zero_errors():
    rows = subdivkit.compare(schemes=["midpoint", "incenter"], bases="tetrahedron", levels=(0, 2),
                             normals="none")
    assert [(r["scheme"], r["level"]) for r in rows] == [
        ("midpoint", 0), ("midpoint", 1), ("midpoint", 2), ("incenter", 0), ("incenter", 1),
        ("incenter", 2)]
    for r in rows:
        v, _, f = sphere_counts(r["scheme"], "tetrahedron", r["level"])
        assert (r["vertices"], r["faces"]) == (v, f)
    base = rows[0]
    # The lecture's tetrahedron: face planes at distance 1/3, edge sqrt(8/3), volume 8 sqrt(3)/27.
    assert base["max_dev"] == pytest.approx(2 / 3, rel=1e-14)
    assert base["area_err"] == pytest.approx((8 * math.sqrt(3) / 3) / (4 * math.pi) - 1, rel=1e-13)
    assert base["volume_err"] == pytest.approx((8 * math.sqrt(3) / 27) / (4 * math.pi / 3) - 1,
                                               rel=1e-13)
    midpoint = [r["max_dev"] for r in rows[:3]]
    assert midpoint[0] > midpoint[1] > midpoint[2]


def test_rows_equal_the_cli_csv(run_cli):
    args = dict(schemes="midpoint,centroid,osd-loop", bases="octahedron", levels="0-2",
                normals="max,analytic")
    out = run_cli("compare", "--format", "csv", *(f"--{k}={v}" for k, v in args.items()))
    cli = list(csv.DictReader(io.StringIO(out.stdout)))
    rows = subdivkit.compare(**args)
    assert len(rows) == len(cli) == 9
    for ours, theirs in zip(rows, cli):
        assert list(ours) == list(theirs)
        for key, value in theirs.items():
            if key.startswith(TIMING):
                continue
            expected = value if isinstance(ours[key], str) else type(ours[key])(value)
            assert ours[key] == expected, f"{ours['scheme']} level {ours['level']}: {key}"


def test_report_formats():
    rows = json.loads(subdivkit.compare_report(levels=1, normals="none", format="json"))["rows"]
    assert [r["scheme"] for r in rows] == ["midpoint", "centroid", "incenter", "sqrt3"]
    table = subdivkit.compare_report(levels=1, normals="none", format="table")
    assert "midpoint" in table and "incenter" in table


def test_structured_array_holds_the_rows():
    rows = subdivkit.compare(schemes="midpoint", levels=(1, 3), normals="analytic")
    table = subdivkit.compare_array(rows)
    assert table.shape == (3,) and table.dtype.names == tuple(rows[0])
    assert table["faces"].dtype == np.int64 and table["max_dev"].dtype == np.float64
    np.testing.assert_array_equal(table["faces"], [16, 64, 256])
    np.testing.assert_array_equal(table["max_dev"], [r["max_dev"] for r in rows])


def test_compare_releases_the_gil():
    assert releases_the_gil(lambda: subdivkit.compare(schemes="midpoint", levels=5, normals="none"))


def test_contact_sheet_layout():
    meshes = [subdivkit.sphere(level=k) for k in range(3)]
    sheet = subdivkit.contact_sheet(meshes, columns=2, cell=32)
    # cells with 2-pixel gaps around and between them
    assert sheet.shape == (2 * 32 + 3 * 2, 2 * 32 + 3 * 2, 3) and sheet.dtype == np.uint8


@pytest.mark.parametrize("call,error", [
    (lambda: subdivkit.compare(schemes="nope"), ValueError),
    (lambda: subdivkit.compare(schemes=["midpoint", "midpoint"]), ValueError),
    (lambda: subdivkit.compare(bases="cube"), ValueError),
    (lambda: subdivkit.compare(levels="3-1"), ValueError),
    (lambda: subdivkit.compare(levels=-1), ValueError),
    (lambda: subdivkit.compare(normals="cotan"), ValueError),
    (lambda: subdivkit.compare(repeats=0), ValueError),
    (lambda: subdivkit.compare(levels=1.5), TypeError),
    (lambda: subdivkit.compare(schemes=[1, 2]), TypeError),
    (lambda: subdivkit.refine("nope"), ValueError),
    (lambda: subdivkit.contact_sheet([], columns=2), ValueError),
])
def test_compare_errors(call, error):
    with pytest.raises(error):
        call()


def test_example_script_plots_the_schemes(source_dir, tmp_path):
    script = source_dir / "python_bindings" / "examples" / "compare_schemes.py"
    png, rows = tmp_path / "plot.png", tmp_path / "rows.csv"
    result = subprocess.run([sys.executable, str(script), "--levels", "0-3", "--schemes",
                             "midpoint,incenter,osd-loop", "-o", str(png), "--csv", str(rows)],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    image = subdivkit.read_png(png)
    assert image.shape == (450, 1100, 3) and len(np.unique(image.reshape(-1, 3), axis=0)) > 10
    assert len(list(csv.DictReader(rows.open()))) == 12
