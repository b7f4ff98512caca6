"""Every error mapping: InvalidInput -> ValueError, TopologyError -> subdivkit.TopologyError
(a ValueError), IOError -> OSError, wrong array kinds -> TypeError; messages say what failed."""

from __future__ import annotations

import numpy as np
import pytest

import subdivkit

TRI = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])


def test_topology_error_is_a_value_error():
    assert issubclass(subdivkit.TopologyError, ValueError)
    assert subdivkit.TopologyError.__module__ == "subdivkit"


@pytest.mark.parametrize("call,match", [
    (lambda: subdivkit.sphere(scheme="loop"), "unknown scheme 'loop'"),
    (lambda: subdivkit.sphere(base="cube"), "cube"),
    (lambda: subdivkit.sphere(level=-1), "level -1 is negative"),
    (lambda: subdivkit.sphere(radius=0.0), "radius 0 is not a positive"),
    (lambda: subdivkit.sphere(radius=float("nan")), "radius nan"),
    (lambda: subdivkit.sphere(normals="smooth"), "smooth"),
    (lambda: subdivkit.sphere(level=15), "exceeds OpenMesh's int handles"),
    (lambda: subdivkit.subdivide(subdivkit.base_solid("octahedron"), "midpoint", -2),
     "level count -2 is negative"),
    (lambda: subdivkit.subdivide(subdivkit.base_solid("octahedron"), "midpoint", 1, "plane"),
     "unknown projector 'plane'"),
    (lambda: subdivkit.Sphere(radius=-1.0), "radius -1"),
    (lambda: subdivkit.Sphere(center=(0.0, float("inf"), 0.0)), "not finite"),
    (lambda: subdivkit.vertex_normals(subdivkit.base_solid("octahedron"), "cotan"),
     "unknown normal weighting 'cotan'"),
    (lambda: subdivkit.analytic_normals(
        subdivkit.Mesh.from_arrays(TRI, [[0, 1, 2]]), subdivkit.Sphere()), "at the centre"),
    (lambda: subdivkit.refined_counts("midpoint", 4, 6, 4, -1), "negative"),
])
def test_invalid_input_is_a_value_error(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize("vertices,faces,match", [
    (np.zeros((3, 2)), [[0, 1, 2]], r"vertices must have shape \(n, 3\), got \(3, 2\)"),
    (np.zeros(9), [[0, 1, 2]], r"vertices must have shape \(n, 3\), got \(9,\)"),
    (TRI, [0, 1, 2], r"faces must have shape \(n, 3\), got \(3,\)"),
    (TRI, [[0, 1, 2, 0]], r"faces must have shape \(n, 3\), got \(1, 4\)"),
    (TRI, [[0, 1, 3]], "triangle 0 refers to vertex 3 of 3"),
    (TRI, [[0, -1, 2]], "triangle 0 refers to vertex -1 of 3"),
    (TRI, np.array([[0, 1, 2**63 + 5]], dtype=np.uint64), "out of range"),
    (TRI, [[0, 1, 1]], "triangle 0 repeats a vertex"),
    ([[0, 0, 0], [1, np.nan, 0], [0, 1, 0]], [[0, 1, 2]], "vertex 1 has a non-finite coordinate"),
])
def test_bad_arrays_are_value_errors(vertices, faces, match):
    with pytest.raises(ValueError, match=match):
        subdivkit.Mesh.from_arrays(vertices, faces)


def test_bad_normals_are_value_errors():
    mesh = subdivkit.Mesh.from_arrays(TRI, [[0, 1, 2]])
    with pytest.raises(ValueError, match="normals has 2 rows for 3 vertices"):
        mesh.with_normals(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="normals: row 1 is not finite"):
        mesh.with_normals([[0, 0, 1], [0, np.inf, 1], [0, 0, 1]])


def test_non_manifold_input_is_a_topology_error():
    # Three triangles around one edge (0, 1): an edge with three faces.
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    with pytest.raises(subdivkit.TopologyError, match="triangle 2 .* non-manifold"):
        subdivkit.Mesh.from_arrays(v, [[0, 1, 2], [1, 0, 3], [0, 1, 4]])


def test_inconsistent_orientation_is_a_topology_error():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], dtype=float)
    with pytest.raises(subdivkit.TopologyError, match="triangle 1"):
        subdivkit.Mesh.from_arrays(v, [[0, 1, 2], [1, 2, 3]])


@pytest.mark.parametrize("vertices,faces,match", [
    (np.array([["a", "b", "c"]] * 3), [[0, 1, 2]], "vertices must hold real numbers.*<U1"),
    (np.ones((3, 3), dtype=bool), [[0, 1, 2]], "vertices must hold real numbers.*bool"),
    (np.ones((3, 3), dtype=complex), [[0, 1, 2]], "vertices must hold real numbers.*complex"),
    (TRI, [[0.0, 1.0, 2.0]], "faces must hold integers.*float64"),
    (TRI, np.array([[True, False, True]]), "faces must hold integers.*bool"),
    (None, [[0, 1, 2]], "vertices must be an array, not None"),
    (TRI, None, "faces must be an array, not None"),
])
def test_wrong_array_kinds_are_type_errors(vertices, faces, match):
    with pytest.raises(TypeError, match=match):
        subdivkit.Mesh.from_arrays(vertices, faces)


def test_wrong_projector_type_is_a_type_error():
    with pytest.raises(TypeError, match="projector must be 'sphere', 'none', None, a Sphere or a "
                                        "callable, got int"):
        subdivkit.subdivide(subdivkit.base_solid("octahedron"), "midpoint", 1, 3)


def test_wrong_argument_types_are_type_errors():
    with pytest.raises(TypeError):
        subdivkit.sphere(level="three")
    with pytest.raises(TypeError):
        subdivkit.subdivide("not a mesh", "midpoint", 1)


def test_python_exceptions_from_a_projector_pass_through():
    with pytest.raises(KeyError, match="nowhere"):
        subdivkit.subdivide(subdivkit.base_solid("tetrahedron"), "incenter", 2,
                            lambda p: {}["nowhere"])
