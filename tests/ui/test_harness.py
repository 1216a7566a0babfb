"""The harness itself in a real window: the first simulated click reaches the 3D view's keymap
(it selects), simulated moves, clicks and keys (with modifiers) reach a modal operator at the window positions of the region coordinates given, and the screenshot
shows Suzanne where her vertices project."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import ui_harness as H  # noqa: E402

OUT = H.args().out
EVENTS = []


class UITEST_OT_record_events(bpy.types.Operator):
    """Records the events it sees until Esc (a stand-in for a tool's modal operator)."""
    bl_idname = "uitest.record_events"
    bl_label = "Record events"

    def invoke(self, context, event):
        context.window_manager.modal_handler_add(self)
        return {'RUNNING_MODAL'}

    def modal(self, context, event):
        if event.type in {'MOUSEMOVE', 'LEFTMOUSE', 'BACK_SPACE', 'ESC'}:
            EVENTS.append((event.type, event.value, event.mouse_x, event.mouse_y, event.shift))
        return {'FINISHED'} if event.type == 'ESC' else {'RUNNING_MODAL'}


def test():
    bpy.utils.register_class(UITEST_OT_record_events)
    view = H.View()
    obj = H.subdivided_suzanne()
    view.front()
    yield from H.frames(4)
    V, F = H.mesh_arrays(obj)
    candidates, xy = H.pickable_vertices(view, obj, V, F)
    assert len(candidates) > 50, "too few pickable vertices: %d" % len(candidates)

    # The region's keymaps get the first click: a click on Suzanne selects her, one beside her
    # deselects.
    (v,) = H.choose([(0.5, 0.5)], candidates, xy, view.region)
    at = (round(xy[v][0]), round(xy[v][1]))
    obj.select_set(False)
    yield from view.click(at)
    assert obj.select_get(), "a click on Suzanne did not select her"
    yield from view.click((15, 15))
    assert not obj.select_get(), "a click beside Suzanne did not deselect her"

    with view.override():
        bpy.ops.uitest.record_events('INVOKE_DEFAULT')
    wx, wy = view.region.x + at[0], view.region.y + at[1]
    view.move(at)
    yield from H.frames(2)
    yield from view.click(at, shift=True)
    yield from view.key('BACK_SPACE', at)
    yield from view.key('ESC', at)
    seen = [e for e in EVENTS if e[0] != 'MOUSEMOVE']
    assert seen == [('LEFTMOUSE', 'PRESS', wx, wy, True), ('LEFTMOUSE', 'RELEASE', wx, wy, True),
                    ('BACK_SPACE', 'PRESS', wx, wy, False),
                    ('BACK_SPACE', 'RELEASE', wx, wy, False),
                    ('ESC', 'PRESS', wx, wy, False)], seen
    assert ('MOUSEMOVE', 'NOTHING', wx, wy, False) in EVENTS, EVENTS

    # Her pixels differ from the background's (what a corner of the region shows).
    shot = view.region_pixels(view.screenshot(os.path.join(OUT, "harness.png")))
    assert shot.shape[:2] == (view.region.height, view.region.width), shot.shape
    background = shot[5, 5, :3]
    inside = [shot[int(xy[c][1]), int(xy[c][0]), :3] for c in candidates[::10]]
    differs = [np.abs(p - background).max() > 0.05 for p in inside]
    # Silhouette and crease vertices may show a pixel as dark as the background.
    assert np.mean(differs) > 0.75, "Suzanne is not where she projects in the screenshot"
    mask = H.color_mask(shot, background, 0.02)
    assert 0.3 < mask.mean() < 0.99, "the screenshot is uniform (%.2f background)" % mask.mean()


H.run("test_harness", test)
