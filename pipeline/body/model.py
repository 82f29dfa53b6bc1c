"""``BodyModel``: a frozen, numpy-only description of one character's body.

Built once per (gender, seed, params) from anny's mixamo rig: the skeleton
(52 joints, bind = rest pose), the 13,718-vertex skinned body mesh, the
369-vertex collision proxy, the 67 SSM2 markers and per-face clothing regions.
Frame: Z-up, metres, the body faces -Y at rest, +X is its left.
"""

import dataclasses
import functools
import json

import numpy as np

from pipeline.body.anny_source import BODY_TOPOLOGY, PROXY_TOPOLOGY, load_anny
from pipeline.body.quaternion import matrix_to_quat, rigid_inverse
from pipeline.errors import CastError

PHENOTYPE_KEYS = ("gender", "age", "muscle", "weight", "height", "proportions")
#: Adult stature (mean, standard deviation) in metres for a male (gender 0) and a female (gender 1).
STATURE_M = {0.0: (1.77, 0.07), 1.0: (1.64, 0.065)}


def sanitize_joint_name(name: str) -> str:
    """Return ``name`` with ``.``, ``-`` and ``:`` replaced by ``_`` (valid in SdfPath joint tokens)."""
    return name.replace(".", "_").replace("-", "_").replace(":", "_")


def frozen_array(array, dtype):
    """Return a C-contiguous read-only copy of ``array`` as ``dtype``."""
    array = np.ascontiguousarray(array, dtype=dtype)
    array.flags.writeable = False
    return array


@dataclasses.dataclass(frozen=True, eq=False)
class BodyModel:
    """One character's body as read-only numpy arrays.

    Attributes
    ----------
    gender : float
        0 male, 1 female.
    seed : int
        Seed the phenotype was sampled from.
    phenotype : dict[str, float]
        anny phenotype parameters in [0, 1] (gender, age, muscle, weight, height, proportions).
    height_m : float
        Standing height at rest, metres (the rest soles are on z = 0).
    lift_m : float
        How far the body was raised from anny's frame: ours = anny's + (0, 0, lift_m).
    joint_names : tuple[str, ...]
        J original anny/mixamo joint names (``mixamorig:Hips``, ...), root first, parents before children.
    joint_tokens : tuple[str, ...]
        J sanitised names, valid as SdfPath elements (``mixamorig_Hips``).
    parents : (J,) int32
        Parent index per joint, -1 for the root.
    bind_transforms : (J, 4, 4) float64
        World (skeleton-space) rest transforms; also the bind pose. Column-vector convention.
    rest_local_transforms : (J, 4, 4) float64
        ``inv(bind[parent]) @ bind[joint]``; the root's is its bind transform.
    rest_local_rotations : (J, 4) float64
        Unit quaternions (w, x, y, z) of ``rest_local_transforms``.
    rest_local_translations : (J, 3) float64
        Translations of ``rest_local_transforms``, metres.
    rest_vertices : (V, 3) float32
        Body mesh at rest, metres.
    faces : (F, 3) int32
        Body triangles.
    skin_indices, skin_weights : (V, K) int32, (V, K) float32
        Joint influences per body vertex (weights sum to 1, zero-padded).
    proxy_vertices : (P, 3) float32
        Collision proxy at rest (369 vertices).
    proxy_faces : (G, 3) int32
    proxy_skin_indices, proxy_skin_weights : (P, Kp) int32, (P, Kp) float32
    marker_names : tuple[str, ...]
        The 67 SSM2 marker names in upstream order.
    marker_vertices : (67,) int32
        Body vertex index of each marker.
    face_regions : (F,) int8
        Index into ``REGION_NAMES`` per body triangle.
    """

    gender: float
    seed: int
    phenotype: dict
    height_m: float
    lift_m: float
    joint_names: tuple
    joint_tokens: tuple
    parents: np.ndarray
    bind_transforms: np.ndarray
    rest_local_transforms: np.ndarray
    rest_local_rotations: np.ndarray
    rest_local_translations: np.ndarray
    rest_vertices: np.ndarray
    faces: np.ndarray
    skin_indices: np.ndarray
    skin_weights: np.ndarray
    proxy_vertices: np.ndarray
    proxy_faces: np.ndarray
    proxy_skin_indices: np.ndarray
    proxy_skin_weights: np.ndarray
    marker_names: tuple
    marker_vertices: np.ndarray
    face_regions: np.ndarray

    @property
    def joint_count(self) -> int:
        """Return J, the number of joints."""
        return len(self.joint_names)

    @property
    def joint_paths(self) -> tuple:
        """Return the UsdSkel joint paths (``mixamorig_Hips/mixamorig_Spine/...``), one per joint."""
        paths = []
        for token, parent in zip(self.joint_tokens, self.parents):
            paths.append(token if parent < 0 else f"{paths[parent]}/{token}")
        return tuple(paths)

    def joint_index(self, name: str) -> int:
        """Return the index of a joint given its original, sanitised or short (``LeftFoot``) name."""
        for names in (self.joint_names, self.joint_tokens):
            if name in names:
                return names.index(name)
        short = [n.split(":")[-1] for n in self.joint_names]
        if name in short:
            return short.index(name)
        raise CastError(f"no joint named {name!r}", where="body")

    @property
    def marker_rest_positions(self) -> np.ndarray:
        """Return the 67 markers at rest, (67, 3) float32 metres."""
        return self.rest_vertices[self.marker_vertices]


def sample_phenotype(gender: float, seed: int, params: dict | None = None) -> dict:
    """Return plausible adult anny phenotype parameters for a character.

    ``height`` here is still a target stature in metres under the key
    ``stature_m``; :func:`build_body` turns it into anny's ``height`` parameter.

    Parameters
    ----------
    gender : float
        0 male .. 1 female.
    seed : int
        Seed of the draws (``numpy.random.default_rng``).
    params : dict, optional
        Overrides: any of ``PHENOTYPE_KEYS`` (anny units, [0, 1]) or ``stature_m``.
    """
    params = dict(params or {})
    unknown = set(params) - set(PHENOTYPE_KEYS) - {"stature_m"}
    if unknown:
        raise CastError(f"unknown body parameters {sorted(unknown)}; use {list(PHENOTYPE_KEYS) + ['stature_m']}", where="body")
    rng = np.random.default_rng([int(seed), int(round(gender * 1000))])
    mean = (1 - gender) * STATURE_M[0.0][0] + gender * STATURE_M[1.0][0]
    sigma = (1 - gender) * STATURE_M[0.0][1] + gender * STATURE_M[1.0][1]
    drawn = {
        "gender": float(gender),
        "age": float(rng.uniform(0.64, 0.85)),
        "muscle": float(np.clip(rng.normal(0.5, 0.12), 0.25, 0.8)),
        "weight": float(np.clip(rng.normal(0.5, 0.13), 0.25, 0.85)),
        "proportions": float(rng.uniform(0.3, 0.7)),
        "stature_m": float(np.clip(rng.normal(mean, sigma), mean - 1.5 * sigma, mean + 1.5 * sigma)),
    }
    drawn.update({key: float(value) for key, value in params.items()})
    for key in PHENOTYPE_KEYS:
        if key in drawn and not 0.0 <= drawn[key] <= 1.0:
            raise CastError(f"body parameter {key}={drawn[key]} is outside [0, 1]", where="body")
    return drawn


def _rest_model(topology: str, phenotype: dict):
    import torch

    model = load_anny(topology)
    with torch.no_grad():
        out = model(phenotype_kwargs={k: torch.tensor([v], dtype=model.dtype) for k, v in phenotype.items()})
    return model, out


def _stature(phenotype: dict) -> float:
    import torch

    model = load_anny(BODY_TOPOLOGY)
    with torch.no_grad():
        coeffs = model._parse_parameter_kwargs(phenotype, model.phenotype_labels, 0.5, "phenotype_kwargs")
        blend = model._get_phenotype_blendshape_coefficients(
            coeffs, model._parse_parameter_kwargs(None, model.local_change_labels, 0.0, ""),
            model._parse_parameter_kwargs(None, model.facial_action_labels, 0.0, ""),
        )
        z = model.get_rest_vertices(blend)[0, :, 2]
    return float(z.max() - z.min())


def _height_parameter(phenotype: dict, stature_m: float) -> float:
    # Stature grows monotonically with anny's height parameter: bisect.
    low, high = 0.0, 1.0
    for _ in range(14):
        middle = 0.5 * (low + high)
        if _stature({**phenotype, "height": middle}) < stature_m:
            low = middle
        else:
            high = middle
    return round(0.5 * (low + high), 4)


def _trimmed_skin(indices, weights):
    indices = np.asarray(indices, dtype=np.int32)
    weights = np.asarray(weights, dtype=np.float64)
    order = np.argsort(-weights, axis=1, kind="stable")
    indices = np.take_along_axis(indices, order, axis=1)
    weights = np.take_along_axis(weights, order, axis=1)
    keep = max(int((weights > 0).sum(axis=1).max()), 1)
    indices, weights = indices[:, :keep], weights[:, :keep]
    indices = np.where(weights > 0, indices, 0)
    weights = weights / weights.sum(axis=1, keepdims=True)
    return indices, weights.astype(np.float32)


@functools.lru_cache(maxsize=32)
def _build_body_cached(gender: float, seed: int, params_json: str) -> BodyModel:
    """Return the body from this process's cache, else the disk cache, else built from anny."""
    from pipeline.body.disk_cache import body_key, load_body, save_body

    key = body_key(gender, seed, params_json)
    body = load_body(key, BodyModel)
    if body is None:
        body = _build_body(gender, seed, params_json)
        try:
            save_body(key, body)
        except OSError:
            pass  # a read-only cache only costs the next process the build
    return body


def _build_body(gender: float, seed: int, params_json: str) -> BodyModel:
    from pipeline.body.markers import MARKER_NAMES, marker_vertex_ids
    from pipeline.body.regions import face_regions

    drawn = sample_phenotype(gender, seed, json.loads(params_json))
    stature_m = drawn.pop("stature_m")
    if "height" not in drawn:
        drawn["height"] = _height_parameter(drawn, stature_m)
    phenotype = {key: drawn[key] for key in PHENOTYPE_KEYS}

    model, out = _rest_model(BODY_TOPOLOGY, phenotype)
    proxy_model, proxy_out = _rest_model(PROXY_TOPOLOGY, phenotype)
    if list(proxy_model.bone_labels) != list(model.bone_labels):
        raise CastError("anny's proxy rig differs from the body rig", where="anny")

    names = tuple(model.bone_labels)
    parents = np.array(model.bone_parents, dtype=np.int32)
    parents[0] = -1
    # anny's origin is near the pelvis; lift the body so its lowest rest vertex is on z = 0.
    lift = np.array([0.0, 0.0, -float(out["rest_vertices"][0, :, 2].min())])
    bind = out["rest_bone_poses"][0].numpy().astype(np.float64)
    bind[:, :3, 3] += lift
    local = bind.copy()
    local[1:] = rigid_inverse(bind[parents[1:]]) @ bind[1:]
    vertices = (out["rest_vertices"][0].numpy() + lift).astype(np.float32)
    faces = model.get_triangular_faces().numpy().astype(np.int32)
    skin_indices, skin_weights = _trimmed_skin(model.vertex_bone_indices.numpy(), model.vertex_bone_weights.numpy())
    proxy_indices, proxy_weights = _trimmed_skin(proxy_model.vertex_bone_indices.numpy(), proxy_model.vertex_bone_weights.numpy())
    proxy_faces = proxy_model.get_triangular_faces().numpy().astype(np.int32)
    joint_positions = bind[:, :3, 3]
    short_names = [n.split(":")[-1] for n in names]
    markers = marker_vertex_ids(vertices, skin_indices, skin_weights, joint_positions, short_names)
    regions = face_regions(vertices, faces, skin_indices, skin_weights, joint_positions, short_names, seed)

    return BodyModel(
        gender=float(gender),
        seed=int(seed),
        phenotype=phenotype,
        height_m=float(vertices[:, 2].max()),
        lift_m=float(lift[2]),
        joint_names=names,
        joint_tokens=tuple(sanitize_joint_name(n) for n in names),
        parents=frozen_array(parents, np.int32),
        bind_transforms=frozen_array(bind, np.float64),
        rest_local_transforms=frozen_array(local, np.float64),
        rest_local_rotations=frozen_array(matrix_to_quat(local[:, :3, :3]), np.float64),
        rest_local_translations=frozen_array(local[:, :3, 3], np.float64),
        rest_vertices=frozen_array(vertices, np.float32),
        faces=frozen_array(faces, np.int32),
        skin_indices=frozen_array(skin_indices, np.int32),
        skin_weights=frozen_array(skin_weights, np.float32),
        proxy_vertices=frozen_array(proxy_out["rest_vertices"][0].numpy() + lift, np.float32),
        proxy_faces=frozen_array(proxy_faces, np.int32),
        proxy_skin_indices=frozen_array(proxy_indices, np.int32),
        proxy_skin_weights=frozen_array(proxy_weights, np.float32),
        marker_names=tuple(MARKER_NAMES),
        marker_vertices=frozen_array(markers, np.int32),
        face_regions=frozen_array(regions, np.int8),
    )


def build_body(gender: float, seed: int, params: dict | None = None) -> BodyModel:
    """Return the body of a plausible adult, sampled around sensible values from ``seed``.

    Parameters
    ----------
    gender : float
        0 male .. 1 female (anny's gender phenotype).
    seed : int
        Seed of the phenotype draws; different seeds give visibly different bodies.
    params : dict, optional
        Overrides of the draws: ``gender``, ``age``, ``muscle``, ``weight``,
        ``height``, ``proportions`` (anny units in [0, 1]) or ``stature_m`` (metres).

    Returns
    -------
    BodyModel
        Cached: the same arguments return the same object.
    """
    if not 0.0 <= float(gender) <= 1.0:
        raise CastError(f"gender {gender} is outside [0, 1] (0 male, 1 female)", where="body")
    return _build_body_cached(float(gender), int(seed), json.dumps(params or {}, sort_keys=True))
