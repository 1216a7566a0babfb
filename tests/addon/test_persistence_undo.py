import os

import pytest

import bpy

from addon_helpers import make_mesh_object, select_in_order


def test_curves_saved_in_blend(tmp_path):
    obj = make_mesh_object("Persist")
    select_in_order(obj, [5, 1, 7])
    bpy.ops.livewire_remesh.add_curve(name="Loop", closed=True)
    bpy.ops.object.mode_set(mode='OBJECT')
    positions = [tuple(cv.co) for cv in obj.livewire_remesh.curves[0].control_vertices]
    path = str(tmp_path / "curves.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_homefile(use_empty=True)
    assert "Persist" not in bpy.data.objects
    bpy.ops.wm.open_mainfile(filepath=path)
    crv = bpy.data.objects["Persist"].livewire_remesh.curves[0]
    assert crv.name == "Loop" and crv.closed
    assert crv.indices() == [5, 1, 7]
    assert [tuple(cv.co) for cv in crv.control_vertices] == positions
    assert os.path.exists(path)


def _undo_push(message):
    # Operators called from Python under -b do not push undo steps themselves: push explicitly,
    # so the test checks that our properties live in (and come back from) the undo memfile.
    bpy.ops.ed.undo_push(message=message)


def test_undo_restores_curve_removal_and_rename():
    obj = make_mesh_object("Undo")
    select_in_order(obj, [0, 1])
    bpy.ops.livewire_remesh.add_curve(name="Keep")
    bpy.ops.object.mode_set(mode='OBJECT')
    _undo_push("with curve")
    bpy.ops.livewire_remesh.remove_curve()
    _undo_push("removed")
    assert len(bpy.data.objects["Undo"].livewire_remesh.curves) == 0
    bpy.ops.ed.undo()
    curves = bpy.data.objects["Undo"].livewire_remesh.curves
    assert [c.name for c in curves] == ["Keep"]
    assert curves[0].indices() == [0, 1]
    bpy.ops.ed.redo()
    assert len(bpy.data.objects["Undo"].livewire_remesh.curves) == 0


def _edit_mode_add_then_undo(trace):
    obj = make_mesh_object("EditUndo", subdivisions=3)
    bpy.ops.ed.undo_push(message="object mode")
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.ed.undo_push(message="edit before")
    select_in_order(obj, [0, 7, 30])
    bpy.ops.livewire_remesh.add_curve(trace=trace)
    bpy.ops.ed.undo_push(message="edit after")
    bpy.ops.ed.undo()
    return bpy.data.objects["EditUndo"]


@pytest.mark.xfail(strict=True, reason="known limitation: in Edit Mode Blender's undo steps hold "
                   "the edit mesh only, so Ctrl+Z there does not remove a curve stored on the "
                   "object; remove it with the list's X button")
@pytest.mark.parametrize("trace", [False, True])
def test_edit_mode_undo_removes_curve(trace):
    assert len(_edit_mode_add_then_undo(trace=trace).livewire_remesh.curves) == 0


def test_edit_mode_undo_leaves_scene_settings():
    """Add Curve in Edit Mode adds no ID, so its undo step is the edit mesh's alone: undoing it
    (as its redo panel does before running again) never puts back older scene settings."""
    obj = make_mesh_object("EditUndo", subdivisions=3)
    bpy.ops.ed.undo_push(message="object mode")
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.ed.undo_push(message="edit before")
    bpy.context.scene.livewire_remesh.closed = True
    select_in_order(obj, [0, 7, 30])
    bpy.ops.livewire_remesh.add_curve()
    bpy.ops.ed.undo_push(message="edit after")
    bpy.ops.ed.undo()
    assert bpy.context.scene.livewire_remesh.closed
    assert obj.mode == 'EDIT' and list(bpy.data.objects.keys()) == ["EditUndo"]
