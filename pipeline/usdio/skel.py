"""Characters as UsdSkel assets, and pose arrays <-> ``SkelAnimation`` (DESIGN §3).

Layout under ``/Shot/Cast/<Char>`` (a ``SkelRoot`` with ``CrafterCharacterAPI``):
``Skel`` (Skeleton, untransformed), ``Anim`` (SkelAnimation, rest pose as
defaults, bound as ``skel:animationSource``), ``Body`` (skinned Mesh with one
GeomSubset and UsdPreviewSurface material per clothing region), ``Markers``
(skinned guide Points, the 67 SSM2 markers, names in ``crafter:markerNames``),
``Proxy`` (skinned guide Mesh, the 369-vertex collision proxy), one skinned Mesh per garment of
the character's look (``Hair``, ``Brows``, ``Eyes``, ``Top``, ``Bottom``, ``Shoes``; a GeomSubset
per surface when it has several) and ``Looks``. The readers below read the body, markers and
proxy only: garments are looks, never the body the modules animate.

Matrices: our arrays are column-vector (``M @ p``); USD's are row-vector, so
they are transposed on the way in and out. Quaternions: ours are (w, x, y, z),
``Vt.QuatfArray.FromNumpy`` takes (x, y, z, w).
"""

import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdShade, UsdSkel, Vt

from pipeline.body.model import BodyModel, frozen_array
from pipeline.body.quaternion import matrix_to_quat
from pipeline.body.regions import REGION_NAMES
from pipeline.errors import CastError

CAST_PATH = "/Shot/Cast"
MARKER_WIDTH_M = 0.02


def _matrices(transforms):
    return Vt.Matrix4dArray.FromNumpy(np.ascontiguousarray(np.swapaxes(np.asarray(transforms, dtype=np.float64), -1, -2)))


def _quats(rotations_wxyz):
    return Vt.QuatfArray.FromNumpy(np.ascontiguousarray(np.asarray(rotations_wxyz, dtype=np.float32)[..., [1, 2, 3, 0]]))


def _stage(layer_or_stage):
    if isinstance(layer_or_stage, Usd.Stage):
        return layer_or_stage
    return Usd.Stage.Open(layer_or_stage)


def _bind_skinning(prim, skeleton_path, indices, weights):
    binding = UsdSkel.BindingAPI.Apply(prim)
    binding.CreateSkeletonRel().SetTargets([skeleton_path])
    size = indices.shape[1]
    binding.CreateJointIndicesPrimvar(False, size).Set(Vt.IntArray.FromNumpy(np.ascontiguousarray(indices.reshape(-1), dtype=np.int32)))
    binding.CreateJointWeightsPrimvar(False, size).Set(Vt.FloatArray.FromNumpy(np.ascontiguousarray(weights.reshape(-1), dtype=np.float32)))
    binding.CreateGeomBindTransformAttr().Set(Gf.Matrix4d(1.0))


def _mesh(stage, path, points, faces):
    mesh = UsdGeom.Mesh.Define(stage, path)
    points = np.asarray(points, dtype=np.float32)
    mesh.CreatePointsAttr().Set(Vt.Vec3fArray.FromNumpy(points))
    mesh.CreateFaceVertexCountsAttr().Set(Vt.IntArray.FromNumpy(np.full(len(faces), 3, dtype=np.int32)))
    mesh.CreateFaceVertexIndicesAttr().Set(Vt.IntArray.FromNumpy(np.ascontiguousarray(faces.reshape(-1), dtype=np.int32)))
    mesh.CreateSubdivisionSchemeAttr().Set(UsdGeom.Tokens.none)
    mesh.CreateOrientationAttr().Set(UsdGeom.Tokens.rightHanded)
    mesh.CreateExtentAttr().Set(Vt.Vec3fArray.FromNumpy(np.stack([points.min(axis=0), points.max(axis=0)])))
    return mesh


def _material(stage, path, colour, roughness, clearcoat=0.0):
    material = UsdShade.Material.Define(stage, path)
    shader = UsdShade.Shader.Define(stage, f"{path}/PreviewSurface")
    shader.CreateIdAttr("UsdPreviewSurface")
    shader.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f).Set(Gf.Vec3f(*colour))
    shader.CreateInput("roughness", Sdf.ValueTypeNames.Float).Set(float(roughness))
    shader.CreateInput("metallic", Sdf.ValueTypeNames.Float).Set(0.0)
    if clearcoat:
        shader.CreateInput("clearcoat", Sdf.ValueTypeNames.Float).Set(float(clearcoat))
        shader.CreateInput("clearcoatRoughness", Sdf.ValueTypeNames.Float).Set(0.05)
    material.CreateSurfaceOutput().ConnectToSource(shader.ConnectableAPI(), "surface")
    return material


def write_character(layer_or_stage, character, prim_path=None):
    """Author a character's SkelRoot, skeleton, rest animation, skinned meshes and looks.

    Parameters
    ----------
    layer_or_stage : Sdf.Layer or Usd.Stage
        Where to author (a stage's current edit target).
    character : Character
    prim_path : str, optional
        The SkelRoot path; default ``/Shot/Cast/<character.name>``.

    Returns
    -------
    str
        The SkelRoot path.
    """
    stage = _stage(layer_or_stage)
    body = character.body
    root_path = prim_path or f"{CAST_PATH}/{character.name}"
    if not Sdf.Path.IsValidPathString(root_path):
        raise CastError(f"{character.name!r} is not a valid USD prim name", where=root_path)
    for ancestor in Sdf.Path(root_path).GetParentPath().GetPrefixes():
        UsdGeom.Scope.Define(stage, ancestor)

    root = UsdSkel.Root.Define(stage, root_path)
    prim = root.GetPrim()
    prim.ApplyAPI("CrafterCharacterAPI")
    prim.CreateAttribute("crafter:gender", Sdf.ValueTypeNames.Token).Set("female" if body.gender >= 0.5 else "male")
    prim.CreateAttribute("crafter:seed", Sdf.ValueTypeNames.Int).Set(int(character.seed))
    for key in ("height", "weight", "muscle", "age"):
        if key in body.phenotype:
            prim.CreateAttribute(f"crafter:{key}", Sdf.ValueTypeNames.Float).Set(float(body.phenotype[key]))
    if character.hair_style:
        prim.CreateAttribute("crafter:hairStyle", Sdf.ValueTypeNames.Token).Set(character.hair_style)

    skeleton_path = f"{root_path}/Skel"
    skeleton = UsdSkel.Skeleton.Define(stage, skeleton_path)
    skeleton.CreateJointsAttr().Set(Vt.TokenArray(list(body.joint_paths)))
    skeleton.CreateJointNamesAttr().Set(Vt.TokenArray(list(body.joint_names)))
    skeleton.CreateBindTransformsAttr().Set(_matrices(body.bind_transforms))
    skeleton.CreateRestTransformsAttr().Set(_matrices(body.rest_local_transforms))

    anim_path = f"{root_path}/Anim"
    write_animation(stage.GetEditTarget().GetLayer(), anim_path, body.joint_paths,
                    body.rest_local_rotations[None], body.bind_transforms[None, 0, :3, 3], None,
                    body.rest_local_translations, define=True)
    UsdSkel.BindingAPI.Apply(skeleton.GetPrim()).CreateAnimationSourceRel().SetTargets([anim_path])

    # Our bodies: one subset per clothing region; a brought body: one per material of its file.
    parts = character.body_parts or tuple(
        (character.region_surface(name), np.flatnonzero(body.face_regions == region).astype(np.int32))
        for region, name in enumerate(REGION_NAMES) if np.any(body.face_regions == region))
    materials = [_material(stage, f"{root_path}/Looks/{surface.name}", surface.colour, surface.roughness)
                 for surface, _ in parts]
    mesh = _mesh(stage, f"{root_path}/Body", body.rest_vertices, body.faces)
    _bind_skinning(mesh.GetPrim(), skeleton_path, body.skin_indices, body.skin_weights)
    binding = UsdShade.MaterialBindingAPI.Apply(mesh.GetPrim())
    for material, (surface, faces) in zip(materials, parts):
        subset_name = surface.name.lower() if not character.body_parts else surface.name
        subset = binding.CreateMaterialBindSubset(subset_name, Vt.IntArray.FromNumpy(faces))
        UsdShade.MaterialBindingAPI.Apply(subset.GetPrim()).Bind(material)
    binding.SetMaterialBindSubsetsFamilyType(UsdGeom.Tokens.partition)

    markers = UsdGeom.Points.Define(stage, f"{root_path}/Markers")
    rest_markers = body.marker_rest_positions
    markers.CreatePointsAttr().Set(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(rest_markers)))
    markers.CreateWidthsAttr().Set(Vt.FloatArray([MARKER_WIDTH_M] * len(rest_markers)))
    markers.CreateExtentAttr().Set(Vt.Vec3fArray.FromNumpy(np.stack([rest_markers.min(axis=0) - MARKER_WIDTH_M, rest_markers.max(axis=0) + MARKER_WIDTH_M])))
    markers.CreatePurposeAttr().Set(UsdGeom.Tokens.guide)
    markers.GetPrim().CreateAttribute("crafter:markerNames", Sdf.ValueTypeNames.StringArray).Set(Vt.StringArray(list(body.marker_names)))
    _bind_skinning(markers.GetPrim(), skeleton_path, body.skin_indices[body.marker_vertices], body.skin_weights[body.marker_vertices])

    proxy = _mesh(stage, f"{root_path}/Proxy", body.proxy_vertices, body.proxy_faces)
    proxy.CreatePurposeAttr().Set(UsdGeom.Tokens.guide)
    _bind_skinning(proxy.GetPrim(), skeleton_path, body.proxy_skin_indices, body.proxy_skin_weights)
    for garment in character.garments:
        _write_garment(stage, root_path, skeleton_path, garment)
    return root_path


def _write_garment(stage, root_path, skeleton_path, garment):
    """Author one garment as a skinned Mesh bound to its ``Looks`` (one subset per surface)."""
    mesh = _mesh(stage, f"{root_path}/{garment.name}", garment.points, garment.faces)
    # Open shells: their inside shows at hems and hairlines.
    mesh.CreateDoubleSidedAttr().Set(True)
    _bind_skinning(mesh.GetPrim(), skeleton_path, garment.skin_indices, garment.skin_weights)
    binding = UsdShade.MaterialBindingAPI.Apply(mesh.GetPrim())
    materials = [(_material(stage, f"{root_path}/Looks/{surface.name}", surface.colour, surface.roughness,
                            surface.clearcoat), surface, faces) for surface, faces in garment.parts]
    if len(materials) == 1:
        binding.Bind(materials[0][0])
        return
    for material, surface, faces in materials:
        subset = binding.CreateMaterialBindSubset(surface.name, Vt.IntArray.FromNumpy(np.ascontiguousarray(faces, dtype=np.int32)))
        UsdShade.MaterialBindingAPI.Apply(subset.GetPrim()).Bind(material)
    binding.SetMaterialBindSubsetsFamilyType(UsdGeom.Tokens.partition)


def write_animation(layer, prim_path, joints, local_rotations, root_translation, times, rest_translations, define=False):
    """Author full ``translations``/``rotations``/``scales`` arrays on a SkelAnimation.

    Works at the Sdf level, so it fits override layers (an ``over`` on the
    cast's ``Anim``) and standalone clip files alike.

    Parameters
    ----------
    layer : Sdf.Layer
    prim_path : str
        The SkelAnimation prim, e.g. ``/Shot/Cast/Jack/Anim``.
    joints : sequence of str
        J UsdSkel joint paths, in the order of the arrays.
    local_rotations : (T, J, 4) float
        Unit quaternions (w, x, y, z), local to the parent joint.
    root_translation : (T, 3) float
        World position of the root joint, metres.
    times : (T,) float or None
        Time codes of the samples; None authors the single frame as default values.
    rest_translations : (J, 3) float
        Local joint offsets (the skeleton's rest translations), metres.
    define : bool
        Author ``def SkelAnimation`` rather than ``over``.
    """
    local_rotations = np.asarray(local_rotations, dtype=np.float64)
    root_translation = np.asarray(root_translation, dtype=np.float64)
    frames, joint_count = local_rotations.shape[:2]
    if len(joints) != joint_count or root_translation.shape != (frames, 3):
        raise CastError(f"animation arrays do not match {len(joints)} joints: rotations {local_rotations.shape}, root {root_translation.shape}", where=prim_path)
    if times is None and frames != 1:
        raise CastError("default values take exactly one frame; pass times for an animation", where=prim_path)
    spec = Sdf.CreatePrimInLayer(layer, prim_path)
    if define:
        spec.specifier = Sdf.SpecifierDef
        spec.typeName = "SkelAnimation"

    def attribute(name, type_name, variability=Sdf.VariabilityVarying):
        existing = spec.attributes.get(name)
        return existing if existing else Sdf.AttributeSpec(spec, name, type_name, variability)

    attribute("joints", Sdf.ValueTypeNames.TokenArray, Sdf.VariabilityUniform).default = Vt.TokenArray(list(joints))
    rotations = attribute("rotations", Sdf.ValueTypeNames.QuatfArray)
    translations = attribute("translations", Sdf.ValueTypeNames.Float3Array)
    scales = attribute("scales", Sdf.ValueTypeNames.Half3Array)
    translation_frames = np.broadcast_to(np.asarray(rest_translations, dtype=np.float32), (frames, joint_count, 3)).copy()
    translation_frames[:, 0] = root_translation
    unit_scales = Vt.Vec3hArray.FromNumpy(np.ones((joint_count, 3), dtype=np.float16))
    if times is None:
        rotations.default = _quats(local_rotations[0])
        translations.default = Vt.Vec3fArray.FromNumpy(translation_frames[0])
        scales.default = unit_scales
        return
    times = np.asarray(times, dtype=np.float64)
    if times.shape != (frames,):
        raise CastError(f"times must be ({frames},), got {times.shape}", where=prim_path)
    for frame, time in enumerate(times):
        layer.SetTimeSample(rotations.path, float(time), _quats(local_rotations[frame]))
        layer.SetTimeSample(translations.path, float(time), Vt.Vec3fArray.FromNumpy(translation_frames[frame]))
        layer.SetTimeSample(scales.path, float(time), unit_scales)


def read_animation(stage, character_name):
    """Return a character's animation as pose arrays, in its skeleton's joint order.

    Parameters
    ----------
    stage : Usd.Stage
    character_name : str
        Name under ``/Shot/Cast`` (or a full SkelRoot path).

    Returns
    -------
    local_rotations : (T, J, 4) float32
        Unit quaternions (w, x, y, z).
    root_translation : (T, 3) float32
        Root joint world position, metres.
    times : (T,) float64
        Time codes of the union of rotations/translations samples; ``[nan]`` when
        only default values exist.
    """
    root_path = character_name if character_name.startswith("/") else f"{CAST_PATH}/{character_name}"
    skeleton = UsdSkel.Skeleton(stage.GetPrimAtPath(f"{root_path}/Skel"))
    if not skeleton:
        raise CastError("no Skeleton here", where=f"{root_path}/Skel")
    query = UsdSkel.Cache().GetSkelQuery(skeleton)
    animation_query = query.GetAnimQuery()
    if not animation_query:
        raise CastError("the skeleton has no animation source", where=f"{root_path}/Skel")
    animation = UsdSkel.Animation(animation_query.GetPrim())
    skeleton_joints = list(skeleton.GetJointsAttr().Get())
    animation_joints = list(animation.GetJointsAttr().Get())
    try:
        order = [animation_joints.index(joint) for joint in skeleton_joints]
    except ValueError as error:
        raise CastError(f"the animation lacks a skeleton joint: {error}", where=str(animation.GetPath())) from error
    sample_times = sorted(set(animation.GetRotationsAttr().GetTimeSamples()) | set(animation.GetTranslationsAttr().GetTimeSamples()))
    codes = [Usd.TimeCode(t) for t in sample_times] or [Usd.TimeCode.Default()]
    rotations = np.stack([np.array(animation.GetRotationsAttr().Get(code), dtype=np.float32) for code in codes])[..., [3, 0, 1, 2]]
    translations = np.stack([np.array(animation.GetTranslationsAttr().Get(code), dtype=np.float32) for code in codes])
    times = np.array(sample_times if sample_times else [np.nan], dtype=np.float64)
    return rotations[:, order], translations[:, order[0]], times


def _array(attribute, dtype, where):
    value = attribute.Get() if attribute else None
    if value is None:
        raise CastError(f"{attribute.GetName() if attribute else 'an attribute'} is not authored", where=where)
    return np.asarray(value, dtype=dtype)


def _read_skinning(prim):
    binding = UsdSkel.BindingAPI(prim)
    indices, weights = binding.GetJointIndicesPrimvar(), binding.GetJointWeightsPrimvar()
    where = str(prim.GetPath())
    size = indices.GetElementSize()
    return (_array(indices.GetAttr(), np.int32, where).reshape(-1, size),
            _array(weights.GetAttr(), np.float32, where).reshape(-1, size))


def _read_mesh(stage, path):
    mesh = UsdGeom.Mesh(stage.GetPrimAtPath(path))
    if not mesh:
        raise CastError("no Mesh here", where=path)
    return (_array(mesh.GetPointsAttr(), np.float32, path),
            _array(mesh.GetFaceVertexIndicesAttr(), np.int32, path).reshape(-1, 3), mesh.GetPrim())


def read_body(stage, character_name):
    """Return the body a character has on the composed ``stage``, as :func:`write_character` authors it.

    What is read is what composes, so an edit made in or over the cast (a rest pose, a
    swapped body) is the body the modules animate. A body written by ``write_character``
    reads back with bit-identical arrays.

    Parameters
    ----------
    stage : Usd.Stage
    character_name : str
        Name under ``/Shot/Cast``.

    Returns
    -------
    BodyModel
        ``phenotype`` holds the authored gender, height, weight, muscle and age; ``lift_m`` is 0
        (the body is read in the shot's frame, its rest soles where the cast put them);
        ``marker_vertices`` are the body vertices nearest the ``Markers`` points.
    """
    root_path = f"{CAST_PATH}/{character_name}"
    prim = stage.GetPrimAtPath(root_path)
    if not prim:
        raise CastError("the character is not in the cast", where=root_path)
    skeleton = UsdSkel.Skeleton(stage.GetPrimAtPath(f"{root_path}/Skel"))
    if not skeleton:
        raise CastError("no Skeleton here", where=f"{root_path}/Skel")
    where = str(skeleton.GetPath())
    joint_paths = [str(joint) for joint in skeleton.GetJointsAttr().Get()]
    parents = np.array([joint_paths.index(path.rpartition("/")[0]) if "/" in path else -1 for path in joint_paths],
                       dtype=np.int32)
    bind = np.swapaxes(_array(skeleton.GetBindTransformsAttr(), np.float64, where), -1, -2)
    local = np.swapaxes(_array(skeleton.GetRestTransformsAttr(), np.float64, where), -1, -2)
    vertices, faces, body_prim = _read_mesh(stage, f"{root_path}/Body")
    skin_indices, skin_weights = _read_skinning(body_prim)
    proxy_vertices, proxy_faces, proxy_prim = _read_mesh(stage, f"{root_path}/Proxy")
    proxy_indices, proxy_weights = _read_skinning(proxy_prim)
    markers = UsdGeom.Points(stage.GetPrimAtPath(f"{root_path}/Markers"))
    marker_points = _array(markers.GetPointsAttr(), np.float32, f"{root_path}/Markers")
    marker_vertices = np.array([np.argmin(np.sum((vertices - point) ** 2, axis=1)) for point in marker_points],
                               dtype=np.int32)
    regions = np.zeros(len(faces), dtype=np.int8)
    for subset in UsdGeom.Subset.GetAllGeomSubsets(UsdGeom.Imageable(body_prim)):
        if subset.GetPrim().GetName() in REGION_NAMES:
            regions[np.asarray(subset.GetIndicesAttr().Get(), dtype=np.int64)] = REGION_NAMES.index(subset.GetPrim().GetName())
    gender = 1.0 if prim.GetAttribute("crafter:gender").Get() == "female" else 0.0
    phenotype = {"gender": gender}
    for key in ("age", "muscle", "weight", "height"):
        attribute = prim.GetAttribute(f"crafter:{key}")
        if attribute and attribute.HasAuthoredValue():
            phenotype[key] = float(attribute.Get())
    frozen = frozen_array
    return BodyModel(
        gender=gender, seed=int(prim.GetAttribute("crafter:seed").Get() or 0), phenotype=phenotype,
        height_m=float(vertices[:, 2].max()), lift_m=0.0,
        joint_names=tuple(str(name) for name in skeleton.GetJointNamesAttr().Get()),
        joint_tokens=tuple(path.rpartition("/")[2] for path in joint_paths),
        parents=frozen(parents, np.int32), bind_transforms=frozen(bind, np.float64),
        rest_local_transforms=frozen(local, np.float64),
        rest_local_rotations=frozen(matrix_to_quat(local[:, :3, :3]), np.float64),
        rest_local_translations=frozen(local[:, :3, 3], np.float64),
        rest_vertices=frozen(vertices, np.float32), faces=frozen(faces, np.int32),
        skin_indices=frozen(skin_indices, np.int32), skin_weights=frozen(skin_weights, np.float32),
        proxy_vertices=frozen(proxy_vertices, np.float32), proxy_faces=frozen(proxy_faces, np.int32),
        proxy_skin_indices=frozen(proxy_indices, np.int32), proxy_skin_weights=frozen(proxy_weights, np.float32),
        marker_names=tuple(str(name) for name in markers.GetPrim().GetAttribute("crafter:markerNames").Get()),
        marker_vertices=frozen(marker_vertices, np.int32), face_regions=frozen(regions, np.int8))


def read_bodies(stage):
    """Return ``{character: BodyModel}`` for the characters in the composed orders, each read
    from the composed cast by :func:`read_body` (so edits in or over ``cast.usda`` are the
    bodies that modules animate and metrics measure)."""
    orders = stage.GetPrimAtPath("/Shot/Orders")
    return {prim.GetName(): read_body(stage, prim.GetName()) for prim in orders.GetChildren()}
