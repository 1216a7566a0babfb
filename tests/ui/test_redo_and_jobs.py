"""In a real window: Add Curve's redo (what its redo panel runs: undo, then the operator again
with the changed property) keeps the curve closed and the scene's settings, and edits that
curve; Remesh started from the UI runs in the worker, so the main thread keeps handling events
and redrawing (no gap of more than a few frames) and no redo panel can rerun it."""

import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bpy  # noqa: E402

import ui_harness as H  # noqa: E402

OUT = H.args().out
# Longest pause of the main loop allowed while the worker runs: a few frames under Xvfb with
# software GL on a busy 2-core machine (the worker's two threads take both cores). A remesh on
# the main thread would pause it for the whole job: tens of seconds here.
MAX_GAP = 1.0


def test():
    view = H.View()
    obj = H.subdivided_suzanne()
    view.front()
    settings = bpy.context.scene.livewire_remesh
    settings.closed = True
    with view.override():
        bpy.ops.object.mode_set(mode='EDIT')
    yield from H.frames(2)
    H.select_in_order(obj, [0, 10, 20, 30])
    # Run from an event, as from the panel's button: operators run from Python are not kept for
    # the redo panel. A key of this test's own in the Window keymap.
    keyconfigs = bpy.context.window_manager.keyconfigs
    km = keyconfigs.addon.keymaps.new("Window", space_type='EMPTY', region_type='WINDOW')
    km.keymap_items.new("livewire_remesh.add_curve", 'F13', 'PRESS')
    keyconfigs.update()
    with view.override():
        bpy.ops.ed.undo_push(message="vertices picked")   # what the redo's undo returns to
    yield from H.frames(2)
    at = (view.region.width // 2, view.region.height // 2)
    yield from view.key('F13', at)
    yield from H.frames(2)
    curves = obj.livewire_remesh.curves
    assert [(c.name, c.closed) for c in curves] == [("Curve 1", True)], \
        [(c.name, c.closed) for c in curves]
    uid = curves[0].uid
    wm = bpy.context.window_manager
    last = wm.operators[-1]
    assert last.bl_idname == "LIVEWIRE_REMESH_OT_add_curve", [o.bl_idname for o in wm.operators]
    # What the redo panel does: a property of the last operator changed, then undo and the
    # operator again with its stored properties (ED_undo_operator_repeat).
    settings.closed = False           # the scene's toggle is not what the redo reads
    last.properties.name = "Ear"
    with view.override():
        assert bpy.ops.ed.undo_redo() == {'FINISHED'}
    yield from H.frames(2)
    curves = obj.livewire_remesh.curves
    assert [(c.name, c.closed, c.uid) for c in curves] == [("Ear", True, uid)], \
        [(c.name, c.closed, c.uid) for c in curves]
    assert settings.closed is False
    assert len(curves[0].path) > 4            # traced again
    with view.override():
        bpy.ops.object.mode_set(mode='OBJECT')

    # A mesh that takes the core seconds to remesh.
    with view.override():
        bpy.ops.object.modifier_add(type='SUBSURF')
        obj.modifiers[-1].levels = 2
        bpy.ops.object.modifier_apply(modifier=obj.modifiers[-1].name)
    obj.livewire_remesh.curves.clear()
    yield from H.frames(2)
    faces = len(obj.data.polygons)
    yield from H.frames(10)           # the new mesh's first draws build its GPU batches
    idle, last_step = [], time.monotonic()
    for _ in range(20):
        yield 0.02
        now = time.monotonic()
        idle.append(now - last_step)
        last_step = now
    print("idle main-loop steps: longest gap %.3f s, mean %.3f s" % (max(idle), sum(idle) / 20))
    with view.override():
        assert bpy.ops.livewire_remesh.remesh('INVOKE_DEFAULT', iterations=5) == \
            {'RUNNING_MODAL'}
    start = last_step = time.monotonic()
    gaps = []
    name = obj.name + "_remeshed"
    while name not in bpy.data.objects:
        yield 0.02
        now = time.monotonic()
        gaps.append(now - last_step)
        last_step = now
        assert now - start < 120, "the remesh did not finish"
    took = time.monotonic() - start
    print("remesh of %d faces: %.2f s in the worker, %d main-loop steps, longest gap %.3f s"
          % (faces, took, len(gaps), max(gaps)))
    # The last step includes writing the result into Blender (main-thread work by nature).
    running = max(gaps[:-1])
    bound = max(MAX_GAP, 3 * max(idle))
    print("while the worker ran: longest gap %.3f s (bound %.3f s); write-back step %.3f s"
          % (running, bound, gaps[-1]))
    # Run on the main thread, the job would have paused it for all that time: over the bound.
    assert took > 2 * bound, "too quick to tell: %.2f s" % took
    assert running < bound, "the main thread was blocked for %.3f s" % running
    # No redo panel offers it: Blender keeps it for the undo history, but redo (the panel,
    # Repeat Last) takes only operators that also have 'REGISTER'.
    last = bpy.context.window_manager.operators[-1]
    assert last.bl_idname == "LIVEWIRE_REMESH_OT_remesh", last.bl_idname
    assert 'REGISTER' not in last.bl_options and 'UNDO' in last.bl_options, last.bl_options
    assert bpy.context.view_layer.objects.active.name == name and obj.hide_get()


H.run("test_redo_and_jobs", test)
