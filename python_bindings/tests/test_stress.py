"""stress(): the report's structure and closed-form counts, its hashes against sphere(), the
CLI's JSON, and check_mesh() on meshes broken on purpose."""

from __future__ import annotations

import json

import numpy as np
import pytest

import subdivkit
from gil import releases_the_gil
from reference import sphere_counts

SMALL = dict(schemes=["midpoint", "incenter"], bases=["octahedron"], precisions=["double"],
             radii=[1.0], centres=["origin"], rotations=0, max_faces=2048, threads=1,
             max_memory=256 << 20)


def test_report_counts_and_stability():
    report = subdivkit.stress(**SMALL)
    assert [(c["scheme"], c["base"], c["precision"]) for c in report["configs"]] == [
        ("midpoint", "octahedron", "double"), ("incenter", "octahedron", "double")]
    for config in report["configs"]:
        levels = config["levels"]
        for row in levels:
            v, _, f = sphere_counts(config["scheme"], "octahedron", row["level"])
            assert (row["vertices"], row["faces"]) == (v, f) and f <= 2048
            assert row["euler"] == 2 and row["closed_manifold"] and row["oriented"]
        # every level up to the face budget is stable for double on the unit sphere
        assert config["deepest_stable"] == levels[-1]["level"]
        assert "2048" in config["next_failure"]


def test_level_hashes_equal_the_meshes_sphere_makes():
    # Two code paths to the same mesh: stress's refinement and sphere(); bit-identical bytes.
    report = subdivkit.stress(**SMALL)
    for config in report["configs"]:
        for row in config["levels"]:
            mesh = subdivkit.sphere(scheme=config["scheme"], base="octahedron", level=row["level"],
                                    normals="none")
            assert int(row["hash"], 16) == subdivkit.check_mesh(mesh)["hash"], row["level"]


def test_float_and_far_placements_run():
    report = subdivkit.stress(schemes=["centroid"], bases=["tetrahedron"],
                              precisions=["float", "double"], radii=[1e-3],
                              centres=[(1e3, 0.0, -2e3)], rotations=1, max_faces=500, threads=2,
                              max_memory=256 << 20)
    assert len(report["configs"]) == 4  # 2 precisions x (no rotation, one rotation)
    for config in report["configs"]:
        assert config["placement"]["centre"] == [1e3, 0.0, -2e3]
        assert config["deepest_stable"] >= 0


def test_equals_the_cli_json(run_cli):
    out = run_cli("stress", "--format", "json", "--schemes", "midpoint,incenter", "--bases",
                  "octahedron", "--precisions", "double", "--radii", "1", "--centres", "origin",
                  "--rotations", "0", "--max-faces", "2048", "--threads", "1", "--max-memory", "256")
    cli = json.loads(out.stdout)
    ours = subdivkit.stress(**SMALL)
    assert ours["configs"] == cli["configs"]
    assert ours["options"] == cli["options"]


def test_stress_releases_the_gil():
    args = dict(SMALL, max_faces=50_000, schemes=["midpoint"])
    assert releases_the_gil(lambda: subdivkit.stress(**args))


@pytest.mark.parametrize("change,match", [
    (dict(precisions=["half"]), "half"),
    (dict(schemes=["loop"]), "loop"),
    (dict(max_faces=3), "below 4"),
    (dict(centres=["nowhere"]), "nowhere"),
    (dict(centres=[(1.0, 2.0)]), "2 coordinates"),
    (dict(threads=-1), "negative"),
    (dict(radii=[-1.0]), ""),
])
def test_stress_errors(change, match):
    with pytest.raises(ValueError, match=match):
        subdivkit.stress(**dict(SMALL, **change))


# --- check_mesh ---------------------------------------------------------------------------

def test_a_good_sphere_passes_every_check():
    c = subdivkit.check_mesh(subdivkit.sphere(level=2, base="icosahedron"), self_intersections=True)
    assert c["closed_manifold"] and c["oriented"] and c["euler"] == 2 and c["problem"] == ""
    assert (c["degenerate"], c["inverted"], c["self_intersections"]) == (0, 0, 0)
    assert c["max_relative_radial_error"] < 4 * np.finfo(float).eps


def test_inside_out_faces_are_inverted(cube):
    v, f = cube
    c = subdivkit.check_mesh(subdivkit.Mesh.from_arrays(v, f[:, ::-1]))
    assert c["inverted"] == 12 and c["oriented"]
    assert c["max_relative_radial_error"] == pytest.approx(np.sqrt(3) - 1, rel=1e-15)


def test_open_and_degenerate_meshes_are_reported():
    v = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]], dtype=float)
    c = subdivkit.check_mesh(subdivkit.Mesh.from_arrays(v, [[0, 1, 3], [0, 2, 1]]),
                             subdivkit.Sphere(center=(0.3, 0.3, -1.0)))
    assert not c["closed_manifold"] and c["problem"]
    assert c["degenerate"] == 1 and c["min_angle_deg"] == 0.0


def test_a_folded_octahedron_intersects_itself():
    mesh = subdivkit.base_solid("octahedron")
    v = mesh.positions.copy()
    v[0] = (-1.0, 0.6, 0.0)  # the +x vertex pushed through to beside the -x one: fans cross
    c = subdivkit.check_mesh(subdivkit.Mesh.from_arrays(v, mesh.faces), self_intersections=True)
    assert c["self_intersections"] > 0


def test_self_intersections_need_a_closed_mesh(right_triangle):
    with pytest.raises(ValueError, match="closed manifold"):
        subdivkit.check_mesh(subdivkit.Mesh.from_arrays(*right_triangle), self_intersections=True)
