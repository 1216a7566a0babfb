import bmesh
import bpy
import numpy as np
import pytest

from addon_helpers import make_mesh_object, select_in_order
from livewire_remesh import constants as C, convert, core, validate
from livewire_remesh.validate import ValidationError


def test_mesh_to_arrays_triangulates_quads():
    obj = make_mesh_object(kind="grid")
    V, F, tri_to_poly = convert.mesh_to_arrays(obj)
    assert V.dtype == np.float64 and V.shape == (len(obj.data.vertices), 3)
    assert F.dtype == np.int32 and F.shape == (2 * len(obj.data.polygons), 3)
    assert tri_to_poly.dtype == np.int32
    assert np.bincount(tri_to_poly).tolist() == [2] * len(obj.data.polygons)
    for t, p in enumerate(tri_to_poly):
        assert set(F[t]) <= set(obj.data.polygons[p].vertices)


def test_mesh_to_arrays_in_edit_mode_sees_edits():
    obj = make_mesh_object()
    bpy.ops.object.mode_set(mode='EDIT')
    bm = bmesh.from_edit_mesh(obj.data)
    bm.verts.ensure_lookup_table()
    bm.verts[0].co.x = 42.0
    bmesh.update_edit_mesh(obj.data)
    V, _, _ = convert.mesh_to_arrays(obj)
    assert V[0, 0] == 42.0


def test_arrays_round_trip():
    src = make_mesh_object()
    V, F, _ = convert.mesh_to_arrays(src)
    obj = convert.new_object_from_arrays("Copy", V, F, like=src)
    V2, F2, _ = convert.mesh_to_arrays(obj)
    assert np.allclose(V, V2, atol=1e-6)
    assert np.array_equal(F, F2)
    assert obj.name in bpy.context.scene.collection.objects


def test_write_segments_attribute_and_face_maps():
    obj = make_mesh_object(kind="grid")
    n = len(obj.data.polygons)
    labels = np.array([7 if i < n // 2 else 3 for i in range(n)], dtype=np.int32)
    labels[0] = 11
    assert convert.write_segments(obj, labels) == 3
    got = convert.read_int_face_attribute(obj.data, C.SEGMENT_ATTRIBUTE)
    assert np.array_equal(got, labels)
    if convert.has_face_maps():
        assert [fm.name for fm in obj.face_maps] == ["Segment 1", "Segment 2", "Segment 3"]
        values = np.empty(n, dtype=np.int32)
        obj.data.face_maps[0].data.foreach_get("value", values)
        # distinct labels in increasing order: 3 -> Segment 1, 7 -> Segment 2, 11 -> Segment 3
        expected = np.searchsorted([3, 7, 11], labels)
        assert np.array_equal(values, expected)
        # rewriting replaces, never duplicates, the segment face maps
        convert.write_segments(obj, np.zeros(n, np.int32))
        assert [fm.name for fm in obj.face_maps] == ["Segment 1"]
    else:
        # distinct labels in increasing order: 3 -> Face Set 1, 7 -> 2, 11 -> 3
        face_sets = convert.read_int_face_attribute(obj.data, C.FACE_SET_ATTRIBUTE)
        assert np.array_equal(face_sets, np.searchsorted([3, 7, 11], labels) + 1)


def test_write_segments_wrong_length_raises():
    obj = make_mesh_object(kind="grid")
    with pytest.raises(ValueError, match="values for"):
        convert.write_segments(obj, np.zeros(3, np.int32))


def test_small_angle_attribute_writing():
    obj = make_mesh_object(kind="grid")
    flags = np.arange(len(obj.data.polygons), dtype=np.int32) % 2
    convert.write_int_face_attribute(obj.data, C.SMALL_ANGLE_ATTRIBUTE, flags)
    assert np.array_equal(convert.read_int_face_attribute(obj.data, C.SMALL_ANGLE_ATTRIBUTE), flags)


def test_read_triangle_labels():
    obj = make_mesh_object(kind="grid")
    n = len(obj.data.polygons)
    labels = np.arange(n, dtype=np.int32)
    convert.write_segments(obj, labels)
    _, _, tri_to_poly = convert.mesh_to_arrays(obj)
    assert np.array_equal(convert.read_triangle_labels(obj, tri_to_poly), labels[tri_to_poly])


# ---- validation -------------------------------------------------------------------------------


def test_validate_not_a_mesh():
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    with pytest.raises(ValidationError, match="not a mesh"):
        validate.mesh_object(cam)
    with pytest.raises(ValidationError, match="No active object"):
        validate.mesh_object(None)


def test_validate_empty_mesh():
    obj = make_mesh_object(kind="empty")
    V, F, _ = convert.mesh_to_arrays(obj)
    with pytest.raises(ValidationError, match="empty"):
        validate.mesh_arrays(V, F, obj.name)


def _curve_on(obj, indices):
    select_in_order(obj, indices)
    bpy.ops.livewire_remesh.add_curve()
    bpy.ops.object.mode_set(mode='OBJECT')
    return obj.livewire_remesh.curves[-1]


def test_validate_curve_ok():
    obj = make_mesh_object()
    _curve_on(obj, [0, 5, 9])
    V, _, _ = convert.mesh_to_arrays(obj)
    assert validate.curves(obj, V) == [([0, 5, 9], False)]


def test_validate_curve_index_out_of_range():
    obj = make_mesh_object()
    _curve_on(obj, [0, 40])
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='DESELECT')
    bm = bmesh.from_edit_mesh(obj.data)
    bmesh.ops.delete(bm, geom=[v for v in bm.verts if v.index >= 20], context='VERTS')
    bmesh.update_edit_mesh(obj.data)
    bpy.ops.object.mode_set(mode='OBJECT')
    V, _, _ = convert.mesh_to_arrays(obj)
    with pytest.raises(ValidationError, match="redraw the curve"):
        validate.curves(obj, V)


def test_validate_curve_renumbered():
    obj = make_mesh_object()
    _curve_on(obj, [0, 5, 9])
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    bpy.ops.mesh.sort_elements(type='REVERSE', elements={'VERT'})
    bpy.ops.object.mode_set(mode='OBJECT')
    V, _, _ = convert.mesh_to_arrays(obj)
    with pytest.raises(ValidationError, match="renumbered.*redraw the curve"):
        validate.curves(obj, V)


def test_validate_non_manifold_uses_core():
    obj = make_mesh_object(kind="grid")
    V, F, _ = convert.mesh_to_arrays(obj)
    # three triangles sharing one edge: non-manifold
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], float)
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]], np.int32)
    with pytest.raises(ValidationError, match="cannot be processed"):
        validate.mesh_arrays(V, F, "bad")


def test_validate_keeps_a_loose_vertex_and_says_so():
    obj = make_mesh_object()
    obj.data.vertices.add(1)
    V, F, _ = convert.mesh_to_arrays(obj)
    V2, F2, notes = validate.mesh_arrays(V, F, obj.name)
    assert V2 is V and F2 is F        # indices stay valid for the curves
    assert len(notes) == 1 and "1 loose vertices (used by no face) are left out" in notes[0]


def test_measure_operator_fills_quality_box():
    obj = make_mesh_object("Ico")
    assert bpy.ops.livewire_remesh.measure() == {'FINISHED'}
    q = bpy.context.scene.livewire_remesh.quality_input
    assert q.valid and q.source == "Ico"
    assert q.faces == len(obj.data.polygons) and q.vertices == len(obj.data.vertices)
    assert 0 < q.angle_min <= q.angle_max


def test_measure_operator_rejects_bad_mesh_untouched():
    obj = make_mesh_object("Open", kind="grid")
    bpy.ops.object.mode_set(mode='EDIT')
    bm = bmesh.from_edit_mesh(obj.data)
    # a fin: a third face on an existing edge makes the mesh non-manifold
    e = [e for e in bm.edges if len(e.link_faces) == 2][0]
    extra = bm.verts.new((0.0, 0.0, 5.0))
    bm.faces.new((e.verts[0], e.verts[1], extra))
    bmesh.update_edit_mesh(obj.data)
    bpy.ops.object.mode_set(mode='OBJECT')
    from addon_helpers import mesh_snapshot
    before = mesh_snapshot(obj)
    with pytest.raises(RuntimeError, match="cannot be processed"):
        bpy.ops.livewire_remesh.measure()
    after = mesh_snapshot(obj)
    assert all(np.array_equal(a, b) for a, b in zip(before, after))
    assert not bpy.context.scene.livewire_remesh.quality_input.valid


def test_store_paths_on_curves():
    obj = make_mesh_object()
    select_in_order(obj, [0, 1])
    bpy.ops.livewire_remesh.add_curve(trace=False)
    select_in_order(obj, [2, 3])
    bpy.ops.livewire_remesh.add_curve(trace=False)
    paths = [np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0]], float), np.zeros((0, 3))]
    convert.store_paths(obj, paths)
    curves = obj.livewire_remesh.curves
    assert [tuple(p.co) for p in curves[0].path] == [(0, 0, 0), (1, 0, 0), (1, 1, 0)]
    assert len(curves[1].path) == 0


def test_write_segment_colors_checks_length():
    obj = make_mesh_object(kind="grid")
    with pytest.raises(ValueError, match="labels for"):
        convert.write_segment_colors(obj.data, [0, 1], [(1, 1, 1)] * 2)


@pytest.mark.parametrize("op", ["measure", "trace", "segment", "remesh"])
def test_operators_report_non_mesh_and_no_object(op):
    call = getattr(bpy.ops.livewire_remesh, op)
    with pytest.raises(RuntimeError, match="No active object"):
        call()
    cam = bpy.data.objects.new("Cam", bpy.data.cameras.new("Cam"))
    bpy.context.scene.collection.objects.link(cam)
    bpy.context.view_layer.objects.active = cam
    with pytest.raises(RuntimeError, match="'Cam' is not a mesh"):
        call()
    assert list(bpy.data.objects.keys()) == ["Cam"]


def test_trace_errors_without_curves():
    make_mesh_object("NoCurves")
    with pytest.raises(RuntimeError, match="no live-wire curves"):
        bpy.ops.livewire_remesh.trace()


def test_write_segments_without_face_maps(monkeypatch):
    """Blender 4.x has no face maps: the `segment` attribute and Sculpt Face Sets carry the
    segments, and no face-map call is made (the feature test, not the version, decides)."""
    monkeypatch.setattr(convert, "has_face_maps", lambda: False)
    obj = make_mesh_object(kind="grid")
    n = len(obj.data.polygons)
    labels = (np.arange(n) % 3).astype(np.int32)
    assert convert.write_segments(obj, labels) == 3
    assert np.array_equal(convert.read_int_face_attribute(obj.data, C.SEGMENT_ATTRIBUTE), labels)
    assert np.array_equal(convert.read_int_face_attribute(obj.data, C.FACE_SET_ATTRIBUTE),
                          labels + 1)
    if hasattr(obj, "face_maps"):
        assert len(obj.face_maps) == 0


def _touching_spheres():
    """Two ico spheres meeting at one vertex (the second mirrored through the first's vertex 0)."""
    V, F = core.icosphere(2)
    G = np.where(F == 0, 0, F + len(V) - 1)    # the mirror's vertex 0 is the first's
    return np.vstack([V, (2 * V[0] - V)[1:]]), np.vstack([F, G]).astype(np.int32)


def test_validate_splits_parts_touching_at_a_vertex():
    V, F = _touching_spheres()
    V2, F2, notes = validate.mesh_arrays(V, F, "pair")
    assert len(V2) == len(V) + 1 and np.array_equal(V2[:len(V)], V)
    assert len(notes) == 1 and "'pair': 1 vertices where parts touch were split" in notes[0]
    core.check_mesh(V2, F2)
    # A mesh that needs no repair comes back as it was, with no note.
    W, G = core.icosphere(1)
    W2, G2, none = validate.mesh_arrays(W, G, "ball")
    assert W2 is W and G2 is G and none == []


def test_remesh_operator_on_parts_touching_at_a_vertex(capfd):
    """The operator repairs the input, warns which repair it made, and leaves the source as it is."""
    V, F = _touching_spheres()
    obj = convert.new_object_from_arrays("Pair", V, F)
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    assert "Warning: 'Pair': 1 vertices where parts touch were split" in capfd.readouterr().out
    assert len(obj.data.vertices) == len(V)
    assert "Pair" + C.REMESHED_SUFFIX in bpy.data.objects
