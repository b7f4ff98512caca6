"""Independent reference values for the tests: closed forms from the lecture and from counting."""

from __future__ import annotations

import math

import numpy as np

# The lecture's tetrahedron: (0, 0, -1), (0, 2*sqrt(2)/3, 1/3), (-sqrt(6)/3, -sqrt(2)/3, 1/3),
# (sqrt(6)/3, -sqrt(2)/3, 1/3).
LECTURE_TETRAHEDRON = np.array([
    [0.0, 0.0, -1.0],
    [0.0, 2.0 * math.sqrt(2.0) / 3.0, 1.0 / 3.0],
    [-math.sqrt(6.0) / 3.0, -math.sqrt(2.0) / 3.0, 1.0 / 3.0],
    [math.sqrt(6.0) / 3.0, -math.sqrt(2.0) / 3.0, 1.0 / 3.0],
])

BASE_FACES = {"tetrahedron": 4, "octahedron": 8, "icosahedron": 20}


def sphere_counts(scheme: str, base: str, level: int) -> tuple[int, int, int]:
    """(V, E, F) of a closed genus-0 triangle mesh after `level` splits: F multiplies by 4
    (midpoint) or 3 (centroid, incenter); every face has 3 edges, each shared by 2 faces, so
    E = 3F/2; Euler's formula V - E + F = 2 gives V."""
    faces = BASE_FACES[base] * (4 if scheme == "midpoint" else 3) ** level
    edges = 3 * faces // 2
    return 2 + edges - faces, edges, faces
