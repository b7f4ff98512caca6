"""Normals against closed forms and a second (numpy) implementation."""

from __future__ import annotations

import numpy as np
import pytest

import subdivkit

METHODS = ["uniform", "area", "angle", "max"]


def numpy_vertex_normals(v: np.ndarray, f: np.ndarray, method: str) -> np.ndarray:
    """A second implementation of face-averaged vertex normals, straight from the definitions."""
    out = np.zeros_like(v)
    p = v[f]
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    unit = cross / np.linalg.norm(cross, axis=1, keepdims=True)
    for c in range(3):
        e1 = p[:, (c + 1) % 3] - p[:, c]
        e2 = p[:, (c + 2) % 3] - p[:, c]
        if method == "uniform":
            w = unit
        elif method == "area":
            w = cross
        elif method == "angle":
            angle = np.arctan2(np.linalg.norm(np.cross(e1, e2), axis=1), np.einsum("ij,ij->i", e1, e2))
            w = unit * angle[:, None]
        else:  # Max 1999: e1 x e2 / (|e1|^2 |e2|^2)
            w = np.cross(e1, e2) / (np.einsum("ij,ij->i", e1, e1) * np.einsum("ij,ij->i", e2, e2))[:, None]
        np.add.at(out, f[:, c], w)
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def test_face_normal_of_the_right_triangle(right_triangle):
    mesh = subdivkit.Mesh.from_arrays(*right_triangle)
    np.testing.assert_array_equal(subdivkit.face_normals(mesh), [[0.0, 0.0, 1.0]])


@pytest.mark.parametrize("method", METHODS)
def test_octahedron_vertex_normals_point_along_the_axes(method):
    # Each vertex of the octahedron sees four congruent faces arranged symmetrically about its
    # axis, so every weighting gives the axis itself.
    mesh = subdivkit.base_solid("octahedron")
    np.testing.assert_allclose(subdivkit.vertex_normals(mesh, method), mesh.positions, atol=1e-15)


@pytest.mark.parametrize("method", METHODS)
def test_equal_to_a_numpy_implementation(method, cube):
    v, f = cube
    v = v * (1.0, 2.0, 0.5) + 0.1 * np.sin(np.arange(24.0)).reshape(8, 3)  # no symmetry left
    mesh = subdivkit.Mesh.from_arrays(v, f)
    np.testing.assert_allclose(subdivkit.vertex_normals(mesh, method),
                               numpy_vertex_normals(v, f, method), atol=1e-14)


def test_max_weights_are_exact_on_a_sphere():
    # Max (1999): exact when a vertex's neighbours lie on a common sphere through it.
    mesh = subdivkit.sphere(scheme="incenter", level=3, normals="none")
    exact = mesh.positions / np.linalg.norm(mesh.positions, axis=1, keepdims=True)
    np.testing.assert_allclose(subdivkit.vertex_normals(mesh, "max"), exact, atol=1e-12)
    assert np.abs(subdivkit.vertex_normals(mesh, "uniform") - exact).max() > 1e-6


def test_analytic_normals_of_an_offset_sphere(cube):
    mesh = subdivkit.Mesh.from_arrays(*cube)
    sphere = subdivkit.Sphere(center=(0.0, 0.0, -1.0), radius=2.0)
    n = subdivkit.analytic_normals(mesh, sphere)
    d = cube[0] - (0.0, 0.0, -1.0)
    np.testing.assert_allclose(n, d / np.linalg.norm(d, axis=1, keepdims=True), atol=1e-15)


def test_zero_area_faces_contribute_nothing():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [2, 0, 0]], dtype=float)
    f = np.array([[0, 1, 2], [0, 3, 1]])  # the second face is a sliver of zero area
    mesh = subdivkit.Mesh.from_arrays(v, f)
    n = subdivkit.vertex_normals(mesh, "area")
    np.testing.assert_array_equal(n[3], [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(n[:3], np.tile([0.0, 0.0, 1.0], (3, 1)))
    np.testing.assert_array_equal(subdivkit.face_normals(mesh)[1], [0.0, 0.0, 0.0])
