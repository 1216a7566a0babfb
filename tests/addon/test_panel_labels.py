"""Every text of the sidebar panels fits the default sidebar width at the default UI scale, so that
Blender does not cut it ("Seg...", "Error bo..."); an object's name, on a line of its own, is the
user's and is not measured. The panels' draw() runs on panel_text's recording layout."""

import bpy
import pytest

from addon_helpers import ball_with_curve
from livewire_remesh import operators, ui
from panel_text import Recorder, layout_of, panel_width, text_width, too_wide


def draw_panels(context):
    found = {}
    for cls in ui.classes:
        if not issubclass(cls, bpy.types.Panel):
            continue
        if hasattr(cls, "poll") and not cls.poll(context):
            continue
        found[cls.__name__] = layout_of(cls, context)
    return found


@pytest.fixture(autouse=True)
def empty_result_cache():
    operators._result_cache.update(key=None, result=None)
    yield
    operators._result_cache.update(key=None, result=None)


def _everything_shown():
    """A remeshed result of a segmented mesh: every panel with every part it can show."""
    obj = ball_with_curve("Suzanne")
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    assert bpy.ops.livewire_remesh.remesh(iterations=2) == {'FINISHED'}
    rem = bpy.context.view_layer.objects.active
    rem.livewire_remesh.bad_faces = 12345
    settings = bpy.context.scene.livewire_remesh
    settings.mode = "adaptive"                 # shows Tolerance too
    settings.target_edge_length = 0.0125
    settings.target_vertices = 123456
    return obj, rem


def test_text_width_is_measured():
    """The measure itself: longer texts are wider, and a typical label is tens of pixels."""
    assert 40 < text_width("Segment Along Curves") < 200
    assert text_width("Segment Along Curves") > text_width("Segment")


def test_every_panel_text_fits_the_default_sidebar():
    _, rem = _everything_shown()
    problems = []
    for mode in ('OBJECT', 'EDIT'):
        bpy.ops.object.mode_set(mode=mode)
        panels = draw_panels(bpy.context)
        assert {"LIVEWIRE_REMESH_PT_main", "LIVEWIRE_REMESH_PT_segment",
                "LIVEWIRE_REMESH_PT_remesh", "LIVEWIRE_REMESH_PT_results",
                "LIVEWIRE_REMESH_PT_quality"} <= set(panels)
        for name, rec in panels.items():
            problems += too_wide(rec, panel_width(), "%s (%s Mode)" % (name, mode.title()))
    bpy.ops.object.mode_set(mode='OBJECT')
    assert problems == [], "\n".join(map(str, problems))


def test_a_long_label_is_caught():
    """The check fails where Blender would cut a text: a label or a row too long for the width."""
    rec = Recorder()
    rec.label(text="A label much too long to fit into the sidebar at its default width")
    row = rec.row()
    row.prop(bpy.context.scene.livewire_remesh, "error_bound", text="Error bound on the result")
    row.prop(bpy.context.scene.livewire_remesh, "max_error")
    assert len(too_wide(rec, panel_width(), "test")) == 2
