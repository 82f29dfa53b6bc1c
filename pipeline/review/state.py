"""What the review page shows, read from a shot's layers and files; nothing is written to them.

Muting follows usdview: ``Usd.Stage.MuteLayer`` on a stage opened for one request and
dropped after it, so the shot on disk never changes. Muting a module's layer mutes the
sublayers it records too (motion's per-character timelines, camera's tracks): the graph
stacks those in the shot's root layer beside the module's own, so muting the layer alone
would leave their animation in place.
"""
from __future__ import annotations

import hashlib
import json
import os
import re
import threading
from pathlib import Path

from pxr import Usd

from pipeline.errors import ReviewError, ShotError
from pipeline.graph import layer_rows, read_record
from pipeline.modules import registry
from pipeline.review.changes import layer_changes
from pipeline.shot import Shot
from pipeline.usdio.atomic import file_sha256


def cache_root() -> Path:
    """Return the GLB cache folder: ``$XDG_CACHE_HOME/crafter-stage/review`` (default ``~/.cache``)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "crafter-stage" / "review"


class ShotState:
    """One shot under review: its layer stack, and stages composed with chosen layers muted.

    Parameters
    ----------
    shot_path : Path
        The shot's root layer.
    """

    def __init__(self, shot_path: Path):
        self.shot = Shot(shot_path)
        self._glb_lock = threading.Lock()
        self._metrics = None
        self._timelines: dict[str, dict] = {}
        self._render_lock = threading.Lock()

    def layers(self) -> list[dict]:
        """Return the layer rows of ``crafter-stage layers --json`` plus ``name`` (the file
        name the page mutes by), strongest first; raise ShotError if the shot never built."""
        rows = layer_rows(self.shot, registry())
        if not rows:
            raise ShotError(f"has no generated layers under {self.shot.layers_dir.name}/: "
                            f"run `crafter-stage build {self.shot.path}`", str(self.shot.path))
        for row in rows:
            row["name"] = Path(row["path"]).name
        return rows

    def muted_paths(self, muted: list[str]) -> list[Path]:
        """Return the layer files named by ``muted`` (file names such as ``collision.usda``)."""
        by_name = {row["name"]: Path(row["path"]) for row in self.layers()}
        unknown = [name for name in muted if name not in by_name]
        if unknown:
            raise ReviewError(f"no layer {', '.join(unknown)} in the stack (layers: {', '.join(by_name)})",
                              str(self.shot.path))
        return [by_name[name] for name in muted]

    def stage(self, muted: list[str]) -> Usd.Stage:
        """Return the composed shot with ``muted`` layers and their recorded sublayers muted
        (a fresh stage, never saved)."""
        stage = Usd.Stage.Open(str(self.shot.path))
        for path in self.muted_paths(muted):
            sublayers = (read_record(path) or {}).get("sublayers", [])
            for layer in [path, *(self.shot.layers_dir / relative for relative in sublayers)]:
                stage.MuteLayer(str(layer.resolve()))
        return stage

    def state_hash(self, muted: list[str]) -> str:
        """Return the SHA-256 (hex) of the root layer and every unmuted layer's bytes: the GLB cache key."""
        muted_set = set(self.muted_paths(muted))
        record = {"root": file_sha256(self.shot.path),
                  "layers": [(row["name"], row["inputs_hash"], file_sha256(Path(row["path"])))
                             for row in self.layers() if Path(row["path"]) not in muted_set]}
        return hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()

    def orders(self, muted: list[str]) -> dict:
        """Return the orders document (``read_orders``) of the muted stage, each row with its
        ``line`` (as ``crafter-stage orders`` prints it), plus ``sentences`` linking the plot's
        sentences to orders, ``layer_frames`` (:func:`layer_frames`), ``frames`` [first, last]
        and ``fps``."""
        from pipeline.cli import describe_order
        from pipeline.plot.module import read_orders

        stage = self.stage(muted)
        document = read_orders(stage)
        for rows in document["characters"].values():
            for row in rows:
                row["line"] = describe_order(row, self.shot.params.pad)
        document["sentences"] = link_sentences(document["plot"] or "", document["characters"])
        document["layer_frames"] = layer_frames(stage)
        document["frames"] = [stage.GetStartTimeCode(), stage.GetEndTimeCode()]
        document["fps"] = stage.GetTimeCodesPerSecond()
        document["muted"] = list(muted)
        return document

    def metrics(self) -> dict:
        """Return ``crafter-stage check --json`` of the whole shot (all layers), computed once."""
        from pipeline.check import check_shot

        if self._metrics is None:
            self._metrics = check_shot(self.shot).to_json()
        return self._metrics

    def timeline(self, muted: list[str]) -> dict:
        """Return the metric timeline (:func:`pipeline.metrics.timeline.shot_timeline`) of the
        muted stage, computed once per layer state; ``{"error": ...}`` before motion is built."""
        from pipeline.metrics.timeline import shot_timeline
        from pipeline.plot.module import read_orders

        key = self.state_hash(muted)
        if key not in self._timelines:
            stage = self.stage(muted)
            self._timelines[key] = shot_timeline(stage, read_orders(stage)["characters"])
        return self._timelines[key]

    def changes(self, muted: list[str]) -> dict:
        """Return what the muting changes on the composed shot, and what each muted layer did.

        Returns
        -------
        dict
            ``changes``: :func:`layer_changes` rows of the muted stage against all layers;
            ``own``: {layer name: rows of that layer's own contribution, i.e. the stack with
            every stronger layer muted, with and without it}.
        """
        from pipeline.plot.module import read_orders

        names = [row["name"] for row in self.layers()]
        full, current = self.stage([]), self.stage(muted)
        document = {"changes": layer_changes(full, current, read_orders(full), read_orders(current)),
                    "own": {}}
        for name in muted:
            stronger = names[:names.index(name)]
            above, without = self.stage(stronger), self.stage(stronger + [name])
            document["own"][name] = layer_changes(above, without, read_orders(above), read_orders(without))
        return document

    def renders(self) -> dict:
        """Return the render root and which of its MP4 and contact sheet exist (paths relative to it)."""
        from pipeline.render.job import default_render_dir

        root = default_render_dir(self.shot.path)
        found = {kind: name for kind, name in (("mp4", f"{self.shot.name}.mp4"),
                                               ("contact_sheet", f"{self.shot.name}.contact.png"))
                 if (root / name).is_file()}
        return {"root": str(root), **found}

    def still(self, muted: list[str], frame: float) -> Path:
        """Return a PNG of ``frame`` of the muted stage at the preview preset with the live camera,
        rendered the first time this layer state and frame are asked for (cached beside the GLBs)."""
        from pipeline.render.image import write_png
        from pipeline.render.job import render_still

        stage = self.stage(muted)
        first, last = stage.GetStartTimeCode(), stage.GetEndTimeCode()
        if not first <= frame <= last:
            raise ReviewError(f"frame {frame:g} is outside the shot's frames {first:g}-{last:g}", str(self.shot.path))
        path = cache_root() / "stills" / f"{self.state_hash(muted)}-{frame:g}.png"
        with self._render_lock:
            if not path.is_file():
                pixels, _ = render_still(stage, int(round(frame)))
                path.parent.mkdir(parents=True, exist_ok=True)
                write_png(path, pixels)
        return path

    def glb(self, muted: list[str]) -> Path:
        """Return the GLB of the muted stage (characters, room and cameras), exporting it
        through Blender the first time this layer state is asked for."""
        from pipeline.exchange.export import export_shot

        path = cache_root() / f"{self.state_hash(muted)}.glb"
        with self._glb_lock:
            if not path.is_file():
                path.parent.mkdir(parents=True, exist_ok=True)
                export_shot(self.shot.path, "glb", to=path, with_scene=True, stage=self.stage(muted))
        return path


def layer_frames(stage: Usd.Stage) -> list[dict]:
    """Return what the augment and camera layers did, and at which frames, in the composed stage.

    Sync's seams (``crafter:sync`` on /Shot/Orders), collision's per-pair report
    (``crafter:collisions``, colliding frames before and after; no single frame) and the
    camera's cuts (``crafter:shots`` on /Shot/Cameras). A muted layer's rows are absent.

    Returns
    -------
    list of dict
        ``layer``, ``frame`` (int, or None for a whole-shot record), ``text``; by frame.
    """
    from pipeline.augment.timeline import read_json_lines

    rows = []
    orders = stage.GetPrimAtPath("/Shot/Orders")
    for seam in read_json_lines(orders, "crafter:sync"):
        rows.append({"layer": "sync", "frame": seam["frame"],
                     "text": f"{seam['character']} {seam['kind']} (ratio {seam.get('ratio', 0):.2f})"})
    for record in read_json_lines(orders, "crafter:collisions"):
        before, after = record.get("before", {}), record.get("after", {})
        rows.append({"layer": "collision", "frame": None,
                     "text": f"{record.get('pair', record.get('kind'))}: colliding frames "
                             f"{before.get('colliding_frames')} -> {after.get('colliding_frames')}"})
    cameras = stage.GetPrimAtPath("/Shot/Cameras")
    shots = cameras.GetAttribute("crafter:shots").Get() if cameras and cameras.GetAttribute("crafter:shots") else []
    for entry in shots or []:
        span, _, camera = entry.partition(":")
        rows.append({"layer": "camera", "frame": int(span.split("-")[0]), "text": f"cut to {camera}"})
    return sorted(rows, key=lambda row: (row["frame"] is not None, row["frame"] or 0, row["layer"]))


def link_sentences(plot: str, characters: dict[str, list[dict]]) -> list[dict]:
    """Return the plot's sentences, each with the orders it most likely produced.

    The orders do not record their sentence, so this is recovered: an order belongs to the
    first sentence (not before its character's previous order's) that names the character
    (or says "they" after naming it) and mentions the order's target, partner or action
    word. Orders no sentence matches stay unlinked.

    Returns
    -------
    list of dict
        ``text`` and ``orders``: [[character, order index], ...].
    """
    sentences = [s.strip() for s in re.split(r"(?<=[.!?])\s+", plot) if s.strip()]
    words = [set(re.findall(r"[a-z_]+", s.lower())) for s in sentences]
    linked = [{"text": text, "orders": []} for text in sentences]
    for name, rows in characters.items():
        mentioned = [name.lower() in w for w in words]
        speaker = [mentioned[i] or ("they" in w and any(mentioned[:i + 1])) for i, w in enumerate(words)]
        earliest = 0
        for index, row in enumerate(rows):
            keys = {k.lower() for k in (row.get("target"), row.get("partner"), row.get("action"), row["kind"]) if k}
            for i in range(earliest, len(sentences)):
                if speaker[i] and any(key in words[i] or any(w.startswith(key) for w in words[i]) for key in keys):
                    linked[i]["orders"].append([name, index])
                    earliest = i
                    break
    return linked
