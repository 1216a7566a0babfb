"""trace / segment / remesh operators. Each test is skipped, naming the missing core function,
until the core team's module provides it."""

import bpy
import numpy as np
import pytest

from addon_helpers import make_mesh_object, mesh_snapshot, needs, select_in_order
from livewire_remesh import constants as C, convert, operators


def _ball_with_curve(name="Ball"):
    obj = make_mesh_object(name, subdivisions=3)
    # a closed loop of vertices around the equator, ordered by angle
    V, _, _ = convert.mesh_to_arrays(obj)
    ring = np.where(np.abs(V[:, 2]) < 0.2)[0]
    ring = ring[np.argsort(np.arctan2(V[ring, 1], V[ring, 0]))]
    ring = [int(i) for i in ring[::max(1, len(ring) // 6)]]
    select_in_order(obj, ring)
    bpy.ops.livewire_remesh.add_curve(closed=True)
    bpy.ops.object.mode_set(mode='OBJECT')
    return obj


def _same(a, b):
    return all(np.array_equal(x, y) for x, y in zip(a, b))


def test_trace_stores_paths():
    needs("trace")
    obj = _ball_with_curve()
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.trace() == {'FINISHED'}
    crv = obj.livewire_remesh.curves[0]
    assert len(crv.path) >= len(crv.control_vertices)
    assert _same(before, mesh_snapshot(obj))


def test_segment_new_object_source_untouched():
    needs("segment")
    obj = _ball_with_curve()
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    assert _same(before, mesh_snapshot(obj))
    seg = bpy.data.objects["Ball" + C.SEGMENTED_SUFFIX]
    labels = convert.read_int_face_attribute(seg.data, C.SEGMENT_ATTRIBUTE)
    assert labels is not None and len(np.unique(labels)) >= 2   # a closed loop splits a sphere
    if convert.has_face_maps():
        assert [fm.name for fm in seg.face_maps] == [
            "Segment %d" % (k + 1) for k in range(len(np.unique(labels)))]


def test_segment_in_place():
    needs("segment")
    obj = _ball_with_curve()
    assert bpy.ops.livewire_remesh.segment(in_place=True) == {'FINISHED'}
    assert "Ball" + C.SEGMENTED_SUFFIX not in bpy.data.objects
    assert convert.read_int_face_attribute(obj.data, C.SEGMENT_ATTRIBUTE) is not None


def test_segment_without_curves_errors():
    needs("segment")
    make_mesh_object()
    with pytest.raises(RuntimeError, match="no live-wire curves"):
        bpy.ops.livewire_remesh.segment()
    assert len(bpy.data.objects) == 1


def test_segment_renumbered_curve_errors():
    needs("segment")
    _ball_with_curve()
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    bpy.ops.mesh.sort_elements(type='REVERSE', elements={'VERT'})
    bpy.ops.object.mode_set(mode='OBJECT')
    names = sorted(bpy.data.objects.keys())
    with pytest.raises(RuntimeError, match="redraw the curve"):
        bpy.ops.livewire_remesh.segment()
    assert sorted(bpy.data.objects.keys()) == names


def test_remesh_result_attributes_materials_source_untouched():
    needs("remesh")
    needs("segment")
    obj = _ball_with_curve()
    red, blue = bpy.data.materials.new("red"), bpy.data.materials.new("blue")
    obj.data.materials.append(red)
    obj.data.materials.append(blue)
    z = np.array([p.center.z for p in obj.data.polygons])
    convert.write_material_indices(obj.data, (z > 0).astype(np.int32))
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.remesh(min_angle=30.0) == {'FINISHED'}
    assert _same(before, mesh_snapshot(obj))
    rem = bpy.data.objects["Ball" + C.REMESHED_SUFFIX]
    assert [m.name for m in rem.data.materials] == ["red", "blue"]
    assert convert.read_int_face_attribute(rem.data, C.SEGMENT_ATTRIBUTE) is not None
    small = convert.read_int_face_attribute(rem.data, C.SMALL_ANGLE_ATTRIBUTE)
    if small is not None:
        assert small.sum() == 0
    if operators.native.available("closest_faces"):
        mats = convert.material_indices(rem.data)
        zr = np.array([p.center.z for p in rem.data.polygons])
        assert np.mean(mats[np.abs(zr) > 0.3] == (zr[np.abs(zr) > 0.3] > 0)) > 0.95
    settings = bpy.context.scene.livewire_remesh
    assert settings.quality_input.valid and settings.quality_remeshed.valid
    assert settings.quality_remeshed.angle_min >= 30.0 - 1e-6


def test_remesh_undo_removes_result_keeps_source():
    needs("remesh")
    obj = make_mesh_object("Plain", subdivisions=3)
    before = mesh_snapshot(obj)
    bpy.ops.ed.undo_push(message="before remesh")
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    bpy.ops.ed.undo_push(message="remeshed")
    assert "Plain" + C.REMESHED_SUFFIX in bpy.data.objects
    bpy.ops.ed.undo()
    assert "Plain" + C.REMESHED_SUFFIX not in bpy.data.objects
    assert _same(before, mesh_snapshot(bpy.data.objects["Plain"]))


def test_remesh_execute_reuses_result_for_same_parameters(monkeypatch):
    """The redo panel calls execute(): same input and parameters must not recompute."""
    needs("remesh")
    make_mesh_object("Cache", subdivisions=3)
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    calls = []
    real = operators.pipeline.remesh
    monkeypatch.setattr(operators.pipeline, "remesh", lambda *a, **k: calls.append(1) or real(*a, **k))
    bpy.context.view_layer.objects.active = bpy.data.objects["Cache"]
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    assert calls == []
    assert bpy.ops.livewire_remesh.remesh(min_angle=25.0) == {'FINISHED'}
    assert calls == [1]


def test_remesh_bad_input_nothing_changed():
    needs("remesh")
    make_mesh_object("Empty", kind="empty")
    with pytest.raises(RuntimeError, match="empty"):
        bpy.ops.livewire_remesh.remesh()
    assert list(bpy.data.objects.keys()) == ["Empty"]
