"""glTF: numpy -> mesh -> glTF -> numpy round trips, checked with an independent GLB reader,
the Khronos glTF-Validator and the CLI; file errors arrive as OSError."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

import subdivkit
from glb_reader import read_glb


def random_patch(seed: int = 1, n: int = 6):
    """An n x n grid of squares, two triangles each, with random heights and float64 noise."""
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid(np.arange(n + 1.0), np.arange(n + 1.0))
    v = np.stack([x.ravel(), y.ravel(), rng.normal(size=x.size)], axis=1) + rng.normal(
        scale=1e-3, size=(x.size, 3))
    idx = np.arange(x.size).reshape(n + 1, n + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    f = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return v, f.astype(np.int32)


@pytest.mark.parametrize("suffix", [".glb", ".gltf"])
def test_numpy_to_gltf_to_numpy(tmp_path, suffix):
    v, f = random_patch()
    mesh = subdivkit.Mesh.from_arrays(v, f)
    mesh = mesh.with_normals(subdivkit.vertex_normals(mesh, "area"))
    path = tmp_path / f"patch{suffix}"
    subdivkit.write_gltf(path, mesh)
    back = subdivkit.read_gltf(str(path))
    # glTF stores float32: the round trip is exact up to that one rounding.
    np.testing.assert_array_equal(back.positions, v.astype(np.float32).astype(np.float64))
    np.testing.assert_array_equal(back.normals, mesh.normals.astype(np.float32))
    np.testing.assert_array_equal(back.faces, f)
    assert back.positions.dtype == np.float64 and back.faces.dtype == np.int32


def test_the_file_holds_the_arrays(tmp_path):
    mesh = subdivkit.sphere(level=4, base="icosahedron")
    path = tmp_path / "s.glb"
    subdivkit.write_gltf(path, mesh)
    doc, arrays = read_glb(path)
    np.testing.assert_array_equal(arrays["POSITION"], mesh.positions.astype(np.float32))
    np.testing.assert_array_equal(arrays["NORMAL"], mesh.normals.astype(np.float32))
    np.testing.assert_array_equal(arrays["indices"], mesh.faces)
    assert doc["asset"]["generator"].startswith("subdivkit")
    pos = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
    np.testing.assert_array_equal(pos["min"], arrays["POSITION"].min(axis=0))
    np.testing.assert_array_equal(pos["max"], arrays["POSITION"].max(axis=0))


def test_a_mesh_without_normals_is_written_without_them(tmp_path):
    path = tmp_path / "bare.glb"
    subdivkit.write_gltf(path, subdivkit.sphere(level=1, normals="none"), material=None)
    doc, arrays = read_glb(path)
    assert "NORMAL" not in arrays and "materials" not in doc
    assert subdivkit.read_gltf(path).normals is None
    assert subdivkit.read_gltf_material(path) is None


def test_material_round_trip(tmp_path):
    path = tmp_path / "m.glb"
    material = subdivkit.Material(ka=(0.0, 0.1, 0.2), kd=(0.25, 0.5, 0.75), ks=(1.0, 1.0, 1.0),
                                  shininess=64.0, ke=(0.0, 0.0, 0.125))
    subdivkit.write_gltf(path, subdivkit.sphere(level=1), material=material)
    back = subdivkit.read_gltf_material(path)
    assert (back.ka, back.kd, back.ks, back.shininess, back.ke) == (
        material.ka, material.kd, material.ks, material.shininess, material.ke)


def test_gltf_info(tmp_path):
    path = tmp_path / "i.glb"
    mesh = subdivkit.sphere(level=2)
    subdivkit.write_gltf(path, mesh)
    info = subdivkit.gltf_info(path)
    assert (info["vertices"], info["triangles"]) == (mesh.n_vertices, mesh.n_faces)
    assert info["has_normals"] and info["index_type"] == "uint16"
    assert info["file_bytes"] == path.stat().st_size


def test_files_pass_the_khronos_validator(tmp_path, source_dir):
    script = source_dir / "tools" / "gltf_validate.mjs"
    if shutil.which("node") is None or not (source_dir / "tools/node_modules/gltf-validator").is_dir():
        pytest.skip("node or the gltf-validator npm package is missing (tools/setup.sh installs them)")
    v, f = random_patch(seed=3)
    subdivkit.write_gltf(tmp_path / "patch.glb", subdivkit.Mesh.from_arrays(v, f))
    subdivkit.write_gltf(tmp_path / "flat.gltf", subdivkit.sphere(level=2, normals="flat"))
    subdivkit.write_gltf(tmp_path / "big.glb", subdivkit.sphere(level=7))  # uint32 indices
    result = subprocess.run(["node", str(script), str(tmp_path)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_reads_what_the_cli_wrote(run_cli, tmp_path):
    out = tmp_path / "cli.gltf"
    run_cli("sphere", "--scheme", "centroid", "--level", "3", "--base", "octahedron", "-o", str(out))
    back = subdivkit.read_gltf(out)
    mesh = subdivkit.sphere(scheme="centroid", level=3, base="octahedron")
    np.testing.assert_array_equal(back.positions, mesh.positions.astype(np.float32))
    np.testing.assert_array_equal(back.faces, mesh.faces)


# --- IOError -> OSError, InvalidInput -> ValueError ----------------------------------------

def test_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(OSError, match="missing.glb"):
        subdivkit.read_gltf(tmp_path / "missing.glb")


def test_malformed_file_is_an_os_error(tmp_path):
    path = tmp_path / "junk.glb"
    path.write_bytes(b"glTF\x02\x00\x00\x00garbage")
    with pytest.raises(OSError, match="junk.glb"):
        subdivkit.read_gltf(path)
    with pytest.raises(OSError, match="junk.glb"):
        subdivkit.gltf_info(path)


def test_unwritable_path_is_an_os_error(tmp_path):
    with pytest.raises(OSError, match="no_such_dir"):
        subdivkit.write_gltf(tmp_path / "no_such_dir" / "x.glb", subdivkit.sphere(level=0))
    assert not (tmp_path / "no_such_dir").exists()


def test_bad_write_requests_are_value_errors(tmp_path):
    mesh = subdivkit.sphere(level=0)
    with pytest.raises(ValueError, match="extension"):
        subdivkit.write_gltf(tmp_path / "x.obj", mesh)
    empty = subdivkit.Mesh.from_arrays(np.zeros((0, 3)), np.zeros((0, 3), dtype=int))
    with pytest.raises(ValueError):
        subdivkit.write_gltf(tmp_path / "empty.glb", empty)
    with pytest.raises(ValueError, match="unit"):
        subdivkit.write_gltf(tmp_path / "n.glb", mesh.with_normals(2.0 * mesh.normals))
    with pytest.raises(ValueError):
        subdivkit.write_gltf(tmp_path / "m.glb", mesh, material=subdivkit.Material(kd=(2.0, 0, 0)))
    assert list(tmp_path.iterdir()) == []


def test_reader_warnings_are_user_warnings_and_strict_makes_them_errors(source_dir):
    bad = source_dir / "tests" / "data" / "bad"
    path = bad / "warn" / "normals_not_unit.gltf"
    with pytest.warns(UserWarning, match=r"accessors\[1\] .*3 of 4 normals are not unit length"):
        mesh = subdivkit.read_gltf(path)
    np.testing.assert_allclose(np.linalg.norm(mesh.normals[:3], axis=1), 1.0, atol=1e-6)
    with pytest.raises(OSError, match="strict: warnings are errors"):
        subdivkit.read_gltf(path, strict=True)
    info = subdivkit.gltf_info(path)
    assert [w["code"] for w in info["warnings"]] == ["NORMAL_NOT_UNIT"]
    assert info["primitives"][0]["attributes"] == ["POSITION", "NORMAL"]
    # Negative control: the valid tetrahedron warns about nothing, even with strict.
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        subdivkit.read_gltf(bad / "valid" / "tetra.gltf", strict=True)
    assert subdivkit.gltf_info(bad / "valid" / "tetra.gltf")["warnings"] == []
    with pytest.raises(ValueError, match="scene 3 does not exist"):
        subdivkit.read_gltf(bad / "valid" / "tetra.gltf", scene=3)


@pytest.mark.parametrize("args", [
    dict(scheme="midpoint", levels=2, normals="keep"),
    dict(scheme="incenter", levels=1, project="sphere:0,0,0,0.9"),
    dict(scheme="sqrt3", levels=2, normals="area"),
])
def test_subdivide_model_writes_the_cli_bytes(tmp_path, source_dir, run_cli, args):
    """subdivide_model() is `subdivkit subdivide` with the same request: the same bytes."""
    model = source_dir / "tests" / "data" / "khronos" / "BoxTextured.gltf"
    ours = subdivkit.subdivide_model(model, tmp_path / "py.glb", **args)
    flags = [f"--{k}={v}" for k, v in args.items()]
    run_cli("subdivide", str(model), *flags, "-o", str(tmp_path / "cli.glb"))
    assert (tmp_path / "py.glb").read_bytes() == (tmp_path / "cli.glb").read_bytes()
    fan = {"midpoint": 4, "incenter": 3, "sqrt3": 3}[args["scheme"]] ** args["levels"]
    assert ours["triangles"] == 12 * fan and ours["closed"]
    assert "TEXCOORD_0" in ours["per_corner"]


def test_subdivide_model_refuses_bad_requests_and_writes_nothing(tmp_path, source_dir):
    model = source_dir / "tests" / "data" / "khronos" / "Box.gltf"
    for bad in (dict(scheme="loop"), dict(levels=-1), dict(levels=30), dict(project="cube"),
                dict(normals="magic")):
        with pytest.raises(ValueError):
            subdivkit.subdivide_model(model, tmp_path / "out.glb", **bad)
    with pytest.raises(ValueError):
        subdivkit.subdivide_model(model, tmp_path / "out.obj")
    with pytest.raises(OSError):
        subdivkit.subdivide_model(tmp_path / "missing.glb", tmp_path / "out.glb")
    assert list(tmp_path.iterdir()) == []
