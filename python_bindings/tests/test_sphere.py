"""sphere(): the CLI's pipeline. Geometry against closed forms, arrays against the CLI's file."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import subdivkit
from glb_reader import read_glb
from reference import LECTURE_TETRAHEDRON, sphere_counts

SCHEMES = ["midpoint", "centroid", "incenter"]
BASES = ["tetrahedron", "octahedron", "icosahedron"]


def test_level_zero_is_the_lectures_tetrahedron():
    mesh = subdivkit.sphere(level=0, normals="none")
    np.testing.assert_allclose(mesh.positions, LECTURE_TETRAHEDRON, rtol=0, atol=1e-16)


@pytest.mark.parametrize("scheme,base,level", itertools.product(SCHEMES, BASES, [0, 1, 3]))
def test_counts_follow_the_closed_form(scheme, base, level):
    mesh = subdivkit.sphere(scheme=scheme, base=base, level=level)
    v, e, f = sphere_counts(scheme, base, level)
    assert (mesh.n_vertices, mesh.n_edges, mesh.n_faces) == (v, e, f)
    assert mesh.euler_characteristic() == 2 and mesh.is_closed_manifold()
    assert subdivkit.refined_counts(scheme, *sphere_counts(scheme, base, 0), level) == (v, e, f)


@pytest.mark.parametrize("scheme", SCHEMES)
@pytest.mark.parametrize("radius", [1.0, 0.25, 7.0])
def test_vertices_lie_on_the_sphere_and_normals_are_radial(scheme, radius):
    mesh = subdivkit.sphere(scheme=scheme, level=3, radius=radius)
    r = np.linalg.norm(mesh.positions, axis=1)
    np.testing.assert_allclose(r, radius, rtol=4e-16 * 4)
    np.testing.assert_allclose(mesh.normals, mesh.positions / r[:, None], atol=1e-15)


@pytest.mark.parametrize("scheme", SCHEMES)
def test_faces_point_outwards(scheme):
    mesh = subdivkit.sphere(scheme=scheme, level=2)
    p = mesh.positions[mesh.faces]
    outward = np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p.mean(axis=1))
    assert (outward > 0).all()
    assert mesh.signed_volume() > 0


def test_midpoint_volume_approaches_the_ball():
    volumes = [subdivkit.sphere(level=k).signed_volume() for k in range(1, 7)]
    errors = [4.0 / 3.0 * np.pi - vol for vol in volumes]
    assert all(e > 0 for e in errors), "an inscribed polyhedron has less volume than the ball"
    ratios = [a / b for a, b in zip(errors, errors[1:])]
    assert 3.5 < ratios[-1] < 4.5, f"midpoint subdivision should converge as h^2, ratios {ratios}"


def test_flat_normals_unweld_the_faces():
    mesh = subdivkit.sphere(level=2, normals="flat")
    assert mesh.n_vertices == 3 * mesh.n_faces
    np.testing.assert_array_equal(mesh.faces.ravel(), np.arange(3 * mesh.n_faces))
    p = mesh.positions[mesh.faces]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    for k in range(3):
        np.testing.assert_allclose(mesh.normals[mesh.faces[:, k]], n, atol=1e-14)


def test_weighted_normals_are_the_vertex_normals_of_the_mesh():
    mesh = subdivkit.sphere(level=3, normals="area")
    bare = subdivkit.sphere(level=3, normals="none")
    assert bare.normals is None
    np.testing.assert_array_equal(mesh.normals, subdivkit.vertex_normals(bare, "area"))


# --- the same arguments give the CLI's arrays ----------------------------------------------

CLI_CASES = [
    dict(scheme="midpoint", level=3, base="tetrahedron", normals="analytic", radius=1.0),
    dict(scheme="centroid", level=2, base="octahedron", normals="max", radius=2.0),
    dict(scheme="incenter", level=2, base="icosahedron", normals="angle", radius=0.5),
    dict(scheme="midpoint", level=1, base="icosahedron", normals="flat", radius=3.0),
    dict(scheme="incenter", level=3, base="tetrahedron", normals="uniform", radius=1.0),
]


@pytest.mark.parametrize("args", CLI_CASES, ids=lambda a: "-".join(str(v) for v in a.values()))
def test_equals_the_cli_for_the_same_arguments(args, run_cli, tmp_path):
    out = tmp_path / "cli.glb"
    run_cli("sphere", *(f"--{k}={v}" for k, v in args.items()), "-o", str(out))
    _, cli = read_glb(out)
    mesh = subdivkit.sphere(**args)
    np.testing.assert_array_equal(cli["POSITION"], mesh.positions.astype(np.float32))
    np.testing.assert_array_equal(cli["NORMAL"], mesh.normals.astype(np.float32))
    np.testing.assert_array_equal(cli["indices"], mesh.faces)


# --- sphere_buffers(): the CLI's pipeline, its path and its bytes -----------------------------

BUFFER_CASES = [
    (dict(level=4), "direct"),
    (dict(level=3, base="octahedron", normals="none", radius=2.5), "direct"),
    (dict(pixels=512.0), "direct"),  # the target chooses icosahedron midpoint level 4
    (dict(level=6, threads=2), "direct"),
    (dict(level=3, force_generic=True), "generic"),
    (dict(scheme="centroid", level=2, base="icosahedron", normals="area"), "generic"),
    (dict(level=2, normals="flat", radius=0.5), "generic"),
]


def _cli_args(args: dict) -> list[str]:
    out = []
    for k, v in args.items():
        if k == "force_generic":
            if v:
                out.append("--generic")
        else:
            out.append(f"--{k.replace('_', '-')}={v}")
    return out


@pytest.mark.parametrize("args,path", BUFFER_CASES, ids=lambda a: str(a))
def test_sphere_buffers_write_the_clis_bytes_on_the_clis_path(args, path, run_cli, tmp_path):
    if not hasattr(subdivkit, "write_gltf"):
        pytest.skip("the io module is not built")
    cli_file, py_file = tmp_path / "cli.glb", tmp_path / "py.glb"
    out = run_cli("sphere", *_cli_args(args), "-o", str(cli_file)).stdout
    buffers = subdivkit.sphere_buffers(**args)
    assert buffers.path == path
    assert f"({path} path" in out, out  # the CLI took the same path
    subdivkit.write_gltf(py_file, buffers)
    assert py_file.read_bytes() == cli_file.read_bytes()
    assert buffers.timings["buffers"] > 0


def test_byte_comparison_can_fail(run_cli, tmp_path):
    """Negative control: another level gives other bytes."""
    if not hasattr(subdivkit, "write_gltf"):
        pytest.skip("the io module is not built")
    run_cli("sphere", "--level=4", "-o", str(tmp_path / "cli.glb"))
    subdivkit.write_gltf(tmp_path / "py.glb", subdivkit.sphere_buffers(level=3))
    assert (tmp_path / "py.glb").read_bytes() != (tmp_path / "cli.glb").read_bytes()


def test_direct_buffers_are_the_generic_mesh_in_float32():
    """The direct path (no connectivity) against sphere()'s double mesh, an independent build:
    the same positions and triangles, normals within 1 float ulp (the direct path writes the
    direction it projected along, the generic one the normal of the projected point)."""
    fast = subdivkit.sphere_buffers(level=5, base="icosahedron", radius=3.0)
    mesh = subdivkit.sphere(level=5, base="icosahedron", radius=3.0)
    assert fast.path == "direct" and (fast.scheme, fast.base, fast.level) == ("midpoint", "icosahedron", 5)
    assert fast.positions.dtype == np.float32 and fast.indices.dtype == np.uint32
    np.testing.assert_array_equal(fast.positions, mesh.positions.astype(np.float32))
    np.testing.assert_array_max_ulp(fast.normals, mesh.normals.astype(np.float32), maxulp=1)
    np.testing.assert_array_equal(fast.indices, mesh.faces)
    assert not fast.positions.flags.writeable
    assert subdivkit.sphere_buffers(level=2, normals="none").normals is None


def test_sphere_accepts_the_clis_error_targets():
    mesh = subdivkit.sphere(pixels=1080.0)
    assert mesh.n_faces == 20480  # icosahedron level 5, as the README's target table says
    with pytest.raises(ValueError, match="cannot be combined"):
        subdivkit.sphere(level=3, pixels=1080.0)
    with pytest.raises(ValueError, match="threads 0"):
        subdivkit.sphere_buffers(threads=0)
