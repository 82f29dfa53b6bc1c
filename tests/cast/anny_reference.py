"""anny's own forward pass, as the reference for skinning tests."""

import numpy as np

from pipeline.body.anny_source import BODY_TOPOLOGY, load_anny


def anny_posed(body, frames, seed):
    """Return anny's posed (vertices (T, V, 3), bone world poses (T, J, 4, 4)) for random deltas, in our frame."""
    import roma
    import torch

    model = load_anny(BODY_TOPOLOGY)
    rng = np.random.default_rng(seed)
    rotation_vectors = rng.normal(0.0, 0.35, (frames, body.joint_count, 3))
    rotation_vectors[:, 0] = [0.0, 0.0, 1.0] * rng.uniform(-np.pi, np.pi, (frames, 1))
    deltas = torch.eye(4, dtype=torch.float64).repeat(frames, body.joint_count, 1, 1)
    deltas[..., :3, :3] = roma.rotvec_to_rotmat(torch.tensor(rotation_vectors))
    deltas[:, 0, :3, 3] = torch.tensor(rng.normal(0.0, 1.0, (frames, 3)))
    with torch.no_grad():
        out = model(pose_parameters=deltas, phenotype_kwargs={k: torch.tensor([v], dtype=torch.float64) for k, v in body.phenotype.items()})
    lift = np.array([0.0, 0.0, body.lift_m])
    world = out["bone_poses"].numpy().copy()
    world[..., :3, 3] += lift
    return out["vertices"].numpy() + lift, world
