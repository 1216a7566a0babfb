"""The "Live-wire" tool of Edit Mode's toolbar on a subdivided Suzanne, driven by simulated mouse
moves and clicks at the screen positions of chosen vertices: clicks, Backspace, closing on the
first vertex, Enter; then the stored curve, the screenshot of the live path, and undo (Ctrl+Z).

    xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup --enable-event-simulate \
        --python tests/ui/test_draw_edit_mode.py -- --out build/ui
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import ui_harness as H  # noqa: E402

OUT = H.args().out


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
    lw = H.core.LiveWire(V, F)
    lw.trace([v0, v1, v2, v4], closed=True)    # all on one part of the mesh
    at = {v: (round(xy[v][0]), round(xy[v][1])) for v in (v0, v1, v2, v3, v4)}

    # The tool's keymap starts the operator on the first click.
    view.move(at[v0])
    yield from H.frames(2)
    yield from view.click(at[v0])
    yield from H.wait_tool_idle()
    tool = H.tool_state()
    assert tool.session.curve.controls == [v0], tool.session.curve.controls
    for v in (v1, v2, v3):
        view.move(at[v])
        yield from H.frames(2)
        yield from view.click(at[v])
        yield from H.wait_tool_idle()
    assert tool.session.curve.controls == [v0, v1, v2, v3], tool.session.curve.controls
    yield from view.key('BACK_SPACE', at[v3])
    yield from H.frames(2)
    assert tool.session.curve.controls == [v0, v1, v2]

    # Hover v4: the live path v2 -> v4 is drawn where the path projects.
    view.move(at[v4])
    yield from H.wait_tool_idle()
    assert tool.hover == v4, (tool.hover, v4)
    yield from H.frames(4)
    shot = view.screenshot(os.path.join(OUT, "draw_edit_mode_live.png"))
    lw.seed(v2)
    expected = lw.path_to(v4).points
    check_live_path_pixels(view, obj, shot, expected)

    yield from view.click(at[v4])
    yield from H.wait_tool_idle()
    view.move(at[v0])
    yield from H.frames(2)
    yield from view.click(at[v0])                 # the first vertex again: closes the loop
    yield from H.wait_tool_idle()
    assert tool.session.curve.closed and tool.session.curve.controls == [v0, v1, v2, v4]
    yield from view.key('RET', at[v0])
    yield from H.until(lambda: not H.draw_tool._active, 30, "the tool to end")
    yield from H.frames(4)

    curves = obj.livewire_remesh.curves
    assert len(curves) == 1, len(curves)
    crv = curves[0]
    assert crv.indices() == [v0, v1, v2, v4] and crv.closed
    path = np.array([p.co for p in crv.path])
    traced = lw.trace([v0, v1, v2, v4], closed=True).points
    assert path.shape == traced.shape and np.allclose(path, traced, atol=1e-5)
    assert np.allclose([tuple(cv.co) for cv in crv.control_vertices], V[[v0, v1, v2, v4]],
                       atol=1e-6)
    # Nothing of the tool is left: no handler, and none of its colour on screen.
    assert not H.draw_tool._active
    shot = view.screenshot(os.path.join(OUT, "draw_edit_mode_after.png"))
    assert H.yellow_mask(view.region_pixels(shot)).sum() < 5

    # One undo step takes the whole drawing back.
    yield from view.key('Z', at[v0], ctrl=True)
    yield from H.frames(6)
    obj = bpy.data.objects["Suzanne"]
    assert len(obj.livewire_remesh.curves) == 0, "undo left %d curves" % len(
        obj.livewire_remesh.curves)
    yield from view.key('Z', at[v0], ctrl=True, shift=True)
    yield from H.frames(6)
    assert len(bpy.data.objects["Suzanne"].livewire_remesh.curves) == 1, "redo"


def check_live_path_pixels(view, obj, shot, expected):
    """Yellow pixels lie on the projection of the expected path, and the projection is
    covered by them."""
    mask = H.yellow_mask(view.region_pixels(shot))
    ys, xs = np.nonzero(mask)
    assert len(xs) > 30, "live path not on screen (%d yellow pixels)" % len(xs)
    proj = view.project(expected, obj.matrix_world)
    assert all(p is not None for p in proj)
    centres = np.stack([xs + 0.5, ys + 0.5], axis=1)
    near = H.polyline_distance(proj, centres) <= 3.0
    assert near.mean() > 0.95, "%.1f%% of yellow pixels off the path" % (100 * (1 - near.mean()))
    samples = H.sample_polyline(proj)
    yx = np.stack([ys, xs], axis=1)
    covered = [np.any((np.abs(yx[:, 0] + 0.5 - s[1]) <= 3) & (np.abs(yx[:, 1] + 0.5 - s[0]) <= 3))
               for s in samples]
    assert np.mean(covered) > 0.8, "only %.0f%% of the path drawn" % (100 * np.mean(covered))


H.run("test_draw_edit_mode", test)
