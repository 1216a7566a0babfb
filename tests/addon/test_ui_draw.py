"""Panels and the curve list drawn into a recording layout (no window under -b): every property
and operator they reference must exist."""

import types

import bpy
import pytest

from addon_helpers import make_mesh_object, select_in_order


class RecordingLayout:
    def __init__(self, log):
        self.log = log
        self.enabled = True
        self.active = True
        self.ui_units_x = 0

    def _child(self, *a, **k):
        return RecordingLayout(self.log)
    row = column = box = split = _child

    def label(self, text="", icon='NONE', **k):
        self.log.append(("label", text))

    def prop(self, data, prop, **k):
        assert prop in data.bl_rna.properties, "%s has no property %r" % (data, prop)
        self.log.append(("prop", prop))

    def operator(self, idname, **k):
        module, name = idname.split(".")
        assert hasattr(bpy.types, "%s_OT_%s" % (module.upper(), name)), idname
        self.log.append(("operator", idname))
        return types.SimpleNamespace()

    def separator(self):
        pass

    def template_list(self, listtype, list_id, data, prop, active_data, active_prop, **k):
        assert hasattr(bpy.types, listtype)
        assert prop in data.bl_rna.properties and active_prop in active_data.bl_rna.properties
        self.log.append(("list", prop))


def draw(panel_cls, context):
    log = []
    # A stand-in for the panel instance: its layout, and the panel's own drawing (ui._Sidebar.draw).
    stand_in = type("P", (), {"layout": RecordingLayout(log), "draw_panel": getattr(panel_cls, "draw_panel", None)})
    panel_cls.draw(stand_in(), context)
    return log


@pytest.mark.parametrize("mode", ["uniform", "adaptive"])
def test_panels_draw(mode):
    from livewire_remesh import ui
    obj = make_mesh_object()
    select_in_order(obj, [0, 1, 2])
    bpy.ops.livewire_remesh.add_curve()
    bpy.context.scene.livewire_remesh.mode = mode
    log = []
    for panel in (ui.LIVEWIRE_REMESH_PT_main, ui.LIVEWIRE_REMESH_PT_segment,
                  ui.LIVEWIRE_REMESH_PT_remesh, ui.LIVEWIRE_REMESH_PT_results):
        log += draw(panel, bpy.context)
    ops = {x[1] for x in log if x[0] == "operator"}
    assert {"livewire_remesh.add_curve", "livewire_remesh.remove_curve",
            "livewire_remesh.trace", "livewire_remesh.segment", "livewire_remesh.remesh"} <= ops
    assert ("label", "Click vertices, then +") in log
    assert ("prop", "tolerance") in log if mode == "adaptive" else ("prop", "tolerance") not in log
    log = draw(ui.LIVEWIRE_REMESH_PT_quality, bpy.context)
    assert ("label", "Hausdorff: not measured") in log
    crv = obj.livewire_remesh.curves[0]
    log = []
    ui.LIVEWIRE_REMESH_UL_curves.draw_item(None, bpy.context, RecordingLayout(log), obj, crv, 0,
                                           obj.livewire_remesh, "active_curve_index", 0)
    assert ("prop", "name") in log and ("prop", "closed") in log


def test_panel_without_mesh():
    from livewire_remesh import ui
    log = draw(ui.LIVEWIRE_REMESH_PT_main, bpy.context)
    assert ("label", "Select a mesh object") in log


def test_object_mode_hint_and_segment_list():
    """In Object Mode the panel says how to start; a segmented result lists its segments."""
    from livewire_remesh import constants as C, convert, ui
    import numpy as np
    obj = make_mesh_object("Seg", kind="grid")
    log = draw(ui.LIVEWIRE_REMESH_PT_main, bpy.context)
    assert ("label", "Tab: draw in Edit Mode") in log
    assert ("label", "No segments yet") in draw(ui.LIVEWIRE_REMESH_PT_results, bpy.context)
    convert.write_segments(obj, (np.arange(len(obj.data.polygons)) % 2).astype(np.int32))
    log = draw(ui.LIVEWIRE_REMESH_PT_results, bpy.context)
    assert ("list", "segments") in log and ("operator", "livewire_remesh.show_segments") in log
    item = obj.livewire_remesh.segments[0]
    log = []
    ui.LIVEWIRE_REMESH_UL_segments.draw_item(None, bpy.context, RecordingLayout(log), obj, item,
                                             0, obj.livewire_remesh, "active_segment_index", 0)
    assert ("prop", "color") in log and ("label", "#1: %d faces" % item.faces) in log
    assert ("operator", "livewire_remesh.select_segment") in log
    assert C.COLOR_ATTRIBUTE in obj.data.color_attributes


def test_quality_box_shows_measures():
    from livewire_remesh import ui
    obj = make_mesh_object("Q")
    bpy.ops.livewire_remesh.measure()
    log = draw(ui.LIVEWIRE_REMESH_PT_quality, bpy.context)
    labels = [x[1] for x in log if x[0] == "label"]
    assert "Input" in labels and "Q" in labels and "Angle min" in labels
    assert str(len(obj.data.polygons)) in labels        # all triangles: one count
