"""Editing a stored curve with the live-wire tool, in a real window: Edit Active reopens the
active curve, a control vertex is dragged to another vertex, Ctrl+click inserts one, Enter stores
the edited curve in place of the old one (control vertices, closed, the path traced through the
new vertex), and one undo brings the old curve back. In Edit Mode, where the tool reads the edit
mesh over several ticks, the curve is checked against the edit mesh once it is read: as it is, it
reopens; with a control vertex moved in the edit mesh (not written to the mesh yet), it is
refused.

    xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup --enable-event-simulate \
        --python tests/ui/test_draw_tool_edit.py -- --out build/ui
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bmesh  # noqa: E402
import bpy  # noqa: E402
import numpy as np  # noqa: E402

import ui_harness as H  # noqa: E402
from livewire_remesh import draw_tool, live_drawing  # noqa: E402
from ui_harness import stored, tool_state, wait_idle  # noqa: E402

OUT = H.args().out


def test():
    os.makedirs(OUT, exist_ok=True)
    view = H.View()
    # A loop over the forehead and chin, and a vertex on the right cheek to drag one to.
    obj, V, F, lw, candidates, at, chosen = yield from H.suzanne_head(
        view, [(0.45, 0.68), (0.55, 0.68), (0.5, 0.3), (0.6, 0.45)])
    v0, v1, v2, w = chosen

    # The stored curve, as the tool stores it, in its own undo step.
    old = live_drawing.LiveCurve([v0, v1, v2], closed=True)
    old_path = lw.trace(old.controls, closed=True).points
    draw_tool.store_curves(obj, V, [old], [old_path])
    with view.override():
        bpy.ops.ed.undo_push(message="stored curve")
    yield from H.frames(3)
    before = stored(obj)
    assert [c[:2] for c in before] == [([v0, v1, v2], True)]

    # Edit Active: the panel's button runs the tool on the active curve.
    settings = obj.livewire_remesh
    assert settings.active_curve_index == 0
    with view.override():
        assert bpy.ops.livewire_remesh.draw_curve(
            'INVOKE_DEFAULT', curve=settings.active_curve_index) == {'RUNNING_MODAL'}
    yield from wait_idle()
    tool = tool_state()
    assert tool.edit_index == 0
    assert tool.drawing.curve.controls == [v0, v1, v2] and tool.drawing.curve.closed

    # Drag the second control vertex onto w.
    yield from view.drag(at[v1], at[w])
    yield from wait_idle()
    assert tool.drawing.curve.controls == [v0, w, v2], (tool.drawing.curve.controls, v0, v1, v2, w)
    shot = view.screenshot(os.path.join(OUT, "draw_tool_edit_dragged.png"))
    assert H.color_mask(view.region_pixels(shot), draw_tool.COLOR_CURVE[:3], 0.12).sum() > 50

    # Ctrl+click a vertex a piece passes through: it becomes a control vertex in that piece.
    u, expected = yield from H.ctrl_click_into_piece(view, lw, [v0, w, v2], candidates, at)

    yield from view.key('RET', at[u])
    yield from H.until(lambda: not draw_tool._active, 30, "the tool to end")
    yield from H.frames(3)
    after = stored(obj)
    assert len(after) == 1, "the edit replaced the curve: %d curves" % len(after)
    indices, closed, path = after[0]
    assert indices == expected and closed, (indices, closed)
    traced = lw.trace(expected, closed=True)
    assert path.shape == traced.points.shape and np.allclose(path, traced.points, atol=1e-5)
    # The path runs through the inserted vertex.
    assert np.min(np.linalg.norm(path - V[u], axis=1)) < 1e-6
    assert np.allclose([cv.co[:] for cv in obj.livewire_remesh.curves[0].control_vertices],
                       V[expected], atol=1e-6)

    # One undo step: the curve as it was.
    yield from view.key('Z', at[u], ctrl=True)
    yield from H.frames(6)
    obj = bpy.data.objects["Suzanne"]
    restored = stored(obj)
    assert [c[:2] for c in restored] == [([v0, v1, v2], True)], [c[:2] for c in restored]
    assert np.array_equal(restored[0][2], before[0][2])

    with view.override():
        bpy.ops.object.mode_set(mode='EDIT')
    yield from H.frames(3)
    with view.override():
        assert bpy.ops.livewire_remesh.draw_curve('INVOKE_DEFAULT', curve=0) == {'RUNNING_MODAL'}
    yield from wait_idle()
    assert tool_state().drawing.curve.controls == [v0, v1, v2]
    yield from view.key('ESC', at[u])
    yield from H.until(lambda: not draw_tool._active, 30, "the tool to end")
    bm = bmesh.from_edit_mesh(obj.data)
    bm.verts.ensure_lookup_table()
    bm.verts[v1].co.z += 0.2
    bmesh.update_edit_mesh(obj.data)
    with view.override():
        assert bpy.ops.livewire_remesh.draw_curve('INVOKE_DEFAULT', curve=0) == {'RUNNING_MODAL'}
    tool = tool_state()
    yield from H.until(lambda: not draw_tool._active, 30, "the tool to refuse the moved curve")
    assert tool.drawing is None and tool.V[v1][2] == bm.verts[v1].co.z
    with view.override():
        bpy.ops.object.mode_set(mode='OBJECT')


H.run("test_draw_tool_edit", test)
