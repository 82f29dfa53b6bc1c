"""Contact sheets: a grid of frames seen from above and from the side, with the scene's
obstacles and the 67 markers drawn (``crafter-stage check --sheet PNG``). matplotlib is
imported lazily."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pipeline.body.kinematics import forward_kinematics
from pipeline.body.skinning import skin
from pipeline.usdio.atomic import write_bytes

COLOURS = ("tab:blue", "tab:red", "tab:green", "tab:purple")
_SKIP_LABELS = {"floor", "ceiling"}


def _bones(body):
    keep = [j for j, name in enumerate(body.joint_names) if j > 0 and not (
        "Hand" in name and not name.endswith("Hand"))]
    return [(body.parents[j], j) for j in keep]


def _obstacles(ax, scene, axis=None, around=None, radius=1.6):
    """Draw object boxes from above (``axis`` None) or projected on horizontal ``axis`` (2,) against z."""
    from matplotlib.patches import Rectangle

    for obj in scene.objects:
        if obj.label in _SKIP_LABELS:
            continue
        low, high = obj.bounds
        if around is not None and (np.any(low[:2] > around + radius) or np.any(high[:2] < around - radius)):
            continue
        if axis is None:
            corner, width, height = (low[0], low[1]), high[0] - low[0], high[1] - low[1]
        else:
            corners = np.array([[x, y] for x in (low[0], high[0]) for y in (low[1], high[1])]) @ axis
            corner, width, height = (corners.min(), low[2]), np.ptp(corners), high[2] - low[2]
        ax.add_patch(Rectangle(corner, width, height, facecolor="0.85", edgecolor="0.5", lw=0.6))


def _view_axis(body, world):
    """Return the horizontal direction each frame's side view runs along, (T, 2): the body's
    facing, or its head-to-feet axis when it lies (facing up)."""
    relative = world[:, 0, :3, :3] @ body.bind_transforms[0, :3, :3].T
    forward = (relative @ np.array([0.0, -1.0, 0.0]))[:, :2]
    up = (relative @ np.array([0.0, 0.0, 1.0]))[:, :2]
    lying = np.linalg.norm(forward, axis=1) < 0.3
    axis = np.where(lying[:, None], up, forward)
    return axis / np.maximum(np.linalg.norm(axis, axis=1, keepdims=True), 1e-9)


def contact_sheet(motions: dict, bodies: dict, scene, path: Path, columns: int = 8, title: str = "") -> Path:
    """Write a PNG contact sheet of every character's motion and return its path.

    Row 1: the room from above with each character's root trail, and per sampled frame a
    top view of the markers with the obstacles nearby. Row 2: the same frames from the
    side of the first character (its facing direction runs left to right), obstacles
    projected as boxes, skeleton and markers.

    Parameters
    ----------
    motions : dict of str to Motion
    bodies : dict of str to BodyModel
    scene : SceneGrid
    path : Path
        PNG to write (atomically).
    columns : int
        Sampled frames per row.
    """
    import io

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = sorted(motions)
    posed = {}
    for name in names:
        world = forward_kinematics(bodies[name], motions[name].joint_rotations, motions[name].root_translation)
        posed[name] = (world[..., :3, 3], skin(bodies[name], world, "markers"), _view_axis(bodies[name], world))
    frames = max(motions[n].frames for n in names)
    samples = np.linspace(0, frames - 1, columns).round().astype(int)
    figure, axes = plt.subplots(2, columns + 1, figsize=(2.3 * (columns + 1), 5.4),
                                gridspec_kw={"width_ratios": [2.2] + [1] * columns})
    overview = axes[0, 0]
    _obstacles(overview, scene)
    for k, name in enumerate(names):
        joints = posed[name][0]
        overview.plot(joints[:, 0, 0], joints[:, 0, 1], color=COLOURS[k % 4], lw=1, label=name)
        overview.scatter(joints[samples.clip(max=len(joints) - 1), 0, 0], joints[samples.clip(max=len(joints) - 1), 0, 1],
                         color=COLOURS[k % 4], s=8)
    overview.set_aspect("equal")
    overview.autoscale()
    overview.legend(fontsize=6, loc="upper right")
    overview.set_title(title or "top view, root trails", fontsize=8)
    axes[1, 0].axis("off")
    for column, frame in enumerate(samples, start=1):
        top, side = axes[0, column], axes[1, column]
        lead = names[0]
        lead_frame = min(frame, len(posed[lead][0]) - 1)
        centre = posed[lead][0][lead_frame, 0, :2]
        axis = posed[lead][2][lead_frame]
        along = float(centre @ axis)
        _obstacles(top, scene, None, centre)
        _obstacles(side, scene, axis, centre)
        for k, name in enumerate(names):
            joints, markers, _ = posed[name]
            f = min(frame, len(joints) - 1)
            for parent, child in _bones(bodies[name]):
                pair = joints[f, [parent, child]]
                top.plot(pair[:, 0], pair[:, 1], color=COLOURS[k % 4], lw=0.8)
                side.plot(pair[:, :2] @ axis, pair[:, 2], color=COLOURS[k % 4], lw=0.8)
            top.scatter(markers[f, :, 0], markers[f, :, 1], s=1.5, color="k")
            side.scatter(markers[f, :, :2] @ axis, markers[f, :, 2], s=1.5, color="k")
        top.set_xlim(centre[0] - 1.2, centre[0] + 1.2)
        top.set_ylim(centre[1] - 1.2, centre[1] + 1.2)
        side.set_xlim(along - 1.2, along + 1.2)
        side.set_ylim(-0.05, 2.0)
        side.axhline(0.0, color="0.4", lw=0.6)
        top.set_title(f"frame {frame}", fontsize=7)
        for ax in (top, side):
            ax.set_aspect("equal")
            ax.tick_params(labelsize=5)
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=90, metadata={"Software": None})
    plt.close(figure)
    return write_bytes(Path(path), buffer.getvalue())


#: Light direction of the shaded proxy meshes (world, unnormalised).
_LIGHT = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])


def draw_meshes(ax, meshes, centre, axis, view: str = "side") -> None:
    """Draw shaded triangle meshes on ``ax``, seen from the side (``axis`` left to right, z up) or from above.

    Parameters
    ----------
    ax : matplotlib Axes
    meshes : list of ((F, 3, 3) float, (3,) float)
        Triangles in world metres and the mesh's RGB colour.
    centre : (2,) float
        World xy drawn at the panel's origin, metres.
    axis : (2,) float
        Unit horizontal direction drawn left to right; the viewer of a side view stands on the
        side 90° clockwise of it (on ``-depth``), so nearer triangles are drawn last.
    view : {"side", "top"}
    """
    from matplotlib.collections import PolyCollection

    axis = np.asarray(axis, dtype=np.float64)
    depth_axis = np.array([-axis[1], axis[0]])
    polys, colours, keys = [], [], []
    for triangles, rgb in meshes:
        triangles = np.asarray(triangles, dtype=np.float64)
        relative = triangles[..., :2] - centre
        u, d = relative @ axis, relative @ depth_axis
        normal = np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0])
        normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-12)
        light = 0.45 + 0.55 * np.abs(normal @ _LIGHT)
        colours += [tuple(np.clip(np.array(rgb) * value, 0, 1)) for value in light]
        if view == "side":
            polys += list(np.stack([u, triangles[..., 2]], axis=-1))
            keys += list(-d.mean(axis=1))
        else:
            polys += list(np.stack([u, d], axis=-1))
            keys += list(triangles[..., 2].mean(axis=1))
    order = np.argsort(np.asarray(keys))
    ax.add_collection(PolyCollection([polys[i] for i in order], facecolors=[colours[i] for i in order],
                                     edgecolors="none"))


def clip_sheet(rows, path: Path, columns: int = 6, title: str = "", dpi: int = 60) -> Path:
    """Write a PNG with one row per single-person clip: sampled frames from the front and from the side.

    Parameters
    ----------
    rows : list of (str, BodyModel, Motion, frames or None)
        Row label, the body, its clip and the frames to draw (None: ``columns`` evenly spaced);
        each row is seen along the body's facing at its last frame.
    path : Path
        PNG to write (atomically).
    columns : int
        Sampled frames per row (each drawn twice: front, then side).
    dpi : int
    """
    import io

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(len(rows), 2 * columns, figsize=(1.05 * 2 * columns, 1.75 * len(rows)), squeeze=False)
    for row, (label, body, motion, frames) in enumerate(rows):
        world = forward_kinematics(body, motion.joint_rotations, motion.root_translation)
        proxy = skin(body, world, "proxy").astype(np.float64)
        forward = _view_axis(body, world)[-1]
        left = np.array([-forward[1], forward[0]])
        samples = (np.linspace(0, motion.frames - 1, columns).round().astype(int) if frames is None
                   else np.asarray(frames)[:columns])
        for column, frame in enumerate(samples):
            # Each panel follows the body (a walking clip stays in view).
            centre = motion.root_translation[frame, :2].astype(np.float64)
            meshes = [(proxy[frame][body.proxy_faces], (0.2, 0.45, 0.85))]
            # Front: the body's left drawn on the right, as a camera facing it sees it; side: facing right.
            for ax, axis in ((axes[row, 2 * column], left), (axes[row, 2 * column + 1], forward)):
                draw_meshes(ax, meshes, centre, axis, "side")
                ax.set_xlim(-0.75, 0.75), ax.set_ylim(-0.05, 2.0)
                ax.axhline(0.0, color="0.4", lw=0.6)
                ax.set_aspect("equal")
                ax.set_xticks([]), ax.set_yticks([])
            axes[row, 2 * column].set_title(f"{frame}", fontsize=6)
        axes[row, 0].set_ylabel(label, fontsize=8)
    # The title in a 0.35 in strip at the top, whatever the number of rows.
    figure.suptitle(title, fontsize=9, y=1.0 - 0.12 / figure.get_figheight(), va="top")
    figure.tight_layout(rect=(0.0, 0.0, 1.0, 1.0 - 0.35 / figure.get_figheight()))
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, metadata={"Software": None})
    plt.close(figure)
    return write_bytes(Path(path), buffer.getvalue())
