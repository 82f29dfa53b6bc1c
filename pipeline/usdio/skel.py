"""Characters as UsdSkel assets, and pose arrays <-> ``SkelAnimation`` (DESIGN §3).

Layout under ``/Shot/Cast/<Char>`` (a ``SkelRoot`` with ``CrafterCharacterAPI``):
``Skel`` (Skeleton, untransformed), ``Anim`` (SkelAnimation, rest pose as
defaults, bound as ``skel:animationSource``), ``Body`` (skinned Mesh with one
GeomSubset and UsdPreviewSurface material per clothing region), ``Markers``
(skinned guide Points, the 67 SSM2 markers, names in ``crafter:markerNames``),
``Proxy`` (skinned guide Mesh, the 369-vertex collision proxy) and ``Looks``.

Matrices: our arrays are column-vector (``M @ p``); USD's are row-vector, so
they are transposed on the way in and out. Quaternions: ours are (w, x, y, z),
``Vt.QuatfArray.FromNumpy`` takes (x, y, z, w).
"""

import numpy as np
from pxr import Gf, Sdf, Usd, UsdGeom, UsdShade, UsdSkel, Vt

from pipeline.body.regions import REGION_NAMES
from pipeline.errors import CastError

CAST_PATH = "/Shot/Cast"
MARKER_WIDTH_M = 0.02
_ROUGHNESS = {"hair": 0.45, "skin": 0.55, "shirt": 0.8, "trousers": 0.85, "shoes": 0.4}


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


def _material(stage, path, colour, roughness):
    material = UsdShade.Material.Define(stage, path)
    shader = UsdShade.Shader.Define(stage, f"{path}/PreviewSurface")
    shader.CreateIdAttr("UsdPreviewSurface")
    shader.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f).Set(Gf.Vec3f(*colour))
    shader.CreateInput("roughness", Sdf.ValueTypeNames.Float).Set(float(roughness))
    shader.CreateInput("metallic", Sdf.ValueTypeNames.Float).Set(0.0)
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
        prim.CreateAttribute(f"crafter:{key}", Sdf.ValueTypeNames.Float).Set(float(body.phenotype[key]))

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

    looks = {}
    for region, name in enumerate(REGION_NAMES):
        if np.any(body.face_regions == region):
            looks[region] = _material(stage, f"{root_path}/Looks/{name.capitalize()}", character.palette[name], _ROUGHNESS[name])

    mesh = _mesh(stage, f"{root_path}/Body", body.rest_vertices, body.faces)
    _bind_skinning(mesh.GetPrim(), skeleton_path, body.skin_indices, body.skin_weights)
    binding = UsdShade.MaterialBindingAPI.Apply(mesh.GetPrim())
    for region, material in looks.items():
        subset = binding.CreateMaterialBindSubset(REGION_NAMES[region], Vt.IntArray.FromNumpy(np.flatnonzero(body.face_regions == region).astype(np.int32)))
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
    return root_path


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
