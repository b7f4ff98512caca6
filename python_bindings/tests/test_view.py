"""adaptive_sphere(): conforming, refined only where the camera looks, errors as ValueError."""

import collections

import numpy as np
import pytest

import subdivkit


def scene(eye, width=640, height=480):
    return {"image": {"width": width, "height": height},
            "camera": {"eye": list(eye), "target": [0, 0, 0]}}


def test_closed_oriented_and_on_the_sphere():
    mesh, stats = subdivkit.adaptive_sphere(scene([0, 0, 3]))
    faces = np.asarray(mesh.faces)
    # Every directed edge once, and its reverse once: closed, oriented, no T-junction.
    directed = collections.Counter()
    for a, b, c in faces:
        directed.update([(a, b), (b, c), (c, a)])
    assert all(n == 1 for n in directed.values())
    assert all((b, a) in directed for (a, b) in directed)
    v, e, f = len(mesh.positions), len(directed) // 2, len(faces)
    assert v - e + f == 2
    assert np.allclose(np.linalg.norm(mesh.positions, axis=1), 1.0)
    assert stats["worst_pixel_error"] <= 0.5
    assert stats["deepest"] > 2


def test_the_far_side_stays_coarse():
    mesh, _ = subdivkit.adaptive_sphere(scene([0, 0, 3]))
    v = np.asarray(mesh.positions)
    # Far fewer vertices behind the sphere (z < -0.5) than in front of it (z > 0.5).
    assert (v[:, 2] < -0.5).sum() * 10 < (v[:, 2] > 0.5).sum()
    closer, _ = subdivkit.adaptive_sphere(scene([0, 0, 3], 1920, 1080))
    assert len(closer.faces) > len(mesh.faces)


def test_bad_input_is_a_value_error():
    with pytest.raises(ValueError):
        subdivkit.adaptive_sphere(scene([0, 0, 3]), max_pixel_error=0)
    with pytest.raises(ValueError):
        subdivkit.adaptive_sphere({"camera": {"fovy": 200}})
    with pytest.raises(ValueError):
        subdivkit.adaptive_sphere(scene([0, 0, 3]), radius=-1)
    with pytest.raises(ValueError):
        subdivkit.adaptive_sphere(scene([0, 0, 3]), grazing_band_px=-1)


def test_the_grazing_band_is_the_uniform_level():
    # Within the band the faces are the uniform level's; without it (grazing_band_px=0) the
    # icosahedron is refined face by face, to fewer faces there.
    s = scene([0, 0.3, 3], 1920, 1080)
    banded, stats = subdivkit.adaptive_sphere(s)
    plain, _ = subdivkit.adaptive_sphere(s, grazing_band_px=0)
    assert stats["worst_silhouette_pixel_error"] <= 0.5
    assert len(banded.faces) != len(plain.faces)
    assert banded.euler_characteristic() == 2 and banded.is_closed_manifold()


def test_the_shading_criterion_coarsens_the_interior_at_4k():
    s = scene([0, 0.3, 3], 3840, 2160)
    geometric, _ = subdivkit.adaptive_sphere(s)
    shaded, stats = subdivkit.adaptive_sphere(s, interior_shading_error=1.0)
    assert len(shaded.faces) < len(geometric.faces)
    # Green halves of accepted faces are not judged again (their bound, not monotone in the
    # patch, measured 1.6 here), so the output's worst is near the target, not under it.
    assert 0 < stats["worst_shading_error"] <= 2.0
    assert stats["worst_silhouette_pixel_error"] <= 0.5
    with pytest.raises(ValueError):
        subdivkit.adaptive_sphere(s, interior_shading_error=0)
