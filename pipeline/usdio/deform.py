"""Skinned meshes of a composed stage posed in one sparse product per skeleton and frame.

The renderer's per-mesh path (``UsdSkel.SkinningQuery.ComputeSkinnedPoints``, once for the body,
once for each garment, each recomputing the skeleton's transforms) costs ~60 ms per dressed
character and frame. Here the skinning transforms come from UsdSkel once per skeleton and
frame (so interpolation, joint order and animation composition are UsdSkel's own), and every
mesh bound to that skeleton is posed by one sparse matrix product of precomputed weighted
rest points: ``posed = A @ M`` with ``A[v, 4j:4j+4] = w_vj * (geomBind @ p_v, 1)`` and ``M`` the
stacked 3x4 skinning transforms. Linear blend skinning as UsdSkel's, in float64.

Meshes UsdSkel would skin differently (dual-quaternion skinning, blend shapes, time-varying
rest points) are left to the caller: :meth:`SkinnedStage.__call__` returns None for them.
"""
from __future__ import annotations

import numpy as np
from pxr import Usd, UsdGeom, UsdSkel
from scipy import sparse


def skel_bindings(stage: Usd.Stage):
    """Yield ``(SkelRoot prim, SkeletonQuery, [SkinningQuery, ...])`` for every skeleton binding of the stage."""
    cache = UsdSkel.Cache()
    for prim in stage.Traverse():
        if not prim.IsA(UsdSkel.Root):
            continue
        root = UsdSkel.Root(prim)
        cache.Populate(root, Usd.PrimDefaultPredicate)
        for binding in cache.ComputeSkelBindings(root, Usd.PrimDefaultPredicate):
            yield prim, cache.GetSkelQuery(binding.GetSkeleton()), list(binding.GetSkinningTargets())


class _Skeleton:
    """One skeleton's query and the sparse weighted rest points of every mesh it skins."""

    def __init__(self, skeleton_query, targets):
        self.query = skeleton_query
        self.prim = skeleton_query.GetSkeleton().GetPrim()
        joints = len(skeleton_query.GetJointOrder())
        rows, columns, values, self.slices = [], [], [], {}
        start = 0
        for path, skinning_query, points in targets:
            indices, weights = skinning_query.ComputeJointInfluences()
            size = skinning_query.GetNumInfluencesPerComponent()
            indices = np.asarray(indices, dtype=np.int64).reshape(-1, size)
            weights = np.asarray(weights, dtype=np.float64).reshape(-1, size)
            if skinning_query.IsRigidlyDeformed():
                indices = np.repeat(indices, len(points), axis=0)
                weights = np.repeat(weights, len(points), axis=0)
            mapper = skinning_query.GetJointMapper()
            if mapper is not None and not mapper.IsNull() and not mapper.IsIdentity():
                order = [str(j) for j in skeleton_query.GetJointOrder()]
                own = [str(j) for j in skinning_query.GetJointOrder()]
                indices = np.array([order.index(j) for j in own], dtype=np.int64)[indices]
            bind = np.asarray(skinning_query.GetGeomBindTransform(), dtype=np.float64).T
            rest = points @ bind[:3, :3].T + bind[:3, 3]
            homogeneous = np.c_[rest, np.ones(len(rest))]
            count, width = indices.shape
            vertex = np.repeat(np.arange(start, start + count), width * 4)
            column = (4 * indices[..., None] + np.arange(4)).reshape(-1)
            value = (weights[..., None] * homogeneous[:, None, :]).reshape(-1)
            rows.append(vertex)
            columns.append(column)
            values.append(value)
            self.slices[path] = slice(start, start + count)
            start += count
        self.matrix = sparse.csr_matrix((np.concatenate(values), (np.concatenate(rows), np.concatenate(columns))),
                                        shape=(start, 4 * joints))
        # Influence lists are padded with zero weights; those entries cost products and add nothing.
        self.matrix.eliminate_zeros()
        self.joints = joints

    def pose(self, time: Usd.TimeCode) -> np.ndarray | None:
        """Return every skinned point of this skeleton in world space at ``time``, (n, 3) float32."""
        transforms = self.query.ComputeSkinningTransforms(time)
        if transforms is None or len(transforms) != self.joints:
            return None
        # USD matrices are row-vector: rows 0-2 are the basis, row 3 the translation: (J, 4, 3) stacks as M.
        stacked = np.asarray(transforms, dtype=np.float64)[:, :, :3].reshape(4 * self.joints, 3)
        posed = self.matrix @ stacked
        world = np.asarray(UsdGeom.Xformable(self.prim).ComputeLocalToWorldTransform(time), dtype=np.float64)
        return (posed @ world[:3, :3] + world[3, :3]).astype(np.float32)


class SkinnedStage:
    """``deform(prim_path, time)``: posed world points of a skinned mesh, or None (see module doc).

    Parameters
    ----------
    stage : Usd.Stage
        The composed shot.

    Calls for several meshes of one skeleton at one time share one product (the last time is cached).
    """

    def __init__(self, stage: Usd.Stage):
        self.skeletons: list[_Skeleton] = []
        self.owner: dict[str, int] = {}
        self._posed: dict[int, tuple[float, np.ndarray]] = {}
        for _, skeleton_query, skinning_queries in skel_bindings(stage):
            targets = []
            for skinning_query in skinning_queries:
                points_attribute = UsdGeom.PointBased(skinning_query.GetPrim()).GetPointsAttr()
                if (not skinning_query.HasJointInfluences() or skinning_query.HasBlendShapes()
                        or skinning_query.GetSkinningMethod() != UsdSkel.Tokens.classicLinear
                        or points_attribute.ValueMightBeTimeVarying()):
                    continue
                points = np.asarray(points_attribute.Get(), dtype=np.float64)
                targets.append((str(skinning_query.GetPrim().GetPath()), skinning_query, points))
            if targets:
                self.skeletons.append(_Skeleton(skeleton_query, targets))
                for path, _, _ in targets:
                    self.owner[path] = len(self.skeletons) - 1

    def __call__(self, prim_path: str, time: float) -> np.ndarray | None:
        """Return the mesh's posed world points (n, 3) float32, metres, or None when it is not handled here."""
        index = self.owner.get(prim_path)
        if index is None:
            return None
        cached = self._posed.get(index)
        if cached is None or cached[0] != time:
            posed = self.skeletons[index].pose(Usd.TimeCode(time))
            if posed is None:
                return None
            cached = self._posed[index] = (time, posed)
        return cached[1][self.skeletons[index].slices[prim_path]]
