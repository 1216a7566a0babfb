"""Reopening a stored curve by clicks, in a real window: the live-wire tool runs for a new curve,
a drag from a control vertex of a stored curve (drawn by the curves overlay) reopens that curve
and moves the vertex to another one (a plain click there adds a point, tests/ui/test_draw_tool.py), Ctrl+click inserts a control vertex, Enter stores the edited
curve in place of the old one (control vertices, closed, the path traced through them), and one
undo brings the old curve back.

    xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup --enable-event-simulate \
        --python tests/ui/test_draw_tool_reopen.py -- --out build/ui
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import ui_harness as H  # noqa: E402
from livewire_remesh import draw_tool, live_drawing  # noqa: E402
from ui_harness import stored, tool_state, wait_idle  # noqa: E402

OUT = H.args().out


def test():
    os.makedirs(OUT, exist_ok=True)
    view = H.View()
    obj, V, F, lw, candidates, at, chosen = yield from H.suzanne_head(
        view, [(0.45, 0.68), (0.55, 0.68), (0.5, 0.3), (0.6, 0.45), (0.35, 0.5), (0.4, 0.4)])
    v0, v1, v2, w, a0, a1 = chosen

    # Two stored curves, as the tool stores them, in their own undo step; the second (open,
    # away from the first) is the active one, so the reopened curve is found by the click.
    first = live_drawing.LiveCurve([v0, v1, v2], closed=True)
    other = live_drawing.LiveCurve([a0, a1], closed=False)
    draw_tool.store_curves(obj, V, [first, other],
                           [lw.trace(first.controls, closed=True).points,
                            lw.trace(other.controls, closed=False).points])
    with view.override():
        bpy.ops.ed.undo_push(message="stored curves")
    yield from H.frames(3)
    before = stored(obj)
    assert [c[:2] for c in before] == [([v0, v1, v2], True), ([a0, a1], False)]
    assert obj.livewire_remesh.active_curve_index == 1

    # The tool, for a new curve (the panel's Draw button).
    with view.override():
        assert bpy.ops.livewire_remesh.draw_curve('INVOKE_DEFAULT') == {'RUNNING_MODAL'}
    yield from wait_idle()
    tool = tool_state()
    assert tool.edit_index == -1 and tool.drawing.curve.controls == []

    # A drag from the first curve's second control vertex reopens it and moves that vertex.
    yield from view.drag(at[v1], at[w])
    yield from wait_idle()
    assert tool.edit_index == 0, tool.edit_index
    assert tool.drawing.curve.controls == [v0, w, v2], (tool.drawing.curve.controls, v1, w)
    assert tool.drawing.curve.closed
    shot = view.screenshot(os.path.join(OUT, "draw_tool_reopen_dragged.png"))
    assert H.color_mask(view.region_pixels(shot), draw_tool.COLOR_CURVE[:3], 0.12).sum() > 50

    # Ctrl+click a vertex a piece passes through: it becomes a control vertex in that piece.
    u, expected = yield from H.ctrl_click_into_piece(view, lw, [v0, w, v2], candidates, at)

    yield from view.key('RET', at[u])
    yield from H.until(lambda: not draw_tool._active, 30, "the tool to end")
    yield from H.frames(3)
    after = stored(obj)
    assert len(after) == 2, "the edit replaced the curve: %d curves" % len(after)
    indices, closed, path = after[0]
    assert indices == expected and closed, (indices, closed)
    traced = lw.trace(expected, closed=True)
    assert path.shape == traced.points.shape and np.allclose(path, traced.points, atol=1e-5)
    assert np.min(np.linalg.norm(path - V[u], axis=1)) < 1e-6
    assert np.allclose([cv.co[:] for cv in obj.livewire_remesh.curves[0].control_vertices],
                       V[expected], atol=1e-6)
    # The other curve is untouched; the edited one is the active one.
    assert after[1][:2] == ([a0, a1], False) and np.array_equal(after[1][2], before[1][2])
    assert obj.livewire_remesh.active_curve_index == 0

    # One undo step: both curves as they were.
    yield from view.key('Z', at[u], ctrl=True)
    yield from H.frames(6)
    obj = bpy.data.objects["Suzanne"]
    restored = stored(obj)
    assert [c[:2] for c in restored] == [c[:2] for c in before], [c[:2] for c in restored]
    assert all(np.array_equal(r[2], b[2]) for r, b in zip(restored, before))


H.run("test_draw_tool_reopen", test)
