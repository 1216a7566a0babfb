"""Segment changes the mesh only along the curves: polygons the curves do not touch come out as
they were (quads stay quads, same vertex order, same UVs and colours), the faces it splits get
interpolated corner values, the labels follow the curve, the source is untouched, the result is
a valid mesh, and Remesh runs on it."""

import bmesh
import bpy
import numpy as np
import pytest

from addon_helpers import mesh_snapshot, select_in_order
from livewire_remesh import constants as C, convert, operators, pipeline


@pytest.fixture(autouse=True)
def empty_result_cache():
    operators._result_cache.update(key=None, result=None)
    yield
    operators._result_cache.update(key=None, result=None)


RADIUS = 0.5


def _grid_with_loop(name="Quads"):
    """A 24 x 24 quad grid of size 2 (its UVMap is linear in position), a random UV map and a
    corner colour of its own on every corner, and a closed curve around its centre."""
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=24, y_subdivisions=24, size=2.0)
    obj = bpy.context.active_object
    obj.name = name
    mesh = obj.data
    rng = np.random.default_rng(3)
    mesh.uv_layers.new(name="Rand").data.foreach_set(
        "uv", rng.random(len(mesh.loops) * 2).astype(np.float32))
    mesh.color_attributes.new("Paint", 'FLOAT_COLOR', 'CORNER').data.foreach_set(
        "color", rng.random(len(mesh.loops) * 4).astype(np.float32))
    V, _, _ = convert.mesh_to_arrays(obj)
    r = np.linalg.norm(V[:, :2], axis=1)
    ring = np.nonzero(np.abs(r - RADIUS) < 0.05)[0]
    ring = ring[np.argsort(np.arctan2(V[ring, 1], V[ring, 0]))]
    select_in_order(obj, [int(i) for i in ring[::max(1, len(ring) // 6)]])
    assert bpy.ops.livewire_remesh.add_curve(closed=True) == {'FINISHED'}
    bpy.ops.object.mode_set(mode='OBJECT')
    return obj


def _polygons(mesh):
    """[(positions of its corners in order, its loop indices)] per polygon."""
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    lv = convert.polygon_loops(mesh)
    starts = np.cumsum(lv["totals"]) - lv["totals"]
    out = []
    for s, n in zip(starts.tolist(), lv["totals"].tolist()):
        loops = np.arange(s, s + n)
        out.append((co[lv["vertices"][loops]], loops))
    return out


def _corner_data(mesh):
    uv = {}
    for layer in mesh.uv_layers:
        a = np.empty(len(mesh.loops) * 2, dtype=np.float32)
        layer.data.foreach_get("uv", a)
        uv[layer.name] = a.reshape(-1, 2)
    paint = np.empty(len(mesh.loops) * 4, dtype=np.float32)
    mesh.color_attributes["Paint"].data.foreach_get("color", paint)
    return uv, paint.reshape(-1, 4)


@pytest.mark.parametrize("method", ["refine", "cut"])
def test_quads_away_from_the_curve_stay_quads_with_their_corner_data(method):
    obj = _grid_with_loop()
    before = mesh_snapshot(obj)
    src_uv, src_paint = _corner_data(obj.data)
    source = {tuple(np.round(p, 6).ravel()): loops for p, loops in _polygons(obj.data)}
    path = np.array([tuple(p.co) for p in obj.livewire_remesh.curves[0].path])
    assert bpy.ops.livewire_remesh.segment(segmentation=method) == {'FINISHED'}
    seg = bpy.data.objects["Quads" + C.SEGMENTED_SUFFIX]
    uv, paint = _corner_data(seg.data)
    edge = 2.0 / 24
    kept, triangles = set(), 0
    for p, loops in _polygons(seg.data):
        key = tuple(np.round(p, 6).ravel())
        src = source.get(key)
        if len(loops) == 4:
            # a quad of the result is a quad of the source, corners in the same order, with
            # exactly its UVs and colours
            assert src is not None
            for name in ("UVMap", "Rand"):
                assert np.array_equal(uv[name][loops], src_uv[name][src]), name
            assert np.array_equal(paint[loops], src_paint[src])
            kept.add(key)
        else:
            assert len(loops) == 3
            triangles += 1
            # split faces: UVMap (linear in position on the grid) interpolated at the corners
            assert np.allclose(uv["UVMap"][loops], (p[:, :2] + 1) / 2, atol=1e-4)
    # every quad whose corners are all at least two edges from the curve is kept
    far_quads = [tuple(np.round(p, 6).ravel()) for p, _ in _polygons(obj.data)
                 if np.min(np.linalg.norm(path[:, None, :] - p[None, :, :], axis=2)) > 2 * edge]
    assert len(far_quads) > 300 and set(far_quads) <= kept
    assert 0 < triangles < 0.3 * len(seg.data.polygons)
    assert all(np.array_equal(a, b) for a, b in zip(before, mesh_snapshot(obj)))
    assert np.array_equal(_corner_data(obj.data)[1], src_paint)


def test_labels_follow_the_curve_and_the_result_is_a_valid_mesh():
    obj = _grid_with_loop()
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    seg = bpy.data.objects["Quads" + C.SEGMENTED_SUFFIX]
    labels = convert.read_int_face_attribute(seg.data, C.SEGMENT_ATTRIBUTE)
    centre = np.array([np.linalg.norm(p[:, :2].mean(axis=0)) for p, _ in _polygons(seg.data)])
    inside, outside = np.unique(labels[centre < 0.3]), np.unique(labels[centre > 0.7])
    assert len(inside) == 1 and len(outside) == 1 and inside[0] != outside[0]
    assert len(seg.livewire_remesh.segments) == 2
    # valid: nothing for validate() to fix, every edge on one or two faces, a disk as before
    assert not seg.data.validate(verbose=False)
    bm = bmesh.new()
    bm.from_mesh(seg.data)
    assert all(len(e.link_faces) in (1, 2) for e in bm.edges)
    assert all(v.is_manifold or v.is_boundary for v in bm.verts)
    assert len(bm.verts) - len(bm.edges) + len(bm.faces) == 1
    bm.free()
    assert len(seg.data.polygons) < 1.2 * len(obj.data.polygons)


def test_remesh_runs_on_the_segmented_quads():
    _grid_with_loop()
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    seg = bpy.context.view_layer.objects.active
    assert bpy.ops.livewire_remesh.remesh(iterations=3) == {'FINISHED'}
    rem = bpy.data.objects[seg.name + C.REMESHED_SUFFIX]
    assert len(rem.livewire_remesh.segments) == 2
    assert "Rand" in rem.data.uv_layers and "Paint" in rem.data.color_attributes


def test_keep_polygons_rules():
    """Two quads, each split into two triangles: a quad comes back when both its triangles came
    through unchanged and in one segment; else its triangles stay."""
    polygons = {"totals": np.array([4, 4]), "vertices": np.array([0, 1, 4, 3, 1, 2, 5, 4]),
                "tri_to_poly": np.array([0, 0, 1, 1])}
    F = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 5], [1, 5, 4]], dtype=np.int32)
    identity = np.arange(4, dtype=np.int32)
    vs = np.arange(6, dtype=np.int32)
    out = pipeline.keep_polygons(polygons, F, F, F, np.array([0, 0, 0, 1]), identity, vs)
    assert out["totals"].tolist() == [4, 3, 3]
    assert out["vertices"].tolist() == [0, 1, 4, 3, 1, 2, 5, 1, 5, 4]
    assert out["source_polygon"].tolist() == [0, -1, -1]
    assert out["source_loop"].tolist()[:4] == [0, 1, 2, 3] and out["corner"][4:].tolist() == \
        [6, 7, 8, 9, 10, 11]
    # a triangle the segmentation changed (-1), a vertex renumbered by a collapse elsewhere
    F2 = np.array([[0, 1, 4], [0, 4, 3], [1, 2, 6], [1, 6, 4]], dtype=np.int32)
    out = pipeline.keep_polygons(polygons, F, F, F2, np.zeros(4), np.array([0, 1, -1, 3]),
                                 np.array([0, 1, 2, 3, 4, 5, -1]))
    assert out["totals"].tolist() == [4, 3, 3] and out["source_polygon"].tolist() == [0, -1, -1]
    # a triangle validate repaired (turned) is not kept either
    turned = F.copy()
    turned[0] = turned[0, ::-1]
    out = pipeline.keep_polygons(polygons, F, turned, turned, np.zeros(4), identity, vs)
    assert out["totals"].tolist() == [3, 3, 4]
