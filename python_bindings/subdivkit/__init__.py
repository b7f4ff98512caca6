"""subdivkit: sphere meshes by recursive subdivision, vertex normals and glTF, from Python.

A thin layer over the C++ library (the extension module ``subdivkit._core``). Arrays cross the
boundary as ``(n, 3) float64`` vertex positions and normals and ``(m, 3) int32`` faces. Every
argument is checked once, in C++; errors arrive as Python exceptions:

- bad input (an unknown name, a wrong shape, an index out of range, a non-finite value)
  raises :class:`ValueError`; topology the operation cannot handle (a non-manifold edge, a
  non-triangle face) raises :class:`TopologyError`, a subclass of :class:`ValueError`;
- an array of the wrong kind (strings, booleans, float face indices) raises :class:`TypeError`;
- reading or writing a file raises :class:`OSError` naming the file.

Long calls release the GIL, so they can run in threads.

>>> import subdivkit
>>> subdivkit.sphere(level=3).faces.shape
(256, 3)
"""

from __future__ import annotations

import os
from typing import Callable, Literal, Optional, Union

import numpy as np
import numpy.typing as npt

from . import _core
from ._core import Mesh, Sphere, TopologyError

__version__: str = _core.__version__

Scheme = Literal["midpoint", "centroid", "incenter"]
"""The lecture's three ways to subdivide a triangle: midpoint 1→4, centroid 1→3, incenter 1→3."""
Base = Literal["tetrahedron", "octahedron", "icosahedron"]
"""Base solids, their vertices exactly on the unit sphere."""
Weighting = Literal["uniform", "area", "angle", "max"]
"""Face weights for averaged vertex normals (``max`` is Max 1999, exact on a sphere)."""
Projector = Union[None, Literal["none", "sphere"], Sphere,
                  Callable[[np.ndarray], npt.ArrayLike]]
"""Where new vertices go: nowhere (``None``/``"none"``), onto the unit sphere (``"sphere"``),
onto a :class:`Sphere`, or wherever a callable ``f(p) -> (x, y, z)`` puts them."""

__all__ = [
    "Mesh", "Sphere", "TopologyError", "Scheme", "Base", "Weighting", "Projector",
    "sphere", "base_solid", "subdivide", "refined_counts", "face_normals", "vertex_normals",
    "analytic_normals",
]


def sphere(scheme: Scheme = "midpoint", level: int = 5, base: Base = "tetrahedron",
           radius: float = 1.0,
           normals: Union[Weighting, Literal["analytic", "flat", "none"]] = "analytic") -> Mesh:
    """A sphere mesh: ``base`` scaled to ``radius``, refined ``level`` times by ``scheme`` with
    every new vertex projected onto the sphere, with vertex normals.

    The same pipeline as ``subdivkit sphere`` (the CLI), with the same defaults, so the arrays
    equal the CLI's glTF output up to its float32 rounding.

    ``normals``: ``"analytic"`` (the true sphere normal at each vertex), a face weighting
    (``"max"``, ``"angle"``, ``"area"``, ``"uniform"``), ``"flat"`` (three unshared vertices per
    face, each with its face's normal, as the CLI writes for flat shading) or ``"none"``.

    Raises :class:`ValueError` for an unknown name, a negative level, a non-positive radius or
    a level whose mesh would not fit OpenMesh's int handles.
    """
    return _core.sphere(scheme=scheme, level=level, base=base, radius=radius, normals=normals)


def base_solid(name: Base) -> Mesh:
    """The base solid ``name`` (vertices on the unit sphere, counter-clockwise faces)."""
    return _core.base_solid(name)


def subdivide(mesh: Mesh, scheme: Scheme, levels: int, projector: Projector = None) -> Mesh:
    """``mesh`` refined ``levels`` times by ``scheme``, as a new mesh (``mesh`` is unchanged).

    Original vertices keep their indices and positions; each new vertex is placed by the
    scheme's rule (edge midpoint, centroid or incenter) and then moved by ``projector``:

    - ``None`` or ``"none"``: left where the rule put it (flat subdivision);
    - ``"sphere"`` or a :class:`Sphere`: moved radially onto the (unit) sphere;
    - a callable: called as ``projector(p)`` with ``p`` a ``(3,) float64`` array, returning
      three numbers. It is called once per new vertex, in a deterministic order, with the GIL
      held; an exception it raises propagates unchanged.

    The result carries no normals. Raises :class:`ValueError` for a negative level count, an
    unknown scheme, a projector result that is not three finite numbers, or a result too large
    for OpenMesh's int handles, and :class:`TopologyError` for a non-manifold input.
    """
    return _core.subdivide(mesh, scheme, levels, projector)


def refined_counts(scheme: Scheme, vertices: int, edges: int, faces: int,
                   levels: int) -> tuple[int, int, int]:
    """Closed-form ``(vertices, edges, faces)`` after ``levels`` applications of ``scheme`` to a
    triangle mesh with the given counts (saturating at 2**64 - 1)."""
    return _core.refined_counts(scheme, vertices, edges, faces, levels)


def face_normals(mesh: Mesh) -> np.ndarray:
    """Unit normal of each face, ``(m, 3) float64``; ``(0, 0, 0)`` for a face of zero area."""
    return _core.face_normals(mesh)


def vertex_normals(mesh: Mesh, method: Weighting = "angle") -> np.ndarray:
    """Vertex normals by averaging the adjacent faces' normals with ``method``'s weights,
    normalised, ``(n, 3) float64``; ``(0, 0, 0)`` at a vertex with no face of non-zero area.

    Use ``mesh.with_normals(vertex_normals(mesh))`` to attach them to a mesh.
    """
    return _core.vertex_normals(mesh, method)


def analytic_normals(mesh: Mesh, sphere: Sphere = Sphere()) -> np.ndarray:
    """The true normal of ``sphere`` at (the radial projection of) each vertex, ``(n, 3)``.

    Raises :class:`ValueError` for a vertex at the sphere's centre."""
    return _core.analytic_normals(mesh, sphere)


# --- glTF (present when the library's io module was built) ---------------------------------

if hasattr(_core, "write_gltf"):
    from ._core import Material

    PathLike = Union[str, "os.PathLike[str]"]

    def write_gltf(path: PathLike, mesh: Mesh, material: Optional[Material] = Material(),
                   embed_buffers: bool = False) -> None:
        """Writes ``mesh`` as glTF 2.0: binary ``.glb`` or JSON ``.gltf`` (with a sidecar
        ``<stem>.bin`` unless ``embed_buffers``), chosen by the extension.

        Positions (and the mesh's normals, if it has any) are stored as float32; indices as
        uint16 when they fit, else uint32. ``material`` is written as a glTF material with the
        Phong values kept in ``extras`` (``None``: no material). The file is written under a
        temporary name and renamed into place.

        Raises :class:`ValueError` for an empty mesh, an unknown extension, normals that are not
        unit length or a material value out of range, and :class:`OSError` naming the path when
        writing fails.
        """
        _core.write_gltf(path, mesh, material, embed_buffers)

    def read_gltf(path: PathLike) -> Mesh:
        """The triangles of a glTF/GLB file (default scene, node transforms applied) as one
        mesh, welded as the file indexes them, positions and normals widened to float64.

        Raises :class:`OSError` naming the file for a missing, unreadable or malformed file,
        and :class:`TopologyError` when its triangles are not a manifold mesh.
        """
        return _core.read_gltf(path)

    def read_gltf_material(path: PathLike) -> Optional[Material]:
        """The Phong material subdivkit stored in the file's ``extras``, or ``None``."""
        return _core.read_gltf_material(path)

    def gltf_info(path: PathLike) -> dict:
        """What a glTF file holds (what ``subdivkit info`` prints), as a dict."""
        return _core.gltf_info(path)

    __all__ += ["Material", "write_gltf", "read_gltf", "read_gltf_material", "gltf_info"]


# --- rendering (present when the library's raster module was built) ------------------------

if hasattr(_core, "render"):
    SceneLike = Union[None, dict, str, "os.PathLike[str]"]

    def render(mesh_or_path: Union[Mesh, str, "os.PathLike[str]"], scene: SceneLike = None,
               threads: int = 0) -> np.ndarray:
        """Renders a mesh (or a glTF/GLB file) with the bundled software rasterizer, as an
        ``(H, W, 3) uint8`` array, row 0 at the top.

        ``scene`` is what a scene JSON file holds (see SCENE_FORMAT.md): ``None`` for the
        defaults, a dict of the same keys, or the path of a scene file. When rendering a glTF
        file that stores subdivkit's Phong material, that material is the default, and the
        scene's ``material`` overrides it. A mesh without normals is shaded with flat face
        normals. ``threads=0`` uses every core; the image does not depend on the thread count.

        Raises :class:`ValueError` for an invalid scene (naming the key) and :class:`OSError`
        for a file that cannot be read.
        """
        return _core.render(mesh_or_path, scene, threads)

    def write_png(path: PathLike, image: npt.ArrayLike) -> None:
        """Writes an ``(H, W, 3) uint8`` image as an 8-bit RGB PNG (via a temporary file)."""
        _core.write_png(path, image)

    def read_png(path: PathLike) -> np.ndarray:
        """A PNG file as an ``(H, W, 3) uint8`` array (grey and alpha converted to RGB)."""
        return _core.read_png(path)

    __all__ += ["render", "write_png", "read_png"]
