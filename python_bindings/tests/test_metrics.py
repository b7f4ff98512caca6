"""Metrics against closed forms on the octahedron and a right triangle, and a numpy quadrature."""

from __future__ import annotations

import math

import numpy as np
import pytest

import subdivkit

FACE_DISTANCE = 1.0 / math.sqrt(3.0)  # from the centre to each face plane of the unit octahedron


def test_octahedron_sphere_error_closed_form():
    e = subdivkit.sphere_error(subdivkit.base_solid("octahedron"))
    assert e["max_vertex_deviation"] <= 1e-16
    assert e["max_deviation"] == pytest.approx(1 - FACE_DISTANCE, rel=1e-14)
    # The farthest sphere point from the mesh is over a face centre, at the same distance.
    assert e["hausdorff"] == pytest.approx(1 - FACE_DISTANCE, rel=1e-14)
    assert e["hausdorff_sphere_to_mesh"] == pytest.approx(1 - FACE_DISTANCE, rel=1e-12)
    # 8 equilateral faces of side sqrt(2); |x| + |y| + |z| <= 1 has volume 4/3.
    assert e["area"] == pytest.approx(4 * math.sqrt(3), rel=1e-14)
    assert e["volume"] == pytest.approx(4 / 3, rel=1e-14)
    assert e["area_error"] == pytest.approx(math.sqrt(3) / math.pi - 1, rel=1e-13)
    assert e["volume_error"] == pytest.approx(1 / math.pi - 1, rel=1e-13)


def test_mean_deviation_equals_a_numpy_quadrature():
    # Centroid rule on the n^2 congruent cells of one face (all eight faces are congruent):
    # n(n+1)/2 upward cells and n(n-1)/2 downward ones.
    n = 400
    i, j = np.meshgrid(np.arange(n), np.arange(n))
    up, down = i + j < n, i + j < n - 1
    a = np.concatenate([(i[up] + 1 / 3) / n, (i[down] + 2 / 3) / n])
    b = np.concatenate([(j[up] + 1 / 3) / n, (j[down] + 2 / 3) / n])
    corners = np.eye(3)
    x = a[:, None] * corners[0] + b[:, None] * corners[1] + (1 - a - b)[:, None] * corners[2]
    d = 1.0 - np.linalg.norm(x, axis=1)
    e = subdivkit.sphere_error(subdivkit.base_solid("octahedron"), quadrature_splits=4)
    assert e["mean_deviation"] == pytest.approx(d.mean(), rel=1e-4)
    assert e["rms_deviation"] == pytest.approx(math.sqrt((d * d).mean()), rel=1e-4)


def test_offset_sphere_error_is_relative_to_its_centre():
    mesh = subdivkit.sphere(level=3, radius=2.0)
    shifted = subdivkit.Mesh.from_arrays(mesh.positions + (10.0, -5.0, 3.0), mesh.faces)
    at_origin = subdivkit.sphere_error(mesh, subdivkit.Sphere(radius=2.0))
    moved = subdivkit.sphere_error(shifted, subdivkit.Sphere(center=(10.0, -5.0, 3.0), radius=2.0))
    assert moved["max_deviation"] == pytest.approx(at_origin["max_deviation"], rel=1e-9)
    assert moved["volume_error"] == pytest.approx(at_origin["volume_error"], rel=1e-9)


def test_vertex_normal_error_of_a_known_tilt():
    mesh = subdivkit.base_solid("octahedron")
    p = mesh.positions
    t = np.roll(p, 1, axis=1)  # perpendicular to each axis vertex
    theta = 0.125
    e = subdivkit.vertex_normal_error(mesh, np.cos(theta) * p + np.sin(theta) * t)
    assert (e["max"], e["mean"], e["rms"]) == pytest.approx((theta, theta, theta), rel=1e-14)
    assert (e["samples"], e["undefined"]) == (6, 0)


def test_flat_normals_are_off_by_the_face_angle():
    e = subdivkit.vertex_normal_error(subdivkit.sphere(level=0, base="octahedron", normals="flat"))
    angle = math.acos(1 / math.sqrt(3))
    assert e["max"] == pytest.approx(angle, rel=1e-14) and e["mean"] == pytest.approx(angle, rel=1e-14)
    assert e["samples"] == 24


def test_interpolated_radial_normals_are_exact_on_the_octahedron():
    # With n_i = p_i, the interpolated normal is normalize(sum l_i p_i) = normalize(x): exact.
    mesh = subdivkit.base_solid("octahedron")
    e = subdivkit.interpolated_normal_error(mesh, mesh.positions, density=5)
    assert e["max"] < 1e-14 and e["samples"] == 8 * 25


def test_zero_normals_are_undefined_samples():
    mesh = subdivkit.base_solid("tetrahedron")
    n = mesh.positions.copy()
    n[2] = 0.0
    e = subdivkit.vertex_normal_error(mesh, n)
    assert (e["samples"], e["undefined"]) == (3, 1)


def test_quality_of_the_octahedron_and_a_right_triangle(right_triangle):
    q = subdivkit.triangle_quality(subdivkit.base_solid("octahedron"))
    assert q["min_angle_deg"] == pytest.approx(60) and q["max_angle_deg"] == pytest.approx(60)
    assert q["max_aspect"] == pytest.approx(1) and q["max_edge_ratio"] == pytest.approx(1)
    assert q["valence"] == {4: 6} and q["degenerate"] == 0
    r = subdivkit.triangle_quality(subdivkit.Mesh.from_arrays(*right_triangle))
    assert r["min_angle_deg"] == pytest.approx(math.degrees(math.atan2(3, 4)), rel=1e-14)
    assert r["max_angle_deg"] == pytest.approx(90.0, rel=1e-14)
    assert r["max_aspect"] == pytest.approx(2.5 / 2.0, rel=1e-14)  # R = 5/2, r_in = 1
    assert r["max_edge_ratio"] == pytest.approx(5 / 3, rel=1e-14)


def test_metric_errors():
    mesh = subdivkit.base_solid("octahedron")
    with pytest.raises(ValueError, match="no normals"):
        subdivkit.vertex_normal_error(mesh)
    with pytest.raises(ValueError, match="normals has 2 rows"):
        subdivkit.vertex_normal_error(mesh, np.ones((2, 3)))
    with pytest.raises(ValueError):
        subdivkit.sphere_error(mesh, quadrature_splits=0)
    with pytest.raises(ValueError):
        subdivkit.sphere_error(mesh, hausdorff_samples=-1)
    with pytest.raises(ValueError):
        subdivkit.interpolated_normal_error(mesh, mesh.positions, density=0)
