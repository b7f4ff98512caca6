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
from ._core import Mesh, Sphere, SphereBuffers, TopologyError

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
    "Mesh", "Sphere", "SphereBuffers", "TopologyError", "Scheme", "Base", "Weighting",
    "Normals", "Projector", "sphere", "sphere_buffers", "base_solid", "subdivide", "refined_counts", "face_normals", "vertex_normals",
    "analytic_normals",
]


Normals = Union[Weighting, Literal["analytic", "flat", "none"]]
"""Vertex normals of a sphere: ``"analytic"`` (the true sphere normal at each vertex), a face
weighting, ``"flat"`` (three unshared vertices per face, each with its face's normal, as the CLI
writes for flat shading) or ``"none"``."""


def sphere(scheme: Optional[Scheme] = None, level: Optional[int] = None,
           base: Optional[Base] = None, radius: float = 1.0, normals: Normals = "analytic", *,
           max_error: Optional[float] = None, max_normal_angle: Optional[float] = None,
           pixels: Optional[float] = None) -> Mesh:
    """A sphere mesh: ``base`` scaled to ``radius``, refined ``level`` times by ``scheme`` with
    every new vertex projected onto the sphere, with vertex normals.

    The request of ``subdivkit sphere`` (the CLI), run by the same library pipeline with the
    same defaults (midpoint, level 5, tetrahedron), on its generic path (a mesh needs the
    connectivity), so the arrays equal the CLI's glTF output up to its float32 rounding. An
    error target (``max_error`` in model units, ``max_normal_angle`` in degrees, ``pixels``
    across on screen) chooses base, scheme and level as the CLI's options of the same names
    do, among ``base`` and ``scheme`` when given; it cannot be combined with ``level``.

    Raises :class:`ValueError` for an unknown name, a negative level, a non-positive radius, a
    bad or unreachable target, a level whose mesh would not fit OpenMesh's int handles, or one
    needing more memory than is available.
    """
    return _core.sphere(scheme=scheme, level=level, base=base, radius=radius, normals=normals,
                        max_error=max_error, max_normal_angle=max_normal_angle, pixels=pixels)


def sphere_buffers(scheme: Optional[Scheme] = None, level: Optional[int] = None,
                   base: Optional[Base] = None, radius: float = 1.0,
                   normals: Normals = "analytic", *, max_error: Optional[float] = None,
                   max_normal_angle: Optional[float] = None, pixels: Optional[float] = None,
                   threads: int = 1, force_generic: bool = False) -> SphereBuffers:
    """The sphere ``subdivkit sphere`` writes, as its float32 positions and normals and uint32
    indices (read-only ``(n, 3)`` arrays), built exactly as the CLI builds it: midpoint spheres
    with analytic or no normals take the direct path (no connectivity, ``threads`` 1 or 2,
    same output), everything else (or ``force_generic``) the OpenMesh operators. The result
    says which (``.path``: ``"direct"`` or ``"generic"``), what was chosen (``.scheme``,
    ``.base``, ``.level``) and the time per stage in ms (``.timings``); ``write_gltf`` writes
    the same bytes as the CLI for the same request. Arguments and errors as :func:`sphere`.
    """
    return _core.sphere_buffers(scheme=scheme, level=level, base=base, radius=radius,
                                normals=normals, max_error=max_error,
                                max_normal_angle=max_normal_angle, pixels=pixels,
                                threads=threads, force_generic=force_generic)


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

    def write_gltf(path: PathLike, mesh: Union[Mesh, SphereBuffers],
                   material: Optional[Material] = Material(), embed_buffers: bool = False) -> None:
        """Writes ``mesh`` (a :class:`Mesh`, or :func:`sphere_buffers`' result as it is, the
        CLI's bytes) as glTF 2.0: binary ``.glb`` or JSON ``.gltf`` (with a sidecar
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

    def read_gltf(path: PathLike, *, strict: bool = False, scene: Optional[int] = None) -> Mesh:
        """The triangles of a glTF/GLB file (its default scene, or ``scene``; node transforms
        applied) as one mesh, welded as the file indexes them, positions and normals widened to
        float64. What the file gets wrong but can be read (normals not of unit length, which are
        renormalised; POSITION without min/max; min/max that differ from the data; skipped
        points and lines) is reported as a :class:`UserWarning` each; ``strict=True`` makes
        them errors.

        Raises :class:`OSError` naming the file for a missing, unreadable or malformed file (or
        any warning, with ``strict``), :class:`ValueError` for a ``scene`` the file does not
        have, and :class:`TopologyError` when its triangles are not a manifold mesh.
        """
        return _core.read_gltf(path, strict=strict, scene=scene)

    def read_gltf_material(path: PathLike) -> Optional[Material]:
        """The Phong material subdivkit stored in the file's ``extras``, or ``None``."""
        return _core.read_gltf_material(path)

    def gltf_info(path: PathLike, *, strict: bool = False, scene: Optional[int] = None) -> dict:
        """What a glTF file holds (what ``subdivkit info --json`` prints), as a dict; its
        ``warnings`` are dicts of ``code`` and ``message``, its ``primitives`` say per drawn
        primitive what was read and what was skipped or ignored."""
        return _core.gltf_info(path, strict=strict, scene=scene)

    def subdivide_model(input: PathLike, output: PathLike, *, scheme: str = "midpoint", levels: int = 1,
                        project: str = "none", normals: str = "angle", strict: bool = False,
                        scene: Optional[int] = None) -> dict:
        """What ``subdivkit subdivide INPUT -o OUTPUT --scheme ... --levels ... --project ...
        --normals ...`` does, with the same checks and the same bytes written: the model's
        triangles welded by position, refined by ``scheme`` (midpoint, centroid, incenter or
        sqrt3) ``levels`` times with UVs and colours carried per corner (seams kept),
        optionally projected (``"sphere"`` or ``"sphere:cx,cy,cz,r"``), given ``normals``
        (uniform, area, angle, max, ``keep`` the file's per corner, or none) and written to
        ``output``. Returns the counts (``triangles``, ``vertices``, ``closed``, ...), what was
        carried per corner and the times in ms.

        Raises :class:`ValueError` for a bad request (nothing is written) and :class:`OSError`
        for an unreadable input or a failed write."""
        return _core.subdivide_model(input, output, scheme=scheme, levels=levels, project=project,
                                     normals=normals, strict=strict, scene=scene)

    __all__ += ["Material", "write_gltf", "read_gltf", "read_gltf_material", "gltf_info", "subdivide_model"]


# --- rendering (present when the library's raster module was built) ------------------------

if hasattr(_core, "render"):
    SceneLike = Union[None, dict, str, "os.PathLike[str]"]

    def render(mesh_or_path: Union[None, Mesh, str, "os.PathLike[str]"] = None, scene: SceneLike = None,
               threads: int = 0) -> np.ndarray:
        """Renders a mesh (or a glTF/GLB file) and/or a scene's ``objects``, as an
        ``(H, W, 3) uint8`` array, row 0 at the top: with the bundled software rasterizer, or
        ray traced when the scene's ``method`` is ``"raytrace"`` (SCENE_FORMAT.md, Part 2).
        With ``objects`` in the scene the mesh, when given, is one more object; a dict scene's
        ``mesh`` paths are relative to the working directory, a scene file's to its folder.

        ``scene`` is what a scene JSON file holds (see SCENE_FORMAT.md): ``None`` for the
        defaults, a dict of the same keys, or the path of a scene file. As with
        ``subdivkit render``, a glTF file's own lights, camera and material (KHR_lights_punctual,
        its first perspective camera, subdivkit's Phong extras or the PBR values) replace the
        defaults, and ``scene`` overrides any of them. A mesh without normals is shaded with
        flat face normals. ``threads=0`` uses every core; the image does not depend on the thread count.

        Raises :class:`ValueError` for an invalid scene (naming the key) and :class:`OSError`
        for a file that cannot be read.
        """
        return _core.render(mesh_or_path, scene, threads)

    def export_gltf(path: PathLike, mesh_or_path: Union[None, Mesh, str, "os.PathLike[str]"] = None,
                    scene: SceneLike = None, embed_buffers: bool = False) -> list[str]:
        """Writes the scene :func:`render` would draw (the same arguments) as one glTF/GLB file,
        as ``subdivkit scene`` does: a node per object with its mesh, material and model matrix,
        the camera, KHR_lights_punctual lights, and the exact Phong values and render settings
        in extras. ``render(path)`` gives the same image back. Returns one line per thing the
        glTF fields only approximate (e.g. a light's attenuation). Raises :class:`ValueError`
        for an invalid scene and :class:`OSError` when the file cannot be written (nothing is
        then left behind).
        """
        return _core.export_gltf(path, mesh_or_path, scene, embed_buffers)

    def write_png(path: PathLike, image: npt.ArrayLike) -> None:
        """Writes an ``(H, W, 3) uint8`` image as an 8-bit RGB PNG (via a temporary file)."""
        _core.write_png(path, image)

    def read_png(path: PathLike) -> np.ndarray:
        """A PNG file as an ``(H, W, 3) uint8`` array (grey and alpha converted to RGB)."""
        return _core.read_png(path)

    def radiosity(scene: SceneLike, threads: int = 0,
                  memory_budget_mib: float = 1024.0) -> tuple[np.ndarray, dict]:
        """Solves a scene's ``objects`` for radiosity (SCENE_FORMAT.md Part 2, whatever the
        scene's ``method``): ``(B, info)`` with ``B`` the radiosity of every patch (one patch a
        triangle, objects in order) as an ``(N, 3) float64`` array, unclamped, and ``info`` a
        dict: ``direct`` (N, 3), ``area`` (N,), ``object`` (N,) int32, ``iterations``,
        ``residual``, ``residuals`` (one per iteration), ``rays``, ``form_factors``,
        ``raw_reciprocity_error``, ``closure_error``, ``energy_error``, ``solve_ms``.

        ``scene`` is taken as :func:`render` takes it. Raises :class:`ValueError` for an
        invalid scene, a reflectance over 1, or more patches than ``memory_budget_mib`` allows.
        """
        return _core.radiosity(scene, threads, memory_budget_mib)

    __all__ += ["render", "export_gltf", "write_png", "read_png", "radiosity"]

if hasattr(_core, "adaptive_sphere"):

    def adaptive_sphere(scene: Union[None, dict, PathLike], max_pixel_error: float = 0.5,
                        interior_pixel_error: Optional[float] = None, radius: float = 1.0,
                        max_level: int = 12,
                        interior_shading_error: Optional[float] = None,
                        grazing_band_px: float = 3.0) -> tuple[Mesh, dict]:
        """A sphere refined only where ``scene``'s camera needs it (midpoint rule, red-green
        closure; analytic normals), as ``subdivkit sphere --adaptive`` makes it.

        ``scene`` is taken as :func:`render` takes it. A face is refined while it is in the
        frustum, faces the eye or touches the silhouette, and its screen-space error
        (deviation from the sphere x sin(normal, view ray), in pixels at its depth) exceeds
        ``max_pixel_error`` (``interior_pixel_error`` off the silhouette, when given). With
        ``interior_shading_error`` (8-bit levels), faces off the silhouette are judged instead
        by how far the shading they show may be from the true sphere's (Phong / Blinn-Phong;
        README, "Adaptive, view-dependent refinement"). Returns the mesh and a dict: selected,
        forced, green, deepest, worst_pixel_error, worst_silhouette_pixel_error,
        worst_shading_error, visible_faces.

        Within ``grazing_band_px`` pixels of the outline the faces are refined to at least the
        uniform level ``sphere(pixels=...)`` would pick for the view, from its base, so the
        image there is the uniform sphere's (near the outline the shading moves with the sag
        of the triangles); ``0`` turns that off: the icosahedron refined face by face.

        Raises :class:`ValueError` for an invalid scene or target.
        """
        return _core.adaptive_sphere(scene, max_pixel_error, interior_pixel_error, radius, max_level,
                                     interior_shading_error, grazing_band_px)

    __all__ += ["adaptive_sphere"]


# --- metrics (present when the library's metrics module was built) -------------------------

if hasattr(_core, "sphere_error"):

    def sphere_error(mesh: Mesh, sphere: Sphere = Sphere(), quadrature_splits: int = 2,
                     hausdorff_samples: int = 4096) -> dict[str, float]:
        """Every geometric error of ``mesh`` against ``sphere``, in the mesh's length units:

        ``max_vertex_deviation`` (largest | |v - c| - r | over the vertices), ``max_deviation``
        (the same over every point of every triangle, exact), ``mean_deviation`` and
        ``rms_deviation`` (integrated over the surface, divided by its area), ``hausdorff``
        with its two one-sided parts (``hausdorff_sphere_to_mesh`` is a sampled lower bound),
        ``area``, ``volume`` and their relative errors against 4 pi r^2 and 4/3 pi r^3.
        """
        return _core.sphere_error(mesh, sphere, quadrature_splits, hausdorff_samples)

    def vertex_normal_error(mesh: Mesh, normals: Optional[npt.ArrayLike] = None,
                            sphere: Sphere = Sphere()) -> dict[str, float]:
        """Angle (radians) between each vertex normal (``normals``, else the mesh's own) and the
        sphere's true normal in that vertex's direction: ``max``, ``mean``, ``rms``,
        ``samples`` and ``undefined`` (zero normals skipped)."""
        return _core.vertex_normal_error(mesh, normals, sphere)

    def interpolated_normal_error(mesh: Mesh, normals: Optional[npt.ArrayLike] = None,
                                  sphere: Sphere = Sphere(), density: int = 4) -> dict[str, float]:
        """Angle (radians) between the interpolated, re-normalised vertex normal (what Phong
        shading uses) and the true normal, sampled at density^2 points inside each triangle;
        mean and RMS weighted by area."""
        return _core.interpolated_normal_error(mesh, normals, sphere, density)

    def triangle_quality(mesh: Mesh) -> dict:
        """Interior angles (degrees), aspect ratios (circumradius / twice the inradius, 1 when
        equilateral), edge ratios, the count of degenerate triangles and the vertex valence
        histogram ``{valence: count}``."""
        return _core.triangle_quality(mesh)

    __all__ += ["sphere_error", "vertex_normal_error", "interpolated_normal_error",
                "triangle_quality"]


# --- compare (present when the library's compare module was built) -------------------------

if hasattr(_core, "compare"):
    import csv as _csv
    import io as _io

    Names = Union[str, "list[str]", "tuple[str, ...]"]
    Levels = Union[int, "tuple[int, int]", str]
    _TEXT_COLUMNS = {"scheme", "family", "base", "valence"}
    _INT_COLUMNS = {"level", "vertices", "faces"}

    def schemes() -> list[dict]:
        """Every scheme ``compare`` and ``refine`` know, ours first, then the reference schemes
        of OpenSubdiv, CGAL and OpenMesh: ``name``, ``family``, ``description``,
        ``face_factor`` (faces multiply by it per step) and ``interpolating``."""
        return _core.schemes()

    def refine(scheme: str, base: Base = "tetrahedron", levels: int = 1,
               sphere: Sphere = Sphere()) -> Mesh:
        """The base solid scaled onto ``sphere`` and refined ``levels`` times by any scheme of
        :func:`schemes` (reference schemes then project every vertex onto the sphere)."""
        return _core.refine(scheme, base, levels, sphere)

    def compare_report(schemes: Names = "ours", bases: Names = "tetrahedron",
                       levels: Levels = (0, 5), normals: Names = "all", repeats: int = 1,
                       quadrature_splits: int = 2, hausdorff_samples: int = 4096,
                       normal_density: int = 4, format: Literal["csv", "json", "table"] = "csv") -> str:
        """The report ``subdivkit compare`` prints, as text (``csv``, ``json`` or ``table``).
        Arguments as for :func:`compare`."""
        return _core.compare(schemes, bases, levels, normals, repeats, quadrature_splits,
                             hausdorff_samples, normal_density, format)

    def compare(schemes: Names = "ours", bases: Names = "tetrahedron", levels: Levels = (0, 5),
                normals: Names = "all", repeats: int = 1, quadrature_splits: int = 2,
                hausdorff_samples: int = 4096, normal_density: int = 4) -> list[dict]:
        """Runs every scheme on every base at every level and measures it: one dict per row,
        keyed by the columns of ``subdivkit compare --format csv`` (the same values: the
        rows come from the same C++ code, whose CSV numbers round-trip exactly).

        ``schemes``: names from :func:`schemes`, ``"ours"``, ``"reference"`` or ``"all"``;
        ``bases``: base solid names or ``"all"``; ``levels``: ``N``, ``(min, max)`` or
        ``"A-B"``; ``normals``: ``uniform``, ``area``, ``angle``, ``max``, ``analytic``,
        ``"all"`` or ``"none"``. Lists may be Python lists or comma-separated strings. Angles
        are in degrees, times (``t_*_ms``, the median of ``repeats`` runs) in milliseconds.
        Use :func:`compare_array` for a numpy structured array.
        """
        text = compare_report(schemes, bases, levels, normals, repeats, quadrature_splits,
                              hausdorff_samples, normal_density, "csv")
        rows = []
        for raw in _csv.DictReader(_io.StringIO(text)):
            rows.append({k: (v if k in _TEXT_COLUMNS else int(v) if k in _INT_COLUMNS else float(v))
                         for k, v in raw.items()})
        return rows

    def compare_array(rows: list[dict]) -> np.ndarray:
        """``compare()`` rows as a numpy structured array (one field per column; text columns
        as unicode strings, counts as int64, measurements as float64)."""
        if not rows:
            return np.zeros(0, dtype=[("scheme", "U1")])
        columns = list(rows[0])
        width = {c: max(1, max(len(r[c]) for r in rows)) for c in columns if c in _TEXT_COLUMNS}
        dtype = [(c, f"U{width[c]}" if c in _TEXT_COLUMNS else np.int64 if c in _INT_COLUMNS
                  else np.float64) for c in columns]
        return np.array([tuple(r[c] for c in columns) for r in rows], dtype=dtype)

    def contact_sheet(meshes: "list[Mesh]", columns: int = 4, cell: int = 160) -> np.ndarray:
        """One ``cell`` x ``cell`` wireframe-over-Phong render per mesh, ``columns`` per row, as
        an ``(H, W, 3) uint8`` image."""
        return _core.contact_sheet(meshes, columns, cell)

    __all__ += ["schemes", "refine", "compare", "compare_report", "compare_array",
                "contact_sheet"]


# --- stress (present when the library's stress module was built) ---------------------------

if hasattr(_core, "stress"):
    import json as _json

    def stress(schemes: "list[Scheme]" = ["midpoint", "centroid", "incenter"],
               bases: "list[Base]" = ["tetrahedron", "octahedron", "icosahedron"],
               precisions: "list[str]" = ["float", "double"],
               radii: "list[float]" = [1e-6, 1.0, 1e6],
               centres: list = ["origin", "far"], rotations: int = 1, seed: int = 20240613,
               max_faces: int = 4_194_304, max_memory: int = 0,
               self_intersection_faces: int = 20_000, threads: int = 0,
               tolerance: float = 4.0) -> dict:
        """The numerical stress test of ``subdivkit stress``: every scheme x base x precision
        (``"float"``, ``"double"``) x placement (radius, centre, random rotation) refined level by
        level up to ``max_faces``, every invariant checked at every level (exact radial error,
        CGAL-exact degenerate and inverted faces, closed manifold, orientation, Euler
        characteristic, self-intersections up to ``self_intersection_faces``, float/double
        divergence, old vertices kept, determinism across thread counts).

        ``centres``: ``"origin"``, ``"far"`` (1e6, 1e6, 1e6) or ``(x, y, z)``; ``max_memory`` in
        bytes per configuration (0: a share of what is available); ``threads=0``: every core.
        Returns the report ``subdivkit stress --format json`` prints, parsed: ``options``,
        ``configs`` (each with ``deepest_stable`` and per-level ``levels``) and totals.
        """
        return _json.loads(stress_report(schemes, bases, precisions, radii, centres, rotations,
                                         seed, max_faces, max_memory, self_intersection_faces,
                                         threads, tolerance, "json"))

    def stress_report(schemes=["midpoint", "centroid", "incenter"],
                      bases=["tetrahedron", "octahedron", "icosahedron"],
                      precisions=["float", "double"], radii=[1e-6, 1.0, 1e6],
                      centres=["origin", "far"], rotations: int = 1, seed: int = 20240613,
                      max_faces: int = 4_194_304, max_memory: int = 0,
                      self_intersection_faces: int = 20_000, threads: int = 0,
                      tolerance: float = 4.0,
                      format: Literal["json", "csv", "table"] = "table") -> str:
        """:func:`stress` as the CLI's text report (``table`` with one line per level, ``csv``
        or ``json``)."""
        return _core.stress(list(schemes), list(bases), list(precisions), list(radii),
                            list(centres), rotations, seed, max_faces, max_memory,
                            self_intersection_faces, threads, tolerance, format)

    def check_mesh(mesh: Mesh, sphere: Sphere = Sphere(), self_intersections: bool = False) -> dict:
        """The stress test's invariant checks on any mesh, from its points and corner triples
        alone: ``closed_manifold``, ``oriented``, ``euler``, ``problem`` (the first problem
        found), exactly ``degenerate`` and ``inverted`` faces (CGAL predicates, relative to the
        sphere's centre), ``max_relative_radial_error`` (long double), ``min_angle_deg``,
        ``hash`` (FNV-1a of the bytes) and, when asked, the number of self-intersecting face
        pairs (CGAL PMP; slow on large meshes)."""
        return _core.check_mesh(mesh, sphere, self_intersections)

    __all__ += ["stress", "stress_report", "check_mesh"]
