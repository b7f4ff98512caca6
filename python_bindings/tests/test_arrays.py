"""Arrays across the boundary: shapes, dtypes, zero-copy views, conversions."""

from __future__ import annotations

import gc

import numpy as np
import pytest

import subdivkit
from reference import sphere_counts


def test_readme_example_shape():
    assert subdivkit.sphere(level=3).faces.shape == (256, 3)


@pytest.mark.parametrize("scheme", ["midpoint", "centroid", "incenter"])
def test_shapes_and_dtypes(scheme):
    mesh = subdivkit.sphere(scheme=scheme, level=2, base="octahedron")
    v, _, f = sphere_counts(scheme, "octahedron", 2)
    assert mesh.positions.shape == (v, 3) and mesh.positions.dtype == np.float64
    assert mesh.normals.shape == (v, 3) and mesh.normals.dtype == np.float64
    assert mesh.faces.shape == (f, 3) and mesh.faces.dtype == np.int32
    assert (mesh.n_vertices, mesh.n_faces) == (v, f)


def test_views_are_zero_copy_and_read_only():
    mesh = subdivkit.sphere(level=2)
    a, b = mesh.positions, mesh.positions
    assert np.shares_memory(a, b), "two reads of positions should view the same storage"
    assert np.shares_memory(mesh.faces, mesh.faces)
    assert np.shares_memory(mesh.normals, mesh.normals)
    for view in (mesh.positions, mesh.normals, mesh.faces):
        assert not view.flags.writeable
        assert view.flags.c_contiguous
        with pytest.raises(ValueError):
            view[0, 0] = 7


def test_views_keep_the_mesh_alive():
    positions = subdivkit.sphere(level=3, radius=2.5).positions
    gc.collect()
    np.testing.assert_allclose(np.linalg.norm(positions, axis=1), 2.5, rtol=1e-15)


def test_from_arrays_keeps_values_exactly(cube):
    v, f = cube
    mesh = subdivkit.Mesh.from_arrays(v, f)
    np.testing.assert_array_equal(mesh.positions, v)
    np.testing.assert_array_equal(mesh.faces, f)
    assert mesh.normals is None
    assert mesh.is_closed_manifold() and mesh.euler_characteristic() == 2
    assert mesh.signed_volume() == pytest.approx(8.0, rel=1e-15)


@pytest.mark.parametrize("vdtype", [np.float64, np.float32, np.int32, np.int64])
@pytest.mark.parametrize("fdtype", [np.int32, np.int64, np.uint32, np.uint16, np.uint64])
def test_from_arrays_converts_real_and_integer_dtypes(cube, vdtype, fdtype):
    v, f = cube
    mesh = subdivkit.Mesh.from_arrays(v.astype(vdtype), f.astype(fdtype))
    np.testing.assert_array_equal(mesh.positions, v)
    np.testing.assert_array_equal(mesh.faces, f)


def test_from_arrays_accepts_lists_and_non_contiguous_arrays(cube):
    v, f = cube
    fortran = np.asfortranarray(v)
    strided = np.zeros((8, 6))
    strided[:, ::2] = v
    for vertices in (v.tolist(), fortran, strided[:, ::2]):
        mesh = subdivkit.Mesh.from_arrays(vertices, f.tolist())
        np.testing.assert_array_equal(mesh.positions, v)


def test_float32_input_is_widened_exactly():
    v = np.array([[0.1, 0.2, 0.3], [1.1, 0.0, 0.0], [0.0, 1.3, 0.0]], dtype=np.float32)
    mesh = subdivkit.Mesh.from_arrays(v, [[0, 1, 2]])
    np.testing.assert_array_equal(mesh.positions, v.astype(np.float64))


def test_normals_attach_and_detach(cube):
    v, f = cube
    n = v / np.linalg.norm(v, axis=1, keepdims=True)
    mesh = subdivkit.Mesh.from_arrays(v, f, normals=n)
    np.testing.assert_array_equal(mesh.normals, n)
    assert mesh.without_normals().normals is None
    again = mesh.without_normals().with_normals(-n)
    np.testing.assert_array_equal(again.normals, -n)
    np.testing.assert_array_equal(mesh.normals, n)  # the original is unchanged


def test_computed_normals_are_owned_writable_arrays():
    mesh = subdivkit.sphere(level=1, normals="none")
    n = subdivkit.vertex_normals(mesh, "max")
    assert n.shape == (mesh.n_vertices, 3) and n.dtype == np.float64 and n.flags.writeable
    assert not np.shares_memory(n, mesh.positions)


def test_empty_mesh():
    mesh = subdivkit.Mesh.from_arrays(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int32))
    assert mesh.positions.shape == (0, 3) and mesh.faces.shape == (0, 3)
    assert subdivkit.subdivide(mesh, "midpoint", 3).n_faces == 0
