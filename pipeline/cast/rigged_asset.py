"""``RiggedAsset``: a user's skinned character as numpy arrays in our frame (Z-up, metres).

Readers: glTF/GLB (:mod:`pipeline.cast.gltf_reader`), USD (:func:`read_usd_asset`) and FBX
(Blender's importer turns it into a GLB, :func:`read_fbx_asset`). Each returns the rig in
its *bind* pose; :mod:`pipeline.cast.own_body` maps its joints onto ours and fits a body.
"""
from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import numpy as np

from pipeline.errors import CastError

#: Y-up to Z-up: (x, y, z) -> (x, -z, y), a +90 degree turn about X.
Y_UP_TO_Z_UP = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
ASSET_SUFFIXES = (".glb", ".gltf", ".usd", ".usda", ".usdc", ".fbx")


@dataclasses.dataclass(frozen=True, eq=False)
class AssetMaterial:
    """One surface of the asset: a name, a base colour (linear RGB in [0, 1]) and a roughness."""

    name: str
    colour: tuple
    roughness: float


@dataclasses.dataclass(frozen=True, eq=False)
class RiggedAsset:
    """A skinned character read from a file, in its bind pose, Z-up, metres.

    Attributes
    ----------
    path : str
        The file it was read from.
    joint_names : tuple[str, ...]
        J joint names as the file spells them, parents before children.
    parents : (J,) int32
        Parent index per joint, -1 for a root.
    bind_world : (J, 4, 4) float64
        Rigid world transforms of the joints at bind (scale removed), metres, Z-up. Column vectors.
    vertices : (V, 3) float64
        Skinned mesh at bind, metres, Z-up.
    faces : (F, 3) int32
    skin_indices, skin_weights : (V, K) int32, (V, K) float64
        Influences per vertex (indices into the joints; weights sum to 1).
    face_materials : (F,) int32
        Index into ``materials`` per triangle.
    materials : tuple of AssetMaterial
    """

    path: str
    joint_names: tuple
    parents: np.ndarray
    bind_world: np.ndarray
    vertices: np.ndarray
    faces: np.ndarray
    skin_indices: np.ndarray
    skin_weights: np.ndarray
    face_materials: np.ndarray
    materials: tuple


def rigid_part(matrices):
    """Return (..., 4, 4) transforms with their 3x3 parts made the nearest rotations (scale removed)."""
    matrices = np.array(matrices, dtype=np.float64)
    u, _, vt = np.linalg.svd(matrices[..., :3, :3])
    rotation = u @ vt
    flip = np.linalg.det(rotation) < 0
    u[flip, :, -1] *= -1
    matrices[..., :3, :3] = u @ vt
    return matrices


def topological_order(parents):
    """Return joint indices with every parent before its children; raise on a cycle."""
    parents = np.asarray(parents)
    order, placed = [], set()
    pending = list(range(len(parents)))
    while pending:
        ready = [j for j in pending if parents[j] < 0 or parents[j] in placed]
        if not ready:
            raise CastError("the rig's joint hierarchy has a cycle", where="rig")
        order += ready
        placed.update(ready)
        pending = [j for j in pending if j not in placed]
    return order


def sorted_asset(path, names, parents, bind_world, vertices, faces, indices, weights, face_materials, materials):
    """Return a ``RiggedAsset`` with joints reordered parents-first and weights normalised.

    Parameters as the ``RiggedAsset`` attributes (any joint order); ``weights`` rows that
    sum to zero are an error (a vertex no joint moves).
    """
    where = str(path)
    if len(vertices) == 0 or len(faces) == 0:
        raise CastError("the skinned mesh has no triangles", where)
    if len(names) == 0:
        raise CastError("the asset has no skin (no joints bind its mesh); export it with its armature", where)
    order = topological_order(parents)
    new_index = np.empty(len(order), dtype=np.int64)
    new_index[order] = np.arange(len(order))
    parents = np.asarray(parents)
    new_parents = np.array([-1 if parents[j] < 0 else new_index[parents[j]] for j in order], dtype=np.int32)
    weights = np.asarray(weights, dtype=np.float64)
    totals = weights.sum(axis=1)
    if np.any(totals <= 0):
        raise CastError(f"{int(np.sum(totals <= 0))} vertices have no skin weights; weight every vertex "
                        "to the armature", where)
    return RiggedAsset(
        path=where, joint_names=tuple(names[j] for j in order), parents=new_parents,
        bind_world=rigid_part(np.asarray(bind_world)[order]),
        vertices=np.asarray(vertices, dtype=np.float64), faces=np.asarray(faces, dtype=np.int32),
        skin_indices=new_index[np.asarray(indices, dtype=np.int64)].astype(np.int32),
        skin_weights=weights / totals[:, None],
        face_materials=np.asarray(face_materials, dtype=np.int32), materials=tuple(materials))


def read_rigged_asset(path: Path) -> RiggedAsset:
    """Return the skinned character in a ``.glb``/``.gltf``, ``.usd(a|c)`` or ``.fbx`` file."""
    path = Path(path)
    if not path.is_file():
        raise CastError("the character file does not exist; give a .glb, .gltf, .usd(a|c) or .fbx file", str(path))
    suffix = path.suffix.lower()
    if suffix in (".glb", ".gltf"):
        from pipeline.cast.gltf_reader import read_gltf_asset

        return read_gltf_asset(path)
    if suffix in (".usd", ".usda", ".usdc"):
        return read_usd_asset(path)
    if suffix == ".fbx":
        return read_fbx_asset(path)
    raise CastError(f"cannot read a {suffix or 'suffix-less'} character; give one of {', '.join(ASSET_SUFFIXES)}",
                    str(path))


def read_fbx_asset(path: Path) -> RiggedAsset:
    """Return the character in an FBX file: Blender's importer reads it, its glTF exporter writes
    a GLB that :func:`pipeline.cast.gltf_reader.read_gltf_asset` reads."""
    from pipeline.cast.blender_convert import convert
    from pipeline.cast.gltf_reader import read_gltf_asset
    from pipeline.exchange.rig import ExportError

    with tempfile.TemporaryDirectory(prefix="crafter-fbx-") as folder:
        glb = Path(folder) / (Path(path).stem + ".glb")
        try:
            convert("fbx_to_glb", Path(path).resolve(), glb)
        except ExportError as error:
            raise CastError(f"an FBX character needs Blender's importer: {error}", str(path)) from None
        except (RuntimeError, OSError) as error:
            raise CastError(f"Blender could not import the FBX ({error})", str(path)) from None
        asset = read_gltf_asset(glb)
    return dataclasses.replace(asset, path=str(path))


def read_usd_asset(path: Path) -> RiggedAsset:
    """Return the first Skeleton of a USD file and the meshes bound to it (UsdSkel), Z-up metres."""
    from pxr import Usd, UsdGeom, UsdShade, UsdSkel

    where = str(path)
    stage = Usd.Stage.Open(str(path))
    if stage is None:
        raise CastError("USD cannot open the character file", where)
    skeleton = next((UsdSkel.Skeleton(p) for p in stage.Traverse() if p.IsA(UsdSkel.Skeleton)), None)
    if skeleton is None:
        raise CastError("holds no UsdSkel Skeleton: the character has no skin", where)
    joints = [str(j) for j in (skeleton.GetJointsAttr().Get() or [])]
    bind = skeleton.GetBindTransformsAttr().Get()
    if not joints or bind is None or len(bind) != len(joints):
        raise CastError("the Skeleton needs joints and one bindTransform per joint", str(skeleton.GetPath()))
    parents = [joints.index(j.rpartition("/")[0]) if "/" in j else -1 for j in joints]
    to_world = np.asarray(UsdGeom.Xformable(skeleton.GetPrim()).ComputeLocalToWorldTransform(Usd.TimeCode.Default()),
                          dtype=np.float64).T
    units = UsdGeom.GetStageMetersPerUnit(stage)
    axes = np.eye(4)
    axes[:3, :3] = Y_UP_TO_Z_UP if UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.y else np.eye(3)
    frame = np.diag([units, units, units, 1.0]) @ axes @ to_world
    bind_world = frame @ np.swapaxes(np.asarray(bind, dtype=np.float64), -1, -2)
    vertices, faces, indices, weights, face_materials, materials = [], [], [], [], [], []
    offset = 0
    for prim in stage.Traverse():
        binding = UsdSkel.BindingAPI(prim)
        if not prim.IsA(UsdGeom.Mesh) or not prim.HasAPI(UsdSkel.BindingAPI):
            continue
        targets = binding.GetSkeletonRel().GetTargets()
        if not targets or targets[0] != skeleton.GetPath():
            continue
        if UsdGeom.Imageable(prim).ComputePurpose() == UsdGeom.Tokens.guide:
            continue
        mesh = UsdGeom.Mesh(prim)
        points = np.asarray(mesh.GetPointsAttr().Get(), dtype=np.float64)
        geom_bind = binding.GetGeomBindTransformAttr().Get()
        geom_bind = np.eye(4) if geom_bind is None else np.asarray(geom_bind, dtype=np.float64).T
        points = (frame @ geom_bind @ np.c_[points, np.ones(len(points))].T).T[:, :3]
        joint_indices, joint_weights = binding.GetJointIndicesPrimvar(), binding.GetJointWeightsPrimvar()
        if not joint_indices.GetAttr().HasValue() or not joint_weights.GetAttr().HasValue():
            raise CastError("the mesh binds the skeleton but has no jointIndices/jointWeights", str(prim.GetPath()))
        size = joint_indices.GetElementSize()
        mesh_indices = np.asarray(joint_indices.Get(), dtype=np.int64).reshape(-1, size)
        mesh_weights = np.asarray(joint_weights.Get(), dtype=np.float64).reshape(-1, size)
        if joint_indices.GetInterpolation() == UsdGeom.Tokens.constant:
            mesh_indices = np.repeat(mesh_indices, len(points), axis=0)
            mesh_weights = np.repeat(mesh_weights, len(points), axis=0)
        own_joints = binding.GetJointsAttr().Get()
        if own_joints:
            mesh_indices = np.array([joints.index(str(j)) for j in own_joints])[mesh_indices]
        counts = np.asarray(mesh.GetFaceVertexCountsAttr().Get(), dtype=np.int64)
        flat = np.asarray(mesh.GetFaceVertexIndicesAttr().Get(), dtype=np.int64)
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
        # Triangle fans: polygon k gives counts[k] - 2 triangles.
        polygon = np.repeat(np.arange(len(counts)), np.maximum(counts - 2, 0))
        corner = np.arange(len(polygon)) - np.repeat(np.cumsum(np.maximum(counts - 2, 0)) - np.maximum(counts - 2, 0),
                                                      np.maximum(counts - 2, 0))
        triangles = np.stack([flat[starts[polygon]], flat[starts[polygon] + corner + 1],
                              flat[starts[polygon] + corner + 2]], axis=1)
        material_of_face = np.full(len(counts), len(materials), dtype=np.int32)
        materials.append(_usd_material(UsdShade.MaterialBindingAPI(prim).ComputeBoundMaterial()[0], prim.GetName()))
        for subset in UsdGeom.Subset.GetAllGeomSubsets(mesh):
            bound = UsdShade.MaterialBindingAPI(subset.GetPrim()).ComputeBoundMaterial()[0]
            if bound:
                material_of_face[np.asarray(subset.GetIndicesAttr().Get(), dtype=np.int64)] = len(materials)
                materials.append(_usd_material(bound, subset.GetPrim().GetName()))
        vertices.append(points)
        faces.append(triangles + offset)
        face_materials.append(material_of_face[polygon])
        indices.append(mesh_indices)
        weights.append(mesh_weights)
        offset += len(points)
    if not vertices:
        raise CastError(f"no Mesh binds the Skeleton {skeleton.GetPath()}: the character has no skin", where)
    width = max(w.shape[1] for w in weights)
    pad = lambda blocks: np.concatenate([np.pad(b, ((0, 0), (0, width - b.shape[1]))) for b in blocks])  # noqa: E731
    names = [str(n) for n in (skeleton.GetJointNamesAttr().Get() or [])]
    names = names if len(names) == len(joints) else [j.rpartition("/")[2] for j in joints]
    return sorted_asset(path, names, parents, bind_world, np.concatenate(vertices),
                        np.concatenate(faces), pad(indices), pad(weights), np.concatenate(face_materials), materials)


def _usd_material(material, fallback_name) -> AssetMaterial:
    """Return a UsdPreviewSurface material's colour and roughness (grey 0.5 / 0.6 when not authored)."""
    from pxr import UsdShade

    colour, roughness, name = (0.5, 0.5, 0.5), 0.6, fallback_name
    if material:
        name = material.GetPrim().GetName()
        source = material.ComputeSurfaceSource()[0]
        if source:
            shader = UsdShade.Shader(source.GetPrim())
            for input_name in ("diffuseColor", "roughness"):
                value = shader.GetInput(input_name).Get() if shader.GetInput(input_name) else None
                if value is not None and input_name == "diffuseColor":
                    colour = tuple(float(c) for c in value)
                elif value is not None:
                    roughness = float(value)
    return AssetMaterial(name, colour, roughness)
