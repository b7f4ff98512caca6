"""render(): images against a second renderer (a numpy ray caster of the exact sphere that
evaluates SCENE_FORMAT.md's lighting equation), and against the rasterizer's own inputs."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import subdivkit
from gil import releases_the_gil

SIZE = 96


def scene(**overrides) -> dict:
    s = {"image": {"width": SIZE, "height": SIZE, "background": [0.2, 0.4, 0.6]},
         "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 45}}
    s.update(overrides)
    return s


def ray_cast_unit_sphere(sc: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(colour (H, W, 3) float, hit mask, grazing measure) of the exact unit sphere seen by the
    default camera, lit per pixel centre by the scene's material and lights."""
    w, h = sc["image"]["width"], sc["image"]["height"]
    eye = np.array([0.0, 0.0, 3.0])
    t = math.tan(math.radians(sc["camera"]["fovy"]) / 2)
    x_ndc = 2 * (np.arange(w) + 0.5) / w - 1
    y_ndc = 1 - 2 * (np.arange(h) + 0.5) / h  # row 0 is the top
    xx, yy = np.meshgrid(x_ndc * t * w / h, y_ndc * t)
    d = np.stack([xx, yy, -np.ones_like(xx)], axis=-1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    b = d @ eye
    disc = b * b - (eye @ eye - 1.0)
    hit = disc > 0
    dist = -b - np.sqrt(np.where(hit, disc, 0.0))
    p = eye + dist[..., None] * d
    n = p / np.linalg.norm(p, axis=-1, keepdims=True)
    m = sc.get("material", {})
    ka, kd, ks = (np.array(m.get(k, dflt)) for k, dflt in
                  (("ka", [0.1] * 3), ("kd", [0.8] * 3), ("ks", [0.5] * 3)))
    shininess = m.get("shininess", 32)
    v = eye - p
    v /= np.linalg.norm(v, axis=-1, keepdims=True)
    c = np.zeros_like(p)
    for light in sc["lights"]:
        pos = np.array(light["position"], dtype=float)
        if pos[3] == 0:
            l = np.broadcast_to(pos[:3] / np.linalg.norm(pos[:3]), p.shape)
        else:
            l = pos[:3] / pos[3] - p
            l = l / np.linalg.norm(l, axis=-1, keepdims=True)
        ndotl = np.einsum("...k,...k->...", n, l)
        diffuse = np.maximum(ndotl, 0.0)
        r = 2 * ndotl[..., None] * n - l
        base = np.maximum(np.einsum("...k,...k->...", r, v), 0.0)
        spec = np.where(base > 0, base ** shininess, 0.0)
        c += ka * np.array(light.get("ambient", [0, 0, 0]))
        c += kd * np.array(light.get("diffuse", [1, 1, 1])) * diffuse[..., None]
        c += ks * np.array(light.get("specular", [1, 1, 1])) * spec[..., None]
    return np.clip(c, 0, 1), hit, disc


def to_8bit(c: np.ndarray) -> np.ndarray:
    return np.floor(255 * np.clip(c, 0, 1) + 0.5).astype(np.uint8)


def compare_with_ray_caster(sc: dict, mesh: subdivkit.Mesh, tolerance: int) -> None:
    image = subdivkit.render(mesh, scene=sc)
    assert image.shape == (SIZE, SIZE, 3) and image.dtype == np.uint8
    colour, hit, disc = ray_cast_unit_sphere(sc)
    background = to_8bit(np.array(sc["image"]["background"]))
    interior = disc > 0.02  # well inside the silhouette, where coverage cannot differ
    outside = disc < -0.02
    assert interior.sum() > 0.4 * SIZE * SIZE
    np.testing.assert_array_equal(image[outside], np.broadcast_to(background, image[outside].shape))
    diff = np.abs(image[interior].astype(int) - to_8bit(colour)[interior].astype(int))
    assert diff.max() <= tolerance, f"max difference {diff.max()} at {np.argwhere(diff == diff.max())[:3]}"


DIFFUSE = dict(material={"ka": [1, 1, 1], "kd": [0.6, 0.5, 0.4], "ks": [0, 0, 0]},
               lights=[{"position": [0.3, 0.5, 1.0, 0.0], "ambient": [0.1, 0.1, 0.1],
                        "diffuse": [1, 1, 1], "specular": [0, 0, 0]}])
PHONG = dict(material={"ka": [0.1, 0.1, 0.1], "kd": [0.7, 0.3, 0.2], "ks": [0.5, 0.5, 0.5],
                       "shininess": 16},
             lights=[{"position": [2.0, 2.0, 3.0, 1.0], "ambient": [0.2, 0.2, 0.2]}])


@pytest.mark.parametrize("lighting,tolerance", [(DIFFUSE, 1), (PHONG, 2)], ids=["diffuse", "phong"])
def test_phong_shaded_sphere_equals_the_ray_cast_sphere(lighting, tolerance):
    compare_with_ray_caster(scene(shading="phong", **lighting),
                            subdivkit.sphere(level=6, base="icosahedron"), tolerance)


def test_gouraud_with_analytic_normals_is_close_to_the_ray_cast_sphere():
    compare_with_ray_caster(scene(shading="gouraud", **DIFFUSE),
                            subdivkit.sphere(level=6, base="icosahedron"), 1)


def test_ambient_only_fills_the_disc_with_one_colour():
    sc = scene(material={"ka": [0.2, 0.4, 0.6], "kd": [0, 0, 0], "ks": [0, 0, 0]},
               lights=[{"position": [0, 0, 1, 0], "ambient": [1, 1, 1], "diffuse": [0, 0, 0],
                        "specular": [0, 0, 0]}])
    sc["image"]["background"] = [0, 0, 0]
    image = subdivkit.render(subdivkit.sphere(level=5), scene=sc)
    covered = image.any(axis=-1)
    np.testing.assert_array_equal(np.unique(image[covered], axis=0), [[51, 102, 153]])
    # The silhouette of the unit sphere from distance 3 is a disc of angular radius asin(1/3):
    # radius tan(asin(1/3)) / tan(22.5 deg) in NDC, i.e. 0.8536 half-widths.
    radius = SIZE / 2 * math.tan(math.asin(1 / 3)) / math.tan(math.radians(22.5))
    assert covered.sum() == pytest.approx(math.pi * radius ** 2, rel=0.03)


def test_a_file_renders_as_the_mesh_it_holds_with_its_material(tmp_path):
    mesh = subdivkit.sphere(level=4)
    path = tmp_path / "s.glb"
    subdivkit.write_gltf(path, mesh, material=subdivkit.Material(kd=(0.9, 0.2, 0.1), shininess=8))
    sc = scene(lights=[{"position": [1, 1, 1, 0]}])
    own = dict(sc, material={"ka": [0.1] * 3, "kd": [0.9, 0.2, 0.1], "ks": [0.5] * 3, "shininess": 8})
    from_file = subdivkit.render(path, scene=sc)
    np.testing.assert_array_equal(from_file, subdivkit.render(mesh, scene=own))
    assert not np.array_equal(from_file, subdivkit.render(mesh, scene=sc))
    # a scene's material overrides the file's
    default = {"ka": [0.1] * 3, "kd": [0.8] * 3, "ks": [0.5] * 3, "shininess": 32, "ke": [0] * 3}
    np.testing.assert_array_equal(subdivkit.render(path, scene=dict(sc, material=default)),
                                  subdivkit.render(mesh, scene=sc))


def test_equals_the_cli_render(run_cli, tmp_path):
    mesh_path, scene_path, png = tmp_path / "s.glb", tmp_path / "scene.json", tmp_path / "cli.png"
    subdivkit.write_gltf(mesh_path, subdivkit.sphere(level=4, base="octahedron", normals="max"))
    sc = scene(shading="blinn-phong", ssaa=2, wireframe=True, **PHONG)
    scene_path.write_text(json.dumps(sc))
    run_cli("render", str(mesh_path), "--scene", str(scene_path), "-o", str(png))
    cli = subdivkit.read_png(png)
    np.testing.assert_array_equal(subdivkit.render(mesh_path, scene=scene_path), cli)
    assert len(np.unique(cli.reshape(-1, 3), axis=0)) > 50  # a shaded sphere, not a blank image


def test_a_scene_file_equals_the_same_dict(tmp_path):
    sc = scene(shading="flat", **PHONG)
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(sc))
    mesh = subdivkit.sphere(level=3)
    np.testing.assert_array_equal(subdivkit.render(mesh, scene=str(path)),
                                  subdivkit.render(mesh, scene=sc))


def test_flat_shading_is_one_colour_per_triangle():
    # Without normals a mesh is shaded flat; one triangle facing the camera is one colour.
    v = np.array([[-1, -1, 0], [1, -1, 0], [0, 1, 0]], dtype=float)
    mesh = subdivkit.Mesh.from_arrays(v, [[0, 1, 2]])
    sc = scene(lights=[{"position": [0, 0, 1, 0], "specular": [0, 0, 0]}])
    image = subdivkit.render(mesh, scene=sc)
    covered = ~(image == to_8bit(np.array([0.2, 0.4, 0.6]))).all(axis=-1)
    # ka*0 + kd*1*(N.L = 1) = 0.8 -> 204
    np.testing.assert_array_equal(np.unique(image[covered], axis=0), [[204, 204, 204]])


def test_image_does_not_depend_on_the_thread_count():
    mesh = subdivkit.sphere(level=5)
    sc = scene(**PHONG)
    np.testing.assert_array_equal(subdivkit.render(mesh, sc, threads=1),
                                  subdivkit.render(mesh, sc, threads=2))


def test_png_round_trip(tmp_path):
    image = np.random.default_rng(0).integers(0, 256, size=(7, 5, 3), dtype=np.uint8)
    subdivkit.write_png(tmp_path / "x.png", image)
    np.testing.assert_array_equal(subdivkit.read_png(tmp_path / "x.png"), image)
    with open(tmp_path / "x.png", "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_render_releases_the_gil():
    mesh = subdivkit.sphere(level=6)
    assert releases_the_gil(lambda: subdivkit.render(mesh, scene={"ssaa": 2}, threads=1))


# --- errors ---------------------------------------------------------------------------------

def test_scene_errors(tmp_path):
    mesh = subdivkit.sphere(level=1)
    with pytest.raises(ValueError, match="bogus"):
        subdivkit.render(mesh, scene={"bogus": 1})
    with pytest.raises(ValueError, match="lights"):
        subdivkit.render(mesh, scene={"lights": [{"diffuse": [1, 1, 1]}]})
    with pytest.raises(OSError, match="nowhere.json"):
        subdivkit.render(mesh, scene=tmp_path / "nowhere.json")
    with pytest.raises(TypeError, match="scene must be None, a dict or a path"):
        subdivkit.render(mesh, scene=42)
    with pytest.raises(ValueError, match="threads"):
        subdivkit.render(mesh, threads=-1)


def test_mesh_errors(tmp_path):
    with pytest.raises(OSError, match="missing.glb"):
        subdivkit.render(tmp_path / "missing.glb")
    with pytest.raises(TypeError, match="Mesh or a path"):
        subdivkit.render(np.zeros((3, 3)))


def test_png_errors(tmp_path):
    with pytest.raises(TypeError, match="uint8"):
        subdivkit.write_png(tmp_path / "f.png", np.zeros((4, 4, 3)))
    with pytest.raises(ValueError, match="shape"):
        subdivkit.write_png(tmp_path / "f.png", np.zeros((4, 4), dtype=np.uint8))
    with pytest.raises(OSError, match="no_dir"):
        subdivkit.write_png(tmp_path / "no_dir" / "f.png", np.zeros((4, 4, 3), dtype=np.uint8))
    with pytest.raises(OSError, match="nothing.png"):
        subdivkit.read_png(tmp_path / "nothing.png")


# --- Part 2 scenes: objects and method raytrace -------------------------------------------------

def part2_scene(method: str, **overrides) -> dict:
    s = scene(method=method, lights=[{"position": [2, 4, 3, 1], "ambient": [0.3, 0.3, 0.3]}],
              camera={"eye": [0, 1.5, 4], "target": [0, -0.3, 0], "fovy": 45},
              objects=[{"sphere": {"level": 3, "radius": 0.7}, "material": {"kd": [0.8, 0.3, 0.2]}},
                       {"quad": [[-3, -0.7, 3], [3, -0.7, 3], [3, -0.7, -3], [-3, -0.7, -3]],
                        "material": {"kd": [0.6, 0.6, 0.6], "ks": [0, 0, 0]}}])
    s.update(overrides)
    return s


def test_a_part2_scene_renders_without_a_mesh_and_equals_the_cli(run_cli, tmp_path):
    sc = part2_scene("raytrace")
    path, png = tmp_path / "scene.json", tmp_path / "cli.png"
    path.write_text(json.dumps(sc))
    run_cli("render", "--scene", str(path), "-o", str(png))
    traced = subdivkit.render(scene=sc)
    np.testing.assert_array_equal(traced, subdivkit.read_png(png))
    # The floor under the sphere is in its shadow: only there does the raster image differ much.
    drawn = subdivkit.render(scene=part2_scene("raster"))
    diff = np.abs(traced.astype(int) - drawn.astype(int)).max(axis=-1)
    assert (diff > 40).sum() > 100
    assert (diff <= 1).mean() > 0.8  # elsewhere the two methods agree


def test_a_part2_scene_error_names_the_key_path():
    with pytest.raises(ValueError, match=r"^objects\[0\]\.material\.kr"):
        subdivkit.render(scene=part2_scene("raytrace", objects=[{"sphere": {}, "material": {"kr": [2, 0, 0]}}]))
    with pytest.raises(ValueError, match="nothing to render"):
        subdivkit.render(scene=scene())
    with pytest.raises(ValueError, match=r"^radiosity\.tolerance"):
        subdivkit.render(scene=part2_scene("radiosity", radiosity={"tolerance": 0}))


FURNACE = {"lights": [], "material": {"ke": [0.2, 0.2, 0.2], "kd": [0.5, 0.5, 0.5]},
           "objects": [{"box": {"min": [-1, -1, -1], "max": [1, 1, 1]}, "inward": True, "subdivisions": 2}]}


def test_radiosity_returns_b_per_patch_and_solves_the_furnace():
    b, info = subdivkit.radiosity(FURNACE)
    assert b.shape == (6 * 2 * 2 * 2, 3) and b.dtype == np.float64
    assert info["area"].shape == (48,) and info["object"].tolist() == [0] * 48
    # B = e / (1 - rho) everywhere, to Jacobi's bound residual * max B / (1 - rho).
    assert np.abs(b - 0.4).max() <= 1e-4 * 0.4 / 0.5
    assert info["residual"] <= 1e-4 and info["residuals"][-1] == info["residual"]
    assert info["energy_error"] < 1e-3
    # Negative control: a reflectance of 0.6 gives another furnace value.
    b6, _ = subdivkit.radiosity({**FURNACE, "material": {"ke": [0.2] * 3, "kd": [0.6] * 3}})
    assert np.abs(b6 - 0.4).max() > 0.05


def test_radiosity_render_is_the_cli_image(run_cli, tmp_path):
    sc = {**FURNACE, "method": "radiosity", "image": {"width": 32, "height": 32},
          "camera": {"eye": [0, 0, 0.9], "target": [0, 0, 0]}}
    path, png = tmp_path / "room.json", tmp_path / "room.png"
    path.write_text(json.dumps(sc))
    assert run_cli("render", "--scene", str(path), "-o", str(png)).returncode == 0
    image = subdivkit.render(scene=sc)
    np.testing.assert_array_equal(image, subdivkit.read_png(png))
    assert (image == round(255 * 0.4)).all()  # the furnace is uniform from any camera
    with pytest.raises(ValueError, match=r"memory budget of 1 MiB"):
        subdivkit.radiosity({**FURNACE, "objects": [{"box": {}, "subdivisions": 40}]}, memory_budget_mib=1)


def test_export_gltf_renders_back_to_the_same_image(tmp_path):
    """export_gltf writes the scene render() draws; render(path) of it gives the same image."""
    sc = scene(method="raytrace", lights=[{"position": [2, 3, 4, 1], "attenuation": [1, 0.1, 0]}],
               objects=[{"sphere": {"level": 2, "center": [-0.6, 0, 0], "radius": 0.5},
                         "material": {"kd": [0.8, 0.2, 0.1], "kr": [0.2, 0.2, 0.2]}},
                        {"box": {"min": [0.2, -0.5, -0.5], "max": [1.0, 0.5, 0.5]},
                         "model_matrix": [1, 0, 0, 0, 0.3, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}])
    path = tmp_path / "scene.glb"
    notes = subdivkit.export_gltf(path, scene=sc)
    assert any(n.startswith("lights[0]: attenuation") for n in notes)
    assert any(n.startswith("objects[1]: its model matrix") for n in notes)  # the shear is baked
    direct = subdivkit.render(scene=sc)
    back = subdivkit.render(path)
    assert back.shape == direct.shape
    assert np.abs(back.astype(int) - direct.astype(int)).max() <= 1
    # The control: the same file under another camera is another image.
    moved = subdivkit.render(path, scene={"camera": {"eye": [0.3, 0, 3]}})
    assert np.abs(moved.astype(int) - direct.astype(int)).max() > 50
    with pytest.raises(ValueError, match="objects"):
        subdivkit.export_gltf(tmp_path / "bad.glb", scene={"objects": [{"sphere": {}, "shiny": 1}]})
    assert not (tmp_path / "bad.glb").exists()
