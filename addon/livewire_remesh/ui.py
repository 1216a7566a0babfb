"""View3D > Sidebar > "Live-wire Remesh", and the add-on's entries in the Object and Edit Mode
Mesh menus (where F3 search finds them)."""

import bpy

from . import constants as C
from . import pipeline


class LIVEWIRE_REMESH_UL_curves(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        # The name gets its share of the row (an even share among the row's items cuts it); the
        # list's "-" button removes the active curve.
        split = layout.split(factor=C.CURVE_NAME_SHARE, align=True)
        split.prop(item, "name", text="", emboss=False, icon='CURVE_BEZCURVE')
        row = split.row(align=True)
        row.label(text="%d pts" % len(item.control_vertices))
        row.prop(item, "closed", text="", icon='MESH_CIRCLE' if item.closed else 'CURVE_PATH',
                 toggle=True)


class LIVEWIRE_REMESH_UL_segments(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index):
        row = layout.row(align=True)
        swatch = row.row()
        swatch.ui_units_x = 1.5
        swatch.enabled = context.mode != 'EDIT_MESH'    # repainted in Object Mode only
        swatch.prop(item, "color", text="")
        # "#k" and the count: "Segment k  N faces" does not fit the default sidebar width.
        row.label(text="#%d: %d faces" % (index + 1, item.faces))
        op = row.operator("livewire_remesh.select_segment", text="", icon='RESTRICT_SELECT_OFF',
                          emboss=False)
        op.index = index


def _core_button(layout, idname, text, icon='NONE'):
    """An operator button, greyed out when the native core is missing (see the panel's error)."""
    col = layout.column()
    col.enabled = pipeline.core_error() is None
    col.operator(idname, text=text, icon=icon)


class _Sidebar:
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = C.PANEL_CATEGORY

    def draw(self, context):
        """Every panel draws the scene's settings: draw_panel(layout, settings, context)."""
        self.draw_panel(self.layout, context.scene.livewire_remesh, context)


def _mesh(context):
    obj = context.active_object
    return obj if obj is not None and obj.type == 'MESH' else None


class _MeshSubPanel(_Sidebar):
    """A sub-panel of the main one, shown for a mesh object."""
    bl_parent_id = "LIVEWIRE_REMESH_PT_main"

    @classmethod
    def poll(cls, context):
        return _mesh(context) is not None


class LIVEWIRE_REMESH_PT_main(_Sidebar, bpy.types.Panel):
    bl_label = "Live-wire Remesh"
    bl_idname = "LIVEWIRE_REMESH_PT_main"

    def draw_panel(self, layout, settings, context):
        obj = _mesh(context)
        error = pipeline.core_error()
        if error:
            layout.label(text=error, icon='ERROR')
        if obj is None:
            layout.label(text="Select a mesh object")
            return
        # The object's name on a line of its own: the panel's words fit the sidebar, a long name
        # is cut as everywhere in Blender.
        layout.label(text=obj.name, icon='OUTLINER_OB_MESH')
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
        if obj.mode == 'EDIT':
            layout.label(text="Click vertices, then +", icon='INFO')
        else:
            layout.label(text="Tab: draw in Edit Mode", icon='INFO')
        row = layout.row()
        row.prop(settings, "closed", text="Closed")
        row.prop(settings, "show_curves", text="Show", icon='HIDE_OFF')
        _core_button(layout, "livewire_remesh.trace", "Trace")


class LIVEWIRE_REMESH_PT_segment(_MeshSubPanel, bpy.types.Panel):
    bl_label = "Segment"

    def draw_panel(self, layout, settings, context):
        layout.row().prop(settings, "segmentation", expand=True)
        layout.prop(settings, "in_place")
        _core_button(layout, "livewire_remesh.segment", "Segment Along Curves")


class LIVEWIRE_REMESH_PT_remesh(_MeshSubPanel, bpy.types.Panel):
    bl_label = "Remesh"

    def draw_panel(self, layout, settings, context):
        col = layout.column(align=True)
        col.prop(settings, "mode", text="")
        col.prop(settings, "target_edge_length")
        col.prop(settings, "target_vertices")
        if settings.mode == "adaptive":
            col.prop(settings, "tolerance")
        col.prop(settings, "iterations")
        col = layout.column(align=True)
        col.prop(settings, "min_angle")
        col.prop(settings, "max_angle")
        col.prop(settings, "crease_angle")
        row = layout.row(align=True)
        row.prop(settings, "error_bound", text="")
        sub = row.row(align=True)
        sub.enabled = settings.error_bound
        sub.prop(settings, "max_error")
        _core_button(layout, "livewire_remesh.remesh", "Live-wire Remesh", icon='MOD_REMESH')


class LIVEWIRE_REMESH_PT_results(_MeshSubPanel, bpy.types.Panel):
    bl_label = "Results"

    def draw_panel(self, layout, settings, context):
        obj = _mesh(context)
        col = layout.column(align=True)
        col.prop(settings, "keep_source_visible")
        col.prop(settings, "keep_earlier")
        col.prop(settings, "carry_data")
        layout.prop(settings, "threads")
        ob_settings = obj.livewire_remesh
        if ob_settings.source is not None:
            row = layout.row()
            row.label(text="Made from")
            row.label(text=ob_settings.source.name, icon='OBJECT_DATA')
        if not len(ob_settings.segments):
            layout.label(text="No segments yet")
            return
        layout.template_list("LIVEWIRE_REMESH_UL_segments", "", ob_settings, "segments",
                             ob_settings, "active_segment_index", rows=3)
        col = layout.column(align=True)
        col.operator("livewire_remesh.show_segments", text="Show Colours", icon='COLOR')
        sub = col.column(align=True)
        sub.enabled = pipeline.core_error() is None
        sub.operator("livewire_remesh.select_bad_faces", text="Select Bad Faces",
                     icon='RESTRICT_SELECT_OFF')
        if ob_settings.bad_faces > 0:
            layout.label(text="%d bad faces (red)" % ob_settings.bad_faces, icon='ERROR')
        elif ob_settings.bad_faces == 0:
            layout.label(text="No bad faces", icon='CHECKMARK')


def quality_title(title, q):
    """(heading, object name or None) of a quality column: what it measured, truthfully."""
    if not q.valid:
        return title, None
    return (title, q.source) if q.source else ("%s (not kept)" % title, None)


def _quality_column(layout, title, q):
    box = layout.box()
    heading, name = quality_title(title, q)
    box.label(text=heading)
    if name:
        box.label(text=name, icon='OBJECT_DATA')
    if not q.valid:
        box.label(text="not measured")
        return
    col = box.column(align=True)
    for key, label in C.QUALITY_KEYS:
        value = getattr(q, key)
        row = col.row()
        row.label(text=label)
        if key == "faces":
            # Faces as Blender counts them; the core measures their triangles.
            faces = q.polygons if q.polygons >= 0 else value
            row.label(text="%d (%d tris)" % (faces, value) if faces != value else str(value))
        else:
            # Three decimals below 10 (qualities, ratios), one above (angles, percentages).
            row.label(text=str(value) if key in C.QUALITY_INT_KEYS else
                      "%.3f" % value if abs(value) < 10 else "%.1f" % value)


class LIVEWIRE_REMESH_PT_quality(_Sidebar, bpy.types.Panel):
    bl_label = "Quality"
    bl_parent_id = "LIVEWIRE_REMESH_PT_main"
    bl_options = {'DEFAULT_CLOSED'}

    def draw_panel(self, layout, settings, context):
        _core_button(layout, "livewire_remesh.measure", "Measure Active")
        _quality_column(layout, "Input", settings.quality_input)
        _quality_column(layout, "Segmented", settings.quality_segmented)
        _quality_column(layout, "Remeshed", settings.quality_remeshed)
        if settings.hausdorff_percent < 0:
            layout.label(text="Hausdorff: not measured")
            return
        col = layout.column(align=True)
        col.label(text="Hausdorff distance from")
        col.label(text=settings.hausdorff_from, icon='OBJECT_DATA')
        col.label(text="%.4f %% of the diagonal" % settings.hausdorff_percent)
        bound = settings.error_bound_percent
        if bound < 0:
            col.label(text="No error bound")
        elif settings.hausdorff_percent <= bound:
            col.label(text="Within bound (%.3f %%)" % bound, icon='CHECKMARK')
        else:
            col.label(text="Above bound (%.3f %%)" % bound, icon='ERROR')


class LIVEWIRE_REMESH_MT_menu(bpy.types.Menu):
    bl_label = "Live-wire Remesh"
    bl_idname = "LIVEWIRE_REMESH_MT_menu"

    def draw(self, context):
        layout = self.layout
        obj = context.active_object
        if obj is not None and obj.mode == 'EDIT':
            layout.operator("livewire_remesh.add_curve", icon='ADD')
        layout.operator("livewire_remesh.trace")
        layout.operator("livewire_remesh.segment")
        layout.operator("livewire_remesh.remesh", icon='MOD_REMESH')
        layout.separator()
        layout.operator("livewire_remesh.show_segments")
        layout.operator("livewire_remesh.select_bad_faces")
        layout.operator("livewire_remesh.measure")


def _menu_entry(self, context):
    self.layout.separator()
    self.layout.menu(LIVEWIRE_REMESH_MT_menu.bl_idname)


# The Object menu (Object Mode) and the Mesh menu (Edit Mode).
MENUS = ("VIEW3D_MT_object", "VIEW3D_MT_edit_mesh")

classes = (LIVEWIRE_REMESH_UL_curves, LIVEWIRE_REMESH_UL_segments, LIVEWIRE_REMESH_PT_main,
           LIVEWIRE_REMESH_PT_segment, LIVEWIRE_REMESH_PT_remesh, LIVEWIRE_REMESH_PT_results,
           LIVEWIRE_REMESH_PT_quality, LIVEWIRE_REMESH_MT_menu)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)
    for menu in MENUS:
        getattr(bpy.types, menu).append(_menu_entry)


def unregister():
    for menu in MENUS:
        getattr(bpy.types, menu).remove(_menu_entry)
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
