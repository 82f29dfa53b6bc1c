"""Where bodies rest (issue 14 §3, §5): the SDF's surface lies on a mesh's visible top, and the
independent occupancy count does not read the air over a seat as inside.

A bed is a mattress with a duvet a few centimetres over it, in one mesh: both surfaces fall in
one 5 cm cell. The SDF takes each surface cell's point from its outermost layer of samples; the
mean of all samples put bed1's top 2.7 cm low (median), and bodies rested inside the duvet.
"""
import numpy as np
import trimesh

import pipeline.scene.sdf as sdf_module
from pipeline.scene import occupancy as occupancy_module
from pipeline.scene.occupancy import bake_object_occupancy
from pipeline.scene.sdf import bake_sdf

from bench.scenarios.rooms import as_meshes, box

BOUNDS = np.array([[-1.2, -1.2, -0.2], [1.2, 1.2, 1.2]])
#: A 0.5 m mattress and a closed 1 cm duvet whose underside lies 1.5 cm over it, metres.
MATTRESS_TOP_M, DUVET_TOP_M = 0.5, 0.525


def _bed() -> trimesh.Trimesh:
    mattress = box([-0.9, -0.7, 0.0], [0.9, 0.7, MATTRESS_TOP_M], subdivisions=3)
    duvet = box([-0.95, -0.75, DUVET_TOP_M - 0.01], [0.95, 0.75, DUVET_TOP_M], subdivisions=3)
    return trimesh.util.concatenate([mattress, duvet])


def _zero_heights(grid, xy):
    """Return the height (m) where the SDF first turns negative going down at each of ``xy`` (n, 2)."""
    z = np.arange(0.6, 0.4, -0.001)
    values = grid.query(np.column_stack([np.repeat(xy, len(z), axis=0), np.tile(z, len(xy))])).reshape(len(xy), -1)
    return z[np.argmax(values < 0, axis=1)]


def test_the_sdf_surface_is_the_duvet_top_not_a_point_between_layers(monkeypatch):
    """Over the whole bed the SDF's zero lies within 1 cm of the duvet's top; averaging every sample
    of a cell (the old rule, a layer allowance of 1 m) puts it more than 1 cm under (median)."""
    xy = np.random.default_rng(0).uniform([-0.7, -0.5], [0.7, 0.5], (40, 2))
    grid = bake_sdf(as_meshes(_bed()), BOUNDS, 0.05, refine_thin=False)
    error = _zero_heights(grid, xy) - DUVET_TOP_M
    assert np.abs(error).max() <= 0.01, error.round(3)
    monkeypatch.setattr(sdf_module, "SURFACE_LAYER_M", 1.0)
    averaged = bake_sdf(as_meshes(_bed()), BOUNDS, 0.05, refine_thin=False)
    assert np.median(_zero_heights(averaged, xy) - DUVET_TOP_M) < -0.01


def _hooded_chair() -> trimesh.Trimesh:
    """A 0.6 m box seat 0.45 m high with a back and two arms, and a hood over its back half at 0.75 m."""
    parts = [box([-0.3, -0.3, 0.0], [0.3, 0.3, 0.45]), box([-0.3, 0.2, 0.45], [0.3, 0.3, 0.8]),
             box([-0.3, -0.3, 0.45], [-0.22, 0.2, 0.65]), box([0.22, -0.3, 0.45], [0.3, 0.2, 0.65]),
             box([-0.3, -0.05, 0.75], [0.3, 0.2, 0.8])]
    return trimesh.util.concatenate(parts)


def test_the_air_over_a_seat_under_a_hood_is_outside(monkeypatch):
    """Points 0.5-2 cm over the seat under the hood (winding number 0; the seat, back, arms and hood
    surround them on five sides) are outside, points 1-3 cm into the seat inside; with no winding
    band the six-ray vote reads that air as inside (seen 1-2 cm over bedroom's desk chair, where
    a seated body's buttocks rest). Farther from the surface than the band the vote stands."""
    mesh = _hooded_chair()
    xs, ys = np.meshgrid(np.linspace(-0.15, 0.15, 7), np.linspace(0.0, 0.15, 4))
    above = [np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 0.45 + dz)]) for dz in (0.005, 0.012, 0.02)]
    below = [np.column_stack([xs.ravel(), ys.ravel(), np.full(xs.size, 0.45 - dz)]) for dz in (0.01, 0.03)]
    occupancy = bake_object_occupancy(mesh.vertices, mesh.faces, is_shell=False)
    assert not any(occupancy.inside(points).any() for points in above)
    assert all(occupancy.inside(points).all() for points in below)
    monkeypatch.setattr(occupancy_module, "WINDING_BAND_CELLS", 0)
    unbanded = bake_object_occupancy(mesh.vertices, mesh.faces, is_shell=False)
    assert np.mean([unbanded.inside(points).mean() for points in above]) > 0.5
