"""subdivide(): the three rules worked out by hand, projectors, and a Python-callable projector."""

from __future__ import annotations

import threading

import numpy as np
import pytest

import subdivkit
from gil import releases_the_gil

BIG = subdivkit.sphere(base="icosahedron", level=6, normals="none")


def new_points(before: subdivkit.Mesh, after: subdivkit.Mesh) -> np.ndarray:
    return after.positions[before.n_vertices:]


def as_set(points: np.ndarray) -> set:
    return {tuple(np.round(p, 12)) for p in points}


#   C (0,3)
#   |\          one right triangle: |AB| = 4, |CA| = 3, |BC| = 5
#   | \         midpoints (2,0) (2,1.5) (0,1.5); centroid (4/3, 1);
#   |  \        incenter (|BC|A + |CA|B + |AB|C) / 12 = (12, 12) / 12 = (1, 1), inradius 1
#   A---B (4,0)
def test_midpoint_splits_the_sides(right_triangle):
    mesh = subdivkit.Mesh.from_arrays(*right_triangle)
    out = subdivkit.subdivide(mesh, "midpoint", 1)
    assert out.n_faces == 4
    np.testing.assert_array_equal(out.positions[:3], mesh.positions)
    assert as_set(new_points(mesh, out)) == {(2.0, 0.0, 0.0), (2.0, 1.5, 0.0), (0.0, 1.5, 0.0)}


def test_centroid_joins_the_centre(right_triangle):
    mesh = subdivkit.Mesh.from_arrays(*right_triangle)
    out = subdivkit.subdivide(mesh, "centroid", 1)
    assert out.n_faces == 3
    np.testing.assert_allclose(new_points(mesh, out), [[4.0 / 3.0, 1.0, 0.0]], atol=1e-15)


def test_incenter_joins_the_incircle_centre(right_triangle):
    mesh = subdivkit.Mesh.from_arrays(*right_triangle)
    out = subdivkit.subdivide(mesh, "incenter", 1)
    np.testing.assert_allclose(new_points(mesh, out), [[1.0, 1.0, 0.0]], atol=1e-15)


def test_input_mesh_is_unchanged(cube):
    mesh = subdivkit.Mesh.from_arrays(*cube)
    subdivkit.subdivide(mesh, "midpoint", 2, "sphere")
    np.testing.assert_array_equal(mesh.positions, cube[0])
    assert mesh.n_faces == 12


@pytest.mark.parametrize("scheme", ["midpoint", "centroid", "incenter"])
def test_sphere_projector_puts_new_vertices_on_the_sphere(cube, scheme):
    mesh = subdivkit.Mesh.from_arrays(*cube)
    sphere = subdivkit.Sphere(center=(0.5, -0.25, 2.0), radius=3.0)
    out = subdivkit.subdivide(mesh, scheme, 2, sphere)
    d = np.linalg.norm(new_points(mesh, out) - np.array(sphere.center), axis=1)
    np.testing.assert_allclose(d, 3.0, rtol=1e-15)
    unit = subdivkit.subdivide(mesh, scheme, 2, "sphere")
    np.testing.assert_allclose(np.linalg.norm(new_points(mesh, unit), axis=1), 1.0, rtol=1e-15)


def test_none_and_no_projector_agree(cube):
    mesh = subdivkit.Mesh.from_arrays(*cube)
    a = subdivkit.subdivide(mesh, "incenter", 2)
    b = subdivkit.subdivide(mesh, "incenter", 2, "none")
    np.testing.assert_array_equal(a.positions, b.positions)
    # flat subdivision keeps every new point on the cube's surface
    assert np.isclose(np.abs(a.positions).max(axis=1), 1.0).all()


# --- a Python callable as projector --------------------------------------------------------

def test_callable_is_called_once_per_new_vertex_with_the_rule_point():
    base = subdivkit.base_solid("tetrahedron")
    seen = []

    def record(p):
        assert isinstance(p, np.ndarray) and p.shape == (3,) and p.dtype == np.float64
        seen.append(p.copy())
        return p

    out = subdivkit.subdivide(base, "midpoint", 1, record)
    assert len(seen) == 6  # one per edge of the tetrahedron
    v = base.positions
    midpoints = {tuple(np.round((v[i] + v[j]) / 2, 12)) for i in range(4) for j in range(i + 1, 4)}
    assert as_set(np.array(seen)) == midpoints
    assert as_set(new_points(base, out)) == midpoints


def test_callable_equals_the_built_in_sphere_projector():
    base = subdivkit.base_solid("icosahedron")
    ours = subdivkit.subdivide(base, "centroid", 3, lambda p: p / np.linalg.norm(p))
    builtin = subdivkit.subdivide(base, "centroid", 3, "sphere")
    np.testing.assert_allclose(ours.positions, builtin.positions, rtol=0, atol=4e-16)
    np.testing.assert_array_equal(ours.faces, builtin.faces)


def test_callable_may_return_any_three_numbers():
    base = subdivkit.base_solid("octahedron")
    out = subdivkit.subdivide(base, "midpoint", 1, lambda p: [0, 0, 2])  # a list of ints
    np.testing.assert_array_equal(new_points(base, out), np.tile([0.0, 0.0, 2.0], (12, 1)))
    ellipsoid = subdivkit.subdivide(base, "midpoint", 2,
                                    lambda p: p / np.linalg.norm(p / (1.0, 2.0, 3.0)))
    q = ellipsoid.positions[base.n_vertices:] / (1.0, 2.0, 3.0)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, rtol=1e-15)


def test_callable_exception_propagates_and_mesh_is_kept():
    base = subdivkit.base_solid("tetrahedron")
    calls = []

    class Rejected(Exception):
        pass

    def reject_late(p):
        calls.append(1)
        if len(calls) == 20:
            raise Rejected("point rejected")
        return p

    with pytest.raises(Rejected, match="point rejected"):
        subdivkit.subdivide(base, "midpoint", 3, reject_late)
    assert len(calls) == 20
    np.testing.assert_array_equal(base.positions, subdivkit.base_solid("tetrahedron").positions)


@pytest.mark.parametrize("bad", [lambda p: "abc", lambda p: [1.0, 2.0], lambda p: None,
                                 lambda p: [[1.0, 2.0, 3.0, 4.0]], lambda p: [np.nan, 0, 0],
                                 lambda p: [np.inf, 0, 0]])
def test_callable_returning_no_point_is_a_value_error(bad):
    with pytest.raises(ValueError, match="projector|not finite"):
        subdivkit.subdivide(subdivkit.base_solid("tetrahedron"), "centroid", 1, bad)


def test_callable_runs_in_threads():
    base = subdivkit.base_solid("octahedron")
    results = [None] * 4

    def work(i):
        results[i] = subdivkit.subdivide(base, "midpoint", 3, lambda p: p / np.linalg.norm(p))

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results[1:]:
        np.testing.assert_array_equal(r.positions, results[0].positions)


@pytest.mark.parametrize("name,call", [
    ("subdivide", lambda: subdivkit.subdivide(subdivkit.base_solid("icosahedron"), "midpoint", 5,
                                              "sphere")),
    ("sphere", lambda: subdivkit.sphere(level=7, normals="max")),
    ("vertex_normals", lambda: subdivkit.vertex_normals(BIG, "angle")),
])
def test_long_calls_release_the_gil(name, call):
    assert releases_the_gil(call), f"{name} held the GIL"


def test_the_gil_detector_sees_a_call_that_holds_the_gil():
    # sum() over a range runs in C without ever dropping the GIL: the detector must say so,
    # or the test above could not fail.
    assert not releases_the_gil(lambda: sum(range(5 * 10**6)), attempts=1)
