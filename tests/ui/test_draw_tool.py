"""The live-wire tool on a subdivided Suzanne, driven by simulated moves and clicks at the screen
positions of chosen vertices.

Edit Mode, the "Live-wire" tool of the toolbar: clicks, Backspace, the live path in a screenshot
where it projects, closing on the first vertex, Enter; the stored curve, nothing of the tool left,
one undo step. Object Mode, the operator as the panel starts it: C closes, Shift+click starts a
second curve, the wheel zooms the view while the tool runs, Esc and right click leave the curves
as they were, Space stores both curves.

    xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup --enable-event-simulate \
        --python tests/ui/test_draw_tool.py -- --out build/ui
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import ui_harness as H  # noqa: E402
from livewire_remesh import core, draw_tool  # noqa: E402

OUT = H.args().out


def tool_state():
    return draw_tool._active[0] if draw_tool._active else None


def wait_tool_idle(timeout=60.0):
    """Until the running tool is built and its seed worker has nothing left to do."""
    def idle():
        t = tool_state()
        return t is not None and t.drawing is not None and t.drawing.worker.idle
    yield from H.until(idle, timeout, "the live-wire tool to be ready")
    yield from H.frames(3)


def wait_tool_ended(timeout=30.0):
    yield from H.until(lambda: not draw_tool._active, timeout, "the tool to end")
    yield from H.frames(3)


def assert_nothing_left(tool, view, name):
    """The run's handler, timer and texts are gone, and none of its colours is on screen (with
    the curves overlay, which draws the stored curves, hidden for the look)."""
    assert not draw_tool._active and tool.ended
    assert tool.handle is None and tool.timer is None, (tool.handle, tool.timer)
    settings = bpy.context.scene.livewire_remesh
    settings.show_curves = False
    view.area.tag_redraw()
    yield from H.frames(4)
    shot = view.screenshot(os.path.join(OUT, name))
    settings.show_curves = True
    for color in (draw_tool.COLOR_LIVE, draw_tool.COLOR_CURVE, draw_tool.COLOR_FINISHED):
        n = H.color_mask(view.region_pixels(shot), color[:3], 0.12).sum()
        assert n < 5, "%d pixels of %s left on screen" % (n, color)


def live_mask(view, shot):
    return H.color_mask(view.region_pixels(shot), draw_tool.COLOR_LIVE[:3], 0.12)


def check_live_path_pixels(view, obj, shot, expected):
    """The live path's pixels lie on the projection of the expected path, and cover it."""
    ys, xs = np.nonzero(live_mask(view, shot))
    assert len(xs) > 30, "live path not on screen (%d pixels)" % len(xs)
    proj = view.project(expected, obj.matrix_world)
    assert all(p is not None for p in proj)
    centres = np.stack([xs + 0.5, ys + 0.5], axis=1)
    near = H.polyline_distance(proj, centres) <= 3.0
    assert near.mean() > 0.95, "%.1f%% of the live path's pixels off the path" % (
        100 * (1 - near.mean()))
    samples = H.sample_polyline(proj)
    covered = [np.any((np.abs(ys + 0.5 - s[1]) <= 3) & (np.abs(xs + 0.5 - s[0]) <= 3))
               for s in samples]
    assert np.mean(covered) > 0.8, "only %.0f%% of the path drawn" % (100 * np.mean(covered))


def stored(obj):
    return [(c.indices(), c.closed, np.array([p.co for p in c.path]))
            for c in obj.livewire_remesh.curves]


def click_at(view, at):
    view.move(at)
    yield from H.frames(2)
    yield from view.click(at)
    yield from wait_tool_idle()


def test():
    os.makedirs(OUT, exist_ok=True)
    view = H.View()
    obj = H.subdivided_suzanne()
    view.front()
    with view.override():
        bpy.ops.object.mode_set(mode='EDIT')
        bpy.ops.mesh.select_all(action='DESELECT')
        bpy.ops.ed.undo_push(message="before drawing")
        bpy.ops.wm.tool_set_by_id(name="livewire_remesh.draw_tool")
    yield from H.frames(6)
    V, F = H.mesh_arrays(obj)
    candidates, xy = H.pickable_vertices(view, obj, V, F)
    assert len(candidates) > 50, "too few pickable vertices: %d" % len(candidates)
    # Forehead left and right, right cheek, chin, left cheek (fractions of the region).
    v0, v1, v2, v3, v4 = H.choose([(0.45, 0.68), (0.55, 0.68), (0.58, 0.42), (0.5, 0.3),
                                   (0.42, 0.42)], candidates, xy, view.region)
    lw = core.LiveWire(V, F)
    at = {v: (round(xy[v][0]), round(xy[v][1])) for v in (v0, v1, v2, v3, v4)}

    # -- Edit Mode: the toolbar's tool; its keymap starts the operator on the first click.
    yield from click_at(view, at[v0])
    tool = tool_state()
    assert tool.drawing.curve.controls == [v0], tool.drawing.curve.controls
    for v in (v1, v2, v3):
        yield from click_at(view, at[v])
    assert tool.drawing.curve.controls == [v0, v1, v2, v3], tool.drawing.curve.controls
    yield from view.key('BACK_SPACE', at[v3])
    yield from H.frames(2)
    assert tool.drawing.curve.controls == [v0, v1, v2]

    # Hovering v4: the live path v2 -> v4 is drawn where it projects.
    view.move(at[v4])
    yield from wait_tool_idle()
    assert tool.hover == v4, (tool.hover, v4)
    yield from H.frames(4)
    shot = view.screenshot(os.path.join(OUT, "draw_tool_live.png"))
    lw.seed(v2)
    check_live_path_pixels(view, obj, shot, lw.path_to(v4).points)

    yield from click_at(view, at[v4])
    yield from click_at(view, at[v0])      # the first vertex again: closes the loop
    assert tool.drawing.curve.closed and tool.drawing.curve.controls == [v0, v1, v2, v4]
    yield from view.key('RET', at[v0])
    yield from wait_tool_ended()

    curves = stored(obj)
    assert len(curves) == 1, len(curves)
    indices, closed, path = curves[0]
    assert indices == [v0, v1, v2, v4] and closed, (indices, closed)
    traced = lw.trace([v0, v1, v2, v4], closed=True).points
    assert path.shape == traced.shape and np.allclose(path, traced, atol=1e-5)
    crv = obj.livewire_remesh.curves[0]
    assert np.allclose([tuple(cv.co) for cv in crv.control_vertices], V[[v0, v1, v2, v4]],
                       atol=1e-6)
    yield from assert_nothing_left(tool, view, "draw_tool_after_enter.png")

    # One undo step takes the whole drawing back; redo brings it again.
    yield from view.key('Z', at[v0], ctrl=True)
    yield from H.frames(6)
    obj = bpy.data.objects["Suzanne"]
    assert len(obj.livewire_remesh.curves) == 0, "undo left %d curves" % len(
        obj.livewire_remesh.curves)
    yield from view.key('Z', at[v0], ctrl=True, shift=True)
    yield from H.frames(6)
    obj = bpy.data.objects["Suzanne"]
    assert [c[:2] for c in stored(obj)] == [([v0, v1, v2, v4], True)], "redo"

    # -- Object Mode: the operator as the panel's button starts it.
    with view.override():
        bpy.ops.object.mode_set(mode='OBJECT')
    yield from H.frames(4)
    before = stored(obj)

    def start():
        with view.override():
            assert bpy.ops.livewire_remesh.draw_curve('INVOKE_DEFAULT') == {'RUNNING_MODAL'}
        yield from wait_tool_idle()
        return tool_state()

    # Esc cancels: the curves are as before.
    tool = yield from start()
    for v in (v0, v1, v2):
        yield from click_at(view, at[v])
    distance = view.rv3d.view_distance
    view.move(at[v2])
    view._event('WHEELDOWNMOUSE', 'PRESS', *at[v2])     # navigation passes through
    yield from H.frames(4)
    assert view.rv3d.view_distance > distance * 1.01, (distance, view.rv3d.view_distance)
    assert tool_state() is tool and tool.drawing.curve.controls == [v0, v1, v2]
    view.front()
    yield from H.frames(4)
    yield from view.key('ESC', at[v2])
    yield from wait_tool_ended()
    yield from assert_nothing_left(tool, view, "draw_tool_after_esc.png")
    assert len(stored(obj)) == len(before) and all(
        a[:2] == b[:2] and np.array_equal(a[2], b[2]) for a, b in zip(stored(obj), before))

    # Right click cancels too.
    tool = yield from start()
    yield from click_at(view, at[v3])
    yield from click_at(view, at[v4])
    yield from view.click(at[v4], button='RIGHTMOUSE')
    yield from wait_tool_ended()
    yield from assert_nothing_left(tool, view, "draw_tool_after_rmb.png")
    assert [c[:2] for c in stored(obj)] == [c[:2] for c in before]

    # C closes, Shift+click starts a second curve, Space stores both.
    tool = yield from start()
    for v in (v0, v1, v2):
        yield from click_at(view, at[v])
    yield from view.key('C', at[v2])
    yield from H.frames(2)
    assert tool.drawing.curve.closed
    view.move(at[v3])
    yield from H.frames(2)
    yield from view.click(at[v3], shift=True)
    yield from wait_tool_idle()
    assert [c.controls for c in tool.drawing.finished] == [[v0, v1, v2]]
    assert tool.drawing.curve.controls == [v3]
    yield from click_at(view, at[v4])
    yield from view.key('SPACE', at[v4])
    yield from wait_tool_ended()
    curves = stored(obj)
    assert [c[:2] for c in curves] == [c[:2] for c in before] + [([v0, v1, v2], True),
                                                                 ([v3, v4], False)]
    assert np.allclose(curves[-2][2], lw.trace([v0, v1, v2], closed=True).points, atol=1e-5)
    assert np.allclose(curves[-1][2], lw.trace([v3, v4]).points, atol=1e-5)
    yield from assert_nothing_left(tool, view, "draw_tool_after_space.png")


H.run("test_draw_tool", test)
