"""A composed USD stage -> one Mitsuba scene, loaded once and updated in place per frame.

Every renderable ``UsdGeom.Mesh`` (visible, purpose default/render) becomes Mitsuba meshes in
world space: polygons fan-triangulated, ``leftHanded`` winding flipped, holes dropped, authored
normals and ``primvars:st`` (vertex, varying, faceVarying, uniform, indexed) carried, one Mitsuba
mesh per GeomSubset material binding. Deforming meshes (time-varying points or transforms, or
UsdSkel-skinned) are re-posed per frame through ``mi.traverse(scene)`` + ``params.update()``;
the static, non-emissive meshes sit in one instanced ``shapegroup``, whose acceleration
structure is built once, so a frame's update rebuilds only the top level (the deforming
meshes, emitters and the instance) instead of the whole room.
Not translated: subdivision (meshes render as their control cage), point instancers, curves,
blend shapes.
"""
from __future__ import annotations

import math
import time as clock
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from pxr import Usd, UsdGeom, UsdShade, UsdSkel

from pipeline.body.normals import TopologyNormals
from pipeline.body.normals import vertex_normals as smooth_normals
from pipeline.errors import RenderError
from pipeline.render.lights import light_emitters, luminance, world_matrix
from pipeline.render.materials import preview_surface_look, surface_shader
from pipeline.render.sensor import WIDE_MASTER, View, camera_at, live_camera_path, wide_master
from pipeline.render.variant import mitsuba

MAX_DEPTH = 6
OPENNESS_RAYS = 4096
# Mitsuba's default: Russian roulette from the 5th bounce on.
RR_DEPTH = 5
AOV_CHANNELS = "albedo:albedo,normal:sh_normal"
Deform = Callable[[str, float], "np.ndarray | None"]


@dataclass
class MeshPiece:
    """One Mitsuba mesh cut from a USD mesh (the whole mesh, or one material subset).

    Attributes
    ----------
    key : str
        The shape's id in the Mitsuba scene.
    point_of_vertex : (v,) int64
        For each Mitsuba vertex, the USD point it sits on.
    """

    key: str
    point_of_vertex: np.ndarray


@dataclass
class DeformingMesh:
    """A USD mesh re-posed per frame and the Mitsuba meshes cut from it."""

    path: str
    pieces: list[MeshPiece]
    smooth: bool
    normals: TopologyNormals = field(repr=False)  # smooth normals of its USD points' triangles


def fan_triangulate(face_vertex_counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the fan triangulation of polygons in face-vertex ("corner") indices.

    Parameters
    ----------
    face_vertex_counts : (f,) int
        Corners per polygon; polygons with fewer than 3 corners are dropped.

    Returns
    -------
    triangles : (t, 3) int64
        Corner indices (into ``faceVertexIndices``) of each triangle, same winding as the face.
    face_of_triangle : (t,) int64
        The polygon each triangle came from.
    """
    counts = np.asarray(face_vertex_counts, dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    per_face = np.maximum(counts - 2, 0)
    face_of_triangle = np.repeat(np.arange(len(counts)), per_face)
    first = np.repeat(starts, per_face)
    # i-th triangle of a face, i = 0..count-3: corners (0, i+1, i+2) of that face.
    within = np.arange(per_face.sum()) - np.repeat(np.cumsum(per_face) - per_face, per_face)
    triangles = np.stack([first, first + within + 1, first + within + 2], axis=1)
    return triangles, face_of_triangle


def _to_world(points: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    return (points @ matrix[:3, :3].T + matrix[:3, 3]).astype(np.float32)


def _primvar_per_corner(primvar: UsdGeom.Primvar, time, counts: np.ndarray,
                        indices: np.ndarray) -> np.ndarray | None:
    """Return a primvar expanded to one value per face corner, (c, k), or ``None``."""
    values = primvar.ComputeFlattened(time)
    if values is None or len(values) == 0:
        return None
    values = np.asarray(values, dtype=np.float64).reshape(len(values), -1)
    interpolation = primvar.GetInterpolation()
    if interpolation == UsdGeom.Tokens.faceVarying:
        return values if len(values) == len(indices) else None
    if interpolation in (UsdGeom.Tokens.vertex, UsdGeom.Tokens.varying):
        return values[indices] if values.shape[0] > indices.max(initial=0) else None
    if interpolation == UsdGeom.Tokens.uniform:
        return np.repeat(values, counts, axis=0) if len(values) == len(counts) else None
    return np.repeat(values[:1], len(indices), axis=0)


def _skinning_queries(stage: Usd.Stage) -> dict[str, tuple]:
    """Return {mesh path: (UsdSkel.SkinningQuery, UsdSkel.SkeletonQuery)} for skinned meshes."""
    cache = UsdSkel.Cache()
    queries = {}
    for prim in Usd.PrimRange(stage.GetPseudoRoot(), Usd.TraverseInstanceProxies()):
        if not prim.IsA(UsdSkel.Root):
            continue
        root = UsdSkel.Root(prim)
        cache.Populate(root, Usd.TraverseInstanceProxies())
        for binding in cache.ComputeSkelBindings(root, Usd.TraverseInstanceProxies()):
            skeleton_query = cache.GetSkelQuery(binding.GetSkeleton())
            for skinning_query in binding.GetSkinningTargets():
                if skinning_query.HasJointInfluences():
                    queries[str(skinning_query.GetPrim().GetPath())] = (skinning_query,
                                                                        skeleton_query)
    return queries


class StageScene:
    """A stage translated into one Mitsuba scene; ``set_time`` re-poses it in place.

    Parameters
    ----------
    stage : Usd.Stage
        The composed shot (any Z-up or Y-up stage; metres assumed).
    time : float
        Time code the scene is first posed at.
    resolution : tuple of 2 int
        Film width, height in pixels.
    camera : str, optional
        A Camera prim path, ``"wide_master"``, or ``None`` to follow the live camera.
    aovs : bool
        Render albedo and shading-normal AOVs after RGB (channels 3:6 and 6:9), for denoising;
        the film then uses a 1-pixel box filter, because Mitsuba's default Gaussian filter
        correlates noise across pixels and OIDN then leaves most of it in place.
    deform : callable, optional
        ``deform(prim_path, time) -> (n, 3) float32`` world-space points (metres) of a deforming
        mesh, or ``None`` to let the translator evaluate it (UsdSkel or authored points).
    max_depth : int
        Path length limit of the ``path`` integrator.
    rr_depth : int
        Path length from which Russian roulette may end a path (Mitsuba's ``rr_depth``).
    """

    def __init__(self, stage: Usd.Stage, time: float, resolution: tuple[int, int],
                 camera: str | None = None, aovs: bool = False, deform: Deform | None = None,
                 max_depth: int = MAX_DEPTH, rr_depth: int = RR_DEPTH):
        self.mi = mitsuba()
        self.stage = stage
        self.camera = camera
        self.deform = deform
        self.resolution = (int(resolution[0]), int(resolution[1]))
        self._skinning = _skinning_queries(stage)
        self._looks: dict = {}
        self.deforming: list[DeformingMesh] = []
        self._static_keys: list[str] = []
        self.shapes: dict = {}
        self._master: View | None = None
        usd_time = Usd.TimeCode(time)
        entries, shape_count = self._meshes(usd_time)
        static = {key: entries.pop(key) for key in self._static_keys}
        self.static_group = self.mi.load_dict({"type": "shapegroup", **static}) if static else None
        if self.static_group is not None:  # a scene builds the group it holds: an entry too
            entries.update(static=self.static_group,
                           static_instance={"type": "instance", "shapegroup": self.static_group})
        if shape_count == 0:
            raise RenderError("the stage has no renderable meshes; build the scene first "
                              "(crafter-stage build SHOT)", where=stage.GetRootLayer().identifier)
        view = self.view_at(time)
        entries.update(light_emitters(stage, usd_time, self.mi,
                                      openness=lambda: self.openness(view)))
        # The AOVs are a pass of their own: Mitsuba's ``aov`` integrator wrapped around ``path``
        # ran two megakernels per sample and cost 1.9x a plain path render (4.4-4.8 vs 2.3 CPU-s
        # on the demo at 320x180, 16 spp); an AOV-only pass of the same samples costs ~5 %.
        self._aov_integrator = (self.mi.load_dict({"type": "aov", "aovs": AOV_CHANNELS})
                                if aovs else None)
        entries.update({
            "type": "scene",
            "integrator": {"type": "path", "max_depth": int(max_depth), "rr_depth": int(rr_depth)},
            "sensor": {"type": "perspective", "fov": view.fov_x_deg, "fov_axis": "x",
                       "near_clip": view.clip[0], "far_clip": view.clip[1],
                       "to_world": self.mi.ScalarTransform4f(view.mitsuba_to_world()),
                       "film": {"type": "hdrfilm", "width": self.resolution[0],
                                "height": self.resolution[1], "pixel_format": "rgb",
                                "rfilter": {"type": "box" if aovs else "gaussian"}}}})
        # optimize=False: Mitsuba's merging of identical objects (the rig's lights share one black
        # BSDF) orders them by address, so each process drew another noise pattern (farm frames differed).
        self.scene = self.mi.load_dict(entries, optimize=False)
        self.params = self.mi.traverse(self.scene)
        self.view = view

    # -- translation -------------------------------------------------------------------------

    def openness(self, view: View, rays: int = OPENNESS_RAYS) -> float:
        """Return the fraction of directions from ``view``'s eye in which no static mesh is hit.

        ``rays`` directions on a Fibonacci sphere (deterministic), traced against the static
        shapegroup alone (its acceleration structure, built once, is the one the render uses).
        """
        if self.static_group is None:
            return 1.0
        mi = self.mi
        room = mi.load_dict({"type": "scene", "static": self.static_group,
                             "room": {"type": "instance", "shapegroup": self.static_group}})
        index = np.arange(rays) + 0.5
        z = 1.0 - 2.0 * index / rays
        phi = index * math.pi * (3.0 - math.sqrt(5.0))
        ring = np.sqrt(1.0 - z * z)
        directions = np.stack([ring * np.cos(phi), ring * np.sin(phi), z], axis=1)
        origin = view.to_world[:3, 3]
        ray = mi.Ray3f(mi.Point3f(*[mi.Float(np.full(rays, float(v))) for v in origin]),
                       mi.Vector3f(*[mi.Float(directions[:, axis]) for axis in range(3)]))
        return 1.0 - float(np.mean(np.array(room.ray_test(ray))))

    def _look(self, material: UsdShade.Material | None, double_sided: bool, display_color):
        key = (str(material.GetPath()) if material else None, double_sided, display_color)
        if key not in self._looks:
            look = preview_surface_look(surface_shader(material), double_sided, display_color)
            self._looks[key] = (self.mi.load_dict(look.bsdf), look.emission)
        return self._looks[key]

    def _meshes(self, time: Usd.TimeCode) -> tuple[dict, int]:
        cache = UsdGeom.XformCache(time)
        entries = {}
        for prim in Usd.PrimRange(stage_root := self.stage.GetPseudoRoot(),
                                  Usd.TraverseInstanceProxies()):
            if prim == stage_root or not prim.IsA(UsdGeom.Imageable):
                continue
            imageable = UsdGeom.Imageable(prim)
            if imageable.ComputePurpose() in (UsdGeom.Tokens.guide, UsdGeom.Tokens.proxy):
                continue
            if not prim.IsA(UsdGeom.Mesh):
                continue
            if imageable.ComputeVisibility(time) == UsdGeom.Tokens.invisible:
                continue
            entries.update(self._mesh(UsdGeom.Mesh(prim), time, cache, len(entries)))
        return entries, len(entries)

    def _mesh(self, mesh: UsdGeom.Mesh, time: Usd.TimeCode, cache: UsdGeom.XformCache,
              first_index: int) -> dict:
        prim = mesh.GetPrim()
        path = str(prim.GetPath())
        counts = np.asarray(mesh.GetFaceVertexCountsAttr().Get(time) or [], dtype=np.int64)
        indices = np.asarray(mesh.GetFaceVertexIndicesAttr().Get(time) or [], dtype=np.int64)
        if len(counts) == 0 or counts.sum() != len(indices):
            return {}
        corners, face_of_triangle = fan_triangulate(counts)
        holes = np.asarray(mesh.GetHoleIndicesAttr().Get(time) or [], dtype=np.int64)
        if len(holes):
            keep = ~np.isin(face_of_triangle, holes)
            corners, face_of_triangle = corners[keep], face_of_triangle[keep]
        if mesh.GetOrientationAttr().Get() == UsdGeom.Tokens.leftHanded:
            corners = corners[:, ::-1]
        if len(corners) == 0:
            return {}
        primvars = UsdGeom.PrimvarsAPI(prim)
        st = primvars.GetPrimvar("st")
        uv = _primvar_per_corner(st, time, counts, indices) if st and st.HasValue() else None
        normals = None
        normals_primvar = primvars.GetPrimvar("normals")
        if normals_primvar and normals_primvar.HasValue():
            normals = _primvar_per_corner(normals_primvar, time, counts, indices)
        elif mesh.GetNormalsAttr().HasValue():
            normals = _primvar_per_corner(
                UsdGeom.Primvar(mesh.GetNormalsAttr()), time, counts, indices)
        # Each corner is its own Mitsuba vertex when attributes vary per corner, otherwise the
        # USD points are shared; then only the points the triangles use are kept.
        per_corner = any(values is not None and not _is_per_point(values, indices)
                         for values in (uv, normals))
        if per_corner:
            point_of_vertex, triangles = indices, corners
        else:
            point_of_vertex, triangles = np.unique(indices[corners], return_inverse=True)
            triangles = triangles.reshape(-1, 3)
            first_corner = _first_corner_of_points(indices, point_of_vertex)
            uv = uv[first_corner] if uv is not None else None
            normals = normals[first_corner] if normals is not None else None
        skinned = path in self._skinning
        deforming = (skinned or mesh.GetPointsAttr().ValueMightBeTimeVarying()
                     or _transform_might_vary(prim))
        smooth = normals is None and (
            skinned or mesh.GetSubdivisionSchemeAttr().Get() != UsdGeom.Tokens.none)
        points = self._world_points(mesh, time, cache)
        world = world_matrix(prim, time, cache)
        if normals is not None:
            normal_matrix = np.linalg.inv(world[:3, :3]).T
            normals = normals @ normal_matrix.T
            normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
        all_point_triangles = indices[corners]
        point_normals = smooth_normals(points, all_point_triangles) if smooth else None
        double_sided = bool(mesh.GetDoubleSidedAttr().Get())
        display = mesh.GetDisplayColorPrimvar()
        display_color = (tuple(float(v) for v in display.Get()[0])
                         if display and display.HasValue() and len(display.Get() or []) else None)
        entries, pieces = {}, []
        for part, (material, triangle_ids) in enumerate(_material_groups(mesh, face_of_triangle)):
            key = f"mesh_{first_index + len(entries):05d}"
            part_triangles = triangles[triangle_ids]
            used, local = np.unique(part_triangles, return_inverse=True)
            vertex_points = point_of_vertex[used]
            bsdf, emission = self._look(material, double_sided, display_color)
            piece_normals = (normals[used] if normals is not None else
                             point_normals[vertex_points] if point_normals is not None else None)
            shape = self._mitsuba_mesh(
                f"{path}:{part}", points[vertex_points], local.reshape(-1, 3),
                piece_normals, uv[used] if uv is not None else None, bsdf, emission)
            entries[key] = self.shapes[key] = shape
            pieces.append(MeshPiece(key, vertex_points))
            if not deforming and emission is None:
                self._static_keys.append(key)
        if deforming:
            self.deforming.append(DeformingMesh(path, pieces, smooth or normals is not None,
                                                TopologyNormals(all_point_triangles, len(points))))
        return entries

    def _mitsuba_mesh(self, name, positions, faces, normals, uv, bsdf, emission):
        mi = self.mi
        props = mi.Properties()
        props["bsdf"] = bsdf
        if emission is not None:
            corners = positions[faces].astype(np.float64)
            area = 0.5 * float(np.linalg.norm(np.cross(corners[:, 1] - corners[:, 0],
                                                       corners[:, 2] - corners[:, 0]), axis=1).sum())
            # Its power, like the UsdLux lights' (lights.py), so light sampling weighs them alike.
            props["emitter"] = mi.load_dict({"type": "area",
                                             "radiance": {"type": "rgb", "value": list(emission)},
                                             "sampling_weight": math.pi * area * luminance(emission)})
        shape = mi.Mesh(name, len(positions), len(faces), props,
                        has_vertex_normals=normals is not None,
                        has_vertex_texcoords=uv is not None)
        params = mi.traverse(shape)
        _assign(params, "vertex_positions", positions)
        _assign(params, "faces", faces.astype(np.uint32))
        if normals is not None:
            _assign(params, "vertex_normals", normals)
        if uv is not None:
            # USD's st origin is the image's bottom-left; Mitsuba's bitmap v runs top-down.
            _assign(params, "vertex_texcoords", np.stack([uv[:, 0], 1.0 - uv[:, 1]], axis=1))
        params.update()
        return shape

    def _world_points(self, mesh: UsdGeom.Mesh, time: Usd.TimeCode,
                      cache: UsdGeom.XformCache) -> np.ndarray:
        """Return the mesh's posed points in world space, (n, 3) float32, metres."""
        path = str(mesh.GetPath())
        if self.deform is not None:
            points = self.deform(path, time.GetValue())
            if points is not None:
                return np.asarray(points, dtype=np.float32)
        points = mesh.GetPointsAttr().Get(time)
        if path in self._skinning:
            skinning_query, skeleton_query = self._skinning[path]
            transforms = skeleton_query.ComputeSkinningTransforms(time)
            if skinning_query.ComputeSkinnedPoints(transforms, points, time):
                skeleton = skeleton_query.GetSkeleton().GetPrim()
                return _to_world(np.asarray(points, dtype=np.float64),
                                 world_matrix(skeleton, time, cache))
        return _to_world(np.asarray(points, dtype=np.float64),
                         world_matrix(mesh.GetPrim(), time, cache))

    def shape_parameters(self, key: str):
        """Return ``mi.traverse`` of one translated mesh (``mesh_00000``, ...), static or not."""
        return self.mi.traverse(self.shapes[key])

    # -- per frame ---------------------------------------------------------------------------

    def view_at(self, time: float) -> View:
        """Return the camera View used at ``time`` (the wide master is framed only once)."""
        usd_time = Usd.TimeCode(time)
        path = self.camera or live_camera_path(self.stage, usd_time)
        if path in (None, WIDE_MASTER):
            if self._master is None:
                self._master = wide_master(self.stage, usd_time)
            return self._master
        return camera_at(self.stage, usd_time, path)

    def set_time(self, time: float) -> dict:
        """Re-pose deforming meshes and the camera at ``time``; return timings in seconds.

        Returns
        -------
        dict
            ``{"pose_s": float, "update_s": float, "camera": str}``.
        """
        started = clock.perf_counter()
        usd_time = Usd.TimeCode(time)
        cache = UsdGeom.XformCache(usd_time)
        for deforming in self.deforming:
            points = self._world_points(UsdGeom.Mesh(self.stage.GetPrimAtPath(deforming.path)),
                                        usd_time, cache)
            normals = deforming.normals(points) if deforming.smooth else None
            for piece in deforming.pieces:
                _assign(self.params, f"{piece.key}.vertex_positions", points[piece.point_of_vertex])
                if normals is not None:
                    _assign(self.params, f"{piece.key}.vertex_normals",
                            normals[piece.point_of_vertex])
        view = self.view_at(time)
        self.params["sensor.to_world"] = self.mi.ScalarTransform4f(view.mitsuba_to_world())
        self.params["sensor.x_fov"] = view.fov_x_deg
        self.params["sensor.near_clip"] = view.clip[0]
        self.params["sensor.far_clip"] = view.clip[1]
        posed = clock.perf_counter()
        self.params.update()
        self.view = view
        return {"pose_s": posed - started, "update_s": clock.perf_counter() - posed,
                "camera": view.name}

    def render(self, spp: int, seed: int = 0) -> np.ndarray:
        """Return the rendered image, (h, w, c) float32 linear sRGB (c = 3, or 9 with AOVs).

        With AOVs, channels 3:6 (albedo) and 6:9 (shading normal) come from a separate pass
        with the same samples (``spp``, ``seed``) and pixel filter.
        """
        color = np.array(self.mi.render(self.scene, spp=int(spp), seed=int(seed)), dtype=np.float32)
        if self._aov_integrator is None:
            return color
        return np.concatenate([color, self.render_aovs(spp, seed)], axis=2)

    def render_aovs(self, spp: int, seed: int = 0) -> np.ndarray:
        """Return the AOV pass alone, (h, w, 6) float32: albedo (0:3), shading normal (3:6).

        Raises
        ------
        RenderError
            The scene was translated without ``aovs``.
        """
        if self._aov_integrator is None:
            raise RenderError("this scene was translated without AOVs; pass aovs=True",
                              where=self.stage.GetRootLayer().identifier)
        return np.array(self.mi.render(self.scene, integrator=self._aov_integrator,
                                       spp=int(spp), seed=int(seed)), dtype=np.float32)


def _assign(params, key: str, values: np.ndarray) -> None:
    """Set a Mitsuba buffer parameter from a numpy array, in the parameter's own type."""
    current = params[key]
    params[key] = type(current)(np.ascontiguousarray(values).ravel())


def _is_per_point(values: np.ndarray, indices: np.ndarray) -> bool:
    """Return whether per-corner ``values`` agree on every corner of each point."""
    first = _first_corner_of_points(indices, np.arange(indices.max(initial=-1) + 1))
    return bool(np.allclose(values, values[first][indices]))


def _first_corner_of_points(indices: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Return, for each point index in ``points``, the first corner that uses it."""
    first = np.full(int(indices.max(initial=-1)) + 1, -1, dtype=np.int64)
    first[indices[::-1]] = np.arange(len(indices))[::-1]
    return first[points]


def _transform_might_vary(prim: Usd.Prim) -> bool:
    while prim and not prim.IsPseudoRoot():
        if prim.IsA(UsdGeom.Xformable) and UsdGeom.Xformable(prim).TransformMightBeTimeVarying():
            return True
        prim = prim.GetParent()
    return False


def _material_groups(mesh: UsdGeom.Mesh, face_of_triangle: np.ndarray):
    """Yield (bound material or None, triangle ids) per GeomSubset binding, then the rest."""
    binding = UsdShade.MaterialBindingAPI(mesh.GetPrim())
    remaining = np.ones(len(face_of_triangle), dtype=bool)
    for subset in binding.GetMaterialBindSubsets():
        faces = np.asarray(subset.GetIndicesAttr().Get() or [], dtype=np.int64)
        chosen = np.isin(face_of_triangle, faces) & remaining
        if chosen.any():
            material = UsdShade.MaterialBindingAPI(subset.GetPrim()).ComputeBoundMaterial()[0]
            yield (material if material else None), np.flatnonzero(chosen)
            remaining &= ~chosen
    if remaining.any():
        material = binding.ComputeBoundMaterial()[0]
        yield (material if material else None), np.flatnonzero(remaining)
