"""View3D > Sidebar > "Live-wire Remesh"."""

import bpy

from . import constants as C
from . import pipeline


class LIVEWIRE_REMESH_UL_curves(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        row.prop(item, "name", text="", emboss=False, icon='CURVE_BEZCURVE')
        row.label(text="%d pts" % len(item.control_vertices))
        row.prop(item, "closed", text="", icon='MESH_CIRCLE' if item.closed else 'CURVE_PATH',
                 toggle=True)
        op = row.operator("livewire_remesh.remove_curve", text="", icon='X', emboss=False)
        op.index = index


def _core_button(layout, idname, text):
    """An operator button, greyed out when the native core is missing (see the panel's error)."""
    col = layout.column()
    col.enabled = pipeline.core_error() is None
    col.operator(idname, text=text)


def _quality_column(layout, title, q):
    box = layout.box()
    box.label(text="%s%s" % (title, (": " + q.source) if q.valid and q.source else ""))
    if not q.valid:
        box.label(text="not measured")
        return
    col = box.column(align=True)
    for key, label in C.QUALITY_KEYS:
        value = getattr(q, key)
        row = col.row()
        row.label(text=label)
        row.label(text=str(value) if key in C.QUALITY_INT_KEYS else "%.3f" % value)


class LIVEWIRE_REMESH_PT_main(bpy.types.Panel):
    bl_label = "Live-wire Remesh"
    bl_idname = "LIVEWIRE_REMESH_PT_main"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = C.PANEL_CATEGORY

    def draw(self, context):
        layout = self.layout
        settings = context.scene.livewire_remesh
        obj = context.active_object
        error = pipeline.core_error()
        if error:
            layout.label(text=error, icon='ERROR')
        if obj is None or obj.type != 'MESH':
            layout.label(text="Select a mesh object")
            return
        layout.label(text="Curves of %s" % obj.name)
        ob_settings = obj.livewire_remesh
        row = layout.row()
        row.template_list("LIVEWIRE_REMESH_UL_curves", "", ob_settings, "curves", ob_settings,
                          "active_curve_index", rows=3)
        col = row.column(align=True)
        col.operator("livewire_remesh.add_curve", text="", icon='ADD')
        col.operator("livewire_remesh.remove_curve", text="", icon='REMOVE')
        col.operator("livewire_remesh.select_curve", text="", icon='RESTRICT_SELECT_OFF')
        row = layout.row(align=True)
        row.operator("livewire_remesh.draw_curve", text="Draw", icon='GREASEPENCIL')
        sub = row.row(align=True)
        sub.enabled = len(ob_settings.curves) > 0
        sub.operator("livewire_remesh.draw_curve", text="Edit Active",
                     icon='EDITMODE_HLT').curve = ob_settings.active_curve_index
        layout.prop(settings, "closed", text="New curves closed")
        if obj.mode == 'EDIT':
            layout.label(text="Click control vertices in order, then +")
        _core_button(layout, "livewire_remesh.trace", "Trace")

        box = layout.box()
        box.label(text="Segmentation")
        box.prop(settings, "segmentation")
        box.prop(settings, "in_place")
        _core_button(box, "livewire_remesh.segment", "Segment")

        box = layout.box()
        box.label(text="Remesh")
        box.prop(settings, "mode")
        box.prop(settings, "target_edge_length")
        box.prop(settings, "target_vertices")
        if settings.mode == "adaptive":
            box.prop(settings, "tolerance")
        box.prop(settings, "iterations")
        box.prop(settings, "min_angle")
        box.prop(settings, "max_angle")
        box.prop(settings, "crease_angle")
        row = box.row()
        row.prop(settings, "error_bound")
        sub = row.row()
        sub.enabled = settings.error_bound
        sub.prop(settings, "max_error")
        _core_button(box, "livewire_remesh.remesh", "Remesh")


class LIVEWIRE_REMESH_PT_quality(bpy.types.Panel):
    bl_label = "Quality"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = C.PANEL_CATEGORY
    bl_parent_id = "LIVEWIRE_REMESH_PT_main"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        layout = self.layout
        settings = context.scene.livewire_remesh
        _core_button(layout, "livewire_remesh.measure", "Measure Active")
        _quality_column(layout, "Input", settings.quality_input)
        _quality_column(layout, "Segmented", settings.quality_segmented)
        _quality_column(layout, "Remeshed", settings.quality_remeshed)
        if settings.hausdorff_percent >= 0:
            layout.label(text="Hausdorff: %.4f %% of bbox diagonal" % settings.hausdorff_percent)
            if 0 <= settings.error_bound_percent < settings.hausdorff_percent:
                layout.label(text="Above the error bound (%.4f %%)" % settings.error_bound_percent,
                             icon='ERROR')
        else:
            layout.label(text="Hausdorff: not measured")


classes = (LIVEWIRE_REMESH_UL_curves, LIVEWIRE_REMESH_PT_main, LIVEWIRE_REMESH_PT_quality)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)


def unregister():
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
