"""Operators. Each native stage is prepared (validation + arrays) on the main thread, run on arrays
only (possibly in a worker thread from the UI), then written back to Blender on the main thread."""

import uuid

import bmesh
import bpy
import numpy as np
from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty

from . import constants as C
from . import convert, jobs, pipeline, properties, validate
from .validate import ValidationError


# Last result of a native job, keyed by operator, input arrays and parameters: the redo panel
# (which calls execute()) reuses it instead of recomputing when nothing relevant changed.
_result_cache = {"key": None, "result": None}


class Job:
    """What a native operator does: ``run`` uses arrays only (thread-safe, no bpy);
    ``finish`` writes the result into Blender on the main thread."""

    def __init__(self, key, run, finish):
        self.key, self.run, self.finish = key, run, finish


def _core_poll(cls):
    """Only whether the native core is there: a wrong object is reported by execute()."""
    reason = pipeline.core_error()
    if reason:
        cls.poll_message_set(reason)
        return False
    return True


class NativeJobOperator:
    """Mixin: execute() runs the job synchronously; invoke() runs it in a worker thread with a
    timer, progress and ESC to cancel (in background mode invoke() is execute())."""

    stage = None             # name shown in reports
    _timer = None

    @classmethod
    def poll(cls, context):
        return _core_poll(cls)

    # subclasses: prepare(context) -> Job (raise ValidationError / ValueError)

    def _prepare(self, context):
        pipeline.set_threads(context.scene.livewire_remesh.threads)
        try:
            return self.prepare(context)
        except ValueError as exc:      # ValidationError is one
            self.report({'ERROR'}, str(exc))
            return None

    def _finish(self, context, job, result):
        try:
            job.finish(context, result)
        except ValueError as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        return {'FINISHED'}

    def _failed(self, exc):
        """A native run that raised: a cancel is clean (nothing was changed), else an ERROR."""
        level, message = pipeline.failure_report(self.stage, exc)
        self.report({level}, message)
        return {'CANCELLED'}

    def execute(self, context):
        job = self._prepare(context)
        if job is None:
            return {'CANCELLED'}
        if job.key is not None and _result_cache["key"] == job.key:
            result = _result_cache["result"]
        else:
            try:
                result = job.run(None)
            except Exception as exc:
                if not (isinstance(exc, ValueError) or pipeline.is_cancel(exc)):
                    raise
                return self._failed(exc)
            _result_cache.update(key=job.key, result=result)
        return self._finish(context, job, result)

    def _copy_scene_settings(self, context):
        settings = context.scene.livewire_remesh
        for name in getattr(self, "scene_props", ()):
            if not self.properties.is_property_set(name):
                setattr(self, name, getattr(settings, name))

    def invoke(self, context, event):
        self._copy_scene_settings(context)
        if bpy.app.background or context.window is None:
            return self.execute(context)
        job = self._prepare(context)
        if job is None:
            return {'CANCELLED'}
        if job.key is not None and _result_cache["key"] == job.key:
            return self._finish(context, job, _result_cache["result"])
        self._job = job
        self._bg = jobs.BackgroundJob(job.run, name="livewire_remesh " + self.stage)
        wm = context.window_manager
        wm.progress_begin(0.0, 1.0)
        self._timer = wm.event_timer_add(C.JOB_POLL_INTERVAL, window=context.window)
        context.workspace.status_text_set("Live-wire Remesh: %s running... (Esc to cancel)"
                                          % self.stage)
        wm.modal_handler_add(self)
        self._bg.start()
        return {'RUNNING_MODAL'}

    def _end_modal(self, context):
        wm = context.window_manager
        if self._timer is not None:
            wm.event_timer_remove(self._timer)
            self._timer = None
        wm.progress_end()
        context.workspace.status_text_set(None)

    def modal(self, context, event):
        if event.type == 'ESC':
            # The native side sees the cancel at its next progress call; its result is dropped.
            self._bg.cancel()
            self._end_modal(context)
            self.report({'INFO'}, "%s cancelled: nothing was changed" % self.stage)
            return {'CANCELLED'}
        if event.type == 'TIMER':
            fraction, done = self._bg.poll()
            if fraction is not None:
                context.window_manager.progress_update(fraction)
                step = self._bg.text
                context.workspace.status_text_set(
                    "Live-wire Remesh: %s%s %d%% (Esc to cancel)"
                    % (self.stage, ", " + step if step else "", 100 * fraction))
            if done:
                self._end_modal(context)
                if self._bg.error is not None:
                    return self._failed(self._bg.error)
                _result_cache.update(key=self._job.key, result=self._bg.result)
                return self._finish(context, self._job, self._bg.result)
        if event.type in {'MIDDLEMOUSE', 'WHEELUPMOUSE', 'WHEELDOWNMOUSE', 'TRACKPADPAN',
                          'TRACKPADZOOM', 'MOUSEMOVE'}:
            return {'PASS_THROUGH'}   # let the user look around, not edit
        return {'RUNNING_MODAL'}


# ---------------------------------------------------------------------------------------------
# Shared preparation


def _checked_arrays(obj, op, blender_triangles=False):
    """(V, F, tri_to_poly) of mesh object ``obj``, repaired (validate.mesh_arrays; ``op`` warns
    of each repair) and checked by the core; with ``blender_triangles``, also the loop
    triangles as Blender made them, before any repair."""
    V, F0, tri_to_poly = convert.mesh_to_arrays(obj)
    V, F, notes = validate.mesh_arrays(V, F0, obj.name)
    for note in notes:
        op.report({'WARNING'}, note)
    return (V, F, tri_to_poly, F0) if blender_triangles else (V, F, tri_to_poly)


def _active_mesh(context, op):
    """The active object when it is a mesh; None after ``op`` reported the error."""
    obj = context.active_object
    if obj is None or obj.type != 'MESH':
        op.report({'ERROR'}, "The active object must be a mesh")
        return None
    return obj


class _ListItemOperator:
    """An operator on one item of a list of the active mesh's settings: ``item_list`` is (the
    list, the property holding its active index, the message for a missing item with fields
    name, index, number (from 1) and count); subclasses define ``apply``."""
    bl_options = {'REGISTER', 'UNDO'}

    index: IntProperty(name="Index", default=-1, options={'SKIP_SAVE'},
                       description="Item of the list, counted from 0; -1: the active one")

    def execute(self, context):
        obj = _active_mesh(context, self)
        if obj is None:
            return {'CANCELLED'}
        items, active, missing = self.item_list
        settings = obj.livewire_remesh
        index = getattr(settings, active) if self.index < 0 else self.index
        n = len(getattr(settings, items))
        if not 0 <= index < n:
            self.report({'ERROR'}, missing.format(name=obj.name, index=index, number=index + 1, count=n))
            return {'CANCELLED'}
        return self.apply(context, obj, settings, index)


def _source(context, op):
    """(obj, V, F, tri_to_poly) of the active object, checked by the core."""
    obj = validate.mesh_object(context.active_object)
    return (obj,) + _checked_arrays(obj, op)


def _source_curves(obj, V):
    curves = validate.curves(obj, V)
    if not curves:
        raise ValidationError("'%s' has no live-wire curves: add one in Edit Mode first"
                              % obj.name)
    return curves


def _poly_materials(obj):
    """Material index per polygon when there is more than one slot to carry over (main thread)."""
    if len(obj.data.materials) <= 1:
        return None
    return convert.material_indices(obj.data)


def _remove_object(obj):
    mesh = obj.data
    bpy.data.objects.remove(obj)
    if mesh is not None and mesh.users == 0:
        bpy.data.meshes.remove(mesh)


# ---------------------------------------------------------------------------------------------
# Curves


def _redraw_views(context):
    for window in context.window_manager.windows:
        for area in window.screen.areas:
            if area.type in {'VIEW_3D', 'PROPERTIES'}:
                area.tag_redraw()


def _show_paths(context, obj, paths):
    """Store traced polylines on the object's curves; the curves overlay draws them."""
    convert.store_paths(obj, paths)
    _redraw_views(context)


class LIVEWIRE_REMESH_OT_add_curve(bpy.types.Operator):
    """Add a live-wire curve through the vertices clicked in Edit Mode, in click order"""
    bl_idname = "livewire_remesh.add_curve"
    bl_label = "Add Live-wire Curve"
    bl_options = {'REGISTER', 'UNDO'}

    # SKIP_SAVE: a name given in the redo panel is this curve's only, not the next one's.
    name: StringProperty(name="Name", options={'SKIP_SAVE'},
                         description="Name of the new curve; empty: Curve N")
    closed: BoolProperty(name="Closed", options={'SKIP_SAVE'},
                         description="Close the curve into a loop; unset: the panel's New Curves "
                                     "Closed")
    trace: BoolProperty(name="Trace", default=True,
                        description="Trace the curve right away to show it; off: only its "
                                    "control vertices are stored")
    # The curve this operator made: its redo (undo, then execute again with the same properties)
    # edits that curve, since Edit Mode undo does not take back object data such as curves.
    uid: StringProperty(options={'HIDDEN', 'SKIP_SAVE'})

    def execute(self, context):
        obj = context.active_object
        try:
            validate.mesh_object(obj)
        except ValidationError as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        if obj.mode != 'EDIT':
            self.report({'ERROR'}, "Enter Edit Mode and click the control vertices in order")
            return {'CANCELLED'}
        bm = bmesh.from_edit_mesh(obj.data)
        bm.verts.index_update()
        verts = [e for e in convert.selection_history(bm)
                 if isinstance(e, bmesh.types.BMVert) and e.select]
        if not self.properties.is_property_set("closed"):
            # Fixed on the first run, so that a redo keeps it whatever the scene says then.
            self.closed = context.scene.livewire_remesh.closed
        try:
            indices, closed = pipeline.ordered_control_vertices([v.index for v in verts], self.closed)
        except ValidationError as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        bm.verts.ensure_lookup_table()
        verts = [bm.verts[i] for i in indices]
        curves = obj.livewire_remesh.curves
        if not self.uid:
            self.uid = uuid.uuid4().hex
        index = next((k for k, c in enumerate(curves) if c.uid == self.uid), None)
        if index is None:
            crv = curves.add()
            crv.uid = self.uid
            index = len(curves) - 1
        else:
            crv = curves[index]
            crv.control_vertices.clear()
            crv.path.clear()
        crv.name = self.name or "Curve %d" % (index + 1)
        crv.closed = closed
        for v in verts:
            cv = crv.control_vertices.add()
            cv.index = v.index
            cv.co = v.co
        obj.livewire_remesh.active_curve_index = index
        self.report({'INFO'}, "%s: %d control vertices%s" % (crv.name, len(verts),
                                                              ", closed" if closed else ""))
        if self.trace and pipeline.core_error() is None:
            # Display only: a mesh or curve the core refuses keeps the curve, with a warning.
            try:
                V, F, _ = _checked_arrays(obj, self)
                _show_paths(context, obj, pipeline.trace(V, F, validate.curves(obj, V)))
            except ValueError as exc:
                self.report({'WARNING'}, "Curve added but not traced: %s" % exc)
        _redraw_views(context)
        return {'FINISHED'}


class LIVEWIRE_REMESH_OT_remove_curve(_ListItemOperator, bpy.types.Operator):
    """Remove a live-wire curve"""
    bl_idname = "livewire_remesh.remove_curve"
    bl_label = "Remove Curve"
    item_list = ("curves", "active_curve_index", "No curve {index} on '{name}' (it has {count})")

    def apply(self, context, obj, settings, index):
        settings.curves.remove(index)
        settings.active_curve_index = min(index, len(settings.curves) - 1) if settings.curves else 0
        _redraw_views(context)
        return {'FINISHED'}


class LIVEWIRE_REMESH_OT_select_curve(bpy.types.Operator):
    """Select the control vertices of the active curve (Edit Mode)"""
    bl_idname = "livewire_remesh.select_curve"
    bl_label = "Select Curve Vertices"
    bl_options = {'REGISTER', 'UNDO'}

    def execute(self, context):
        obj = context.active_object
        if obj is None or obj.type != 'MESH' or obj.mode != 'EDIT':
            self.report({'ERROR'}, "Needs a mesh object in Edit Mode")
            return {'CANCELLED'}
        settings = obj.livewire_remesh
        if not 0 <= settings.active_curve_index < len(settings.curves):
            self.report({'ERROR'}, "No active curve")
            return {'CANCELLED'}
        crv = settings.curves[settings.active_curve_index]
        bm = bmesh.from_edit_mesh(obj.data)
        bm.verts.ensure_lookup_table()
        V = np.array([tuple(v.co) for v in bm.verts], dtype=np.float64).reshape(-1, 3)
        try:
            validate.curve(crv, V, obj.name)
        except ValidationError as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        bm.select_history.clear()
        for i in crv.indices():
            bm.verts[i].select = True
            bm.select_history.add(bm.verts[i])
        bm.select_flush_mode()
        bmesh.update_edit_mesh(obj.data)
        return {'FINISHED'}


# ---------------------------------------------------------------------------------------------
# Native stages


class LIVEWIRE_REMESH_OT_measure(NativeJobOperator, bpy.types.Operator):
    """Measure the quality of the active mesh"""
    bl_idname = "livewire_remesh.measure"
    bl_label = "Measure Quality"
    bl_options = {'REGISTER'}
    stage = "quality"

    def prepare(self, context):
        obj, V, F, _ = _source(context, self)
        name, polygons = obj.name, len(obj.data.polygons)

        def finish(context, q):
            properties.store_quality(context.scene.livewire_remesh.quality_input, q, name,
                                     polygons)
        return Job(None, lambda progress: pipeline.quality(V, F), finish)


class LIVEWIRE_REMESH_OT_trace(NativeJobOperator, bpy.types.Operator):
    """Trace the live-wire (anisotropic geodesic) path of every curve of the active mesh"""
    bl_idname = "livewire_remesh.trace"
    bl_label = "Trace Live-wire Curves"
    bl_options = {'UNDO'}       # no redo panel: nothing to adjust, and a redo would block
    stage = "trace"

    def prepare(self, context):
        obj, V, F, _ = _source(context, self)
        curves = _source_curves(obj, V)
        name = obj.name

        def finish(context, paths):
            _show_paths(context, bpy.data.objects[name], paths)
            self.report({'INFO'}, "Traced %d curve(s)" % len(paths))
        return Job(None, lambda progress: pipeline.trace(V, F, curves), finish)


def _place_result(context, src, target, kind, keep_source_visible, keep_earlier):
    """The result beside its source, not in it: earlier results of the same kind made from
    ``src`` are removed (unless ``keep_earlier``) and the new one takes their name, ``src`` is
    hidden (unless ``keep_source_visible``), ``target`` is selected and active. All inside one
    operator, so one undo step."""
    base = target.name
    target.livewire_remesh.source = src
    target.livewire_remesh.result = kind
    if not keep_earlier:
        base = src.name + (C.SEGMENTED_SUFFIX if kind == 'SEGMENTED' else C.REMESHED_SUFFIX)
        for old in [o for o in bpy.data.objects if o is not target
                    and o.livewire_remesh.source == src and o.livewire_remesh.result == kind]:
            _remove_object(old)
        target.name = base
        target.data.name = base
    if context.view_layer.objects.get(src.name) is not None:
        if src.mode == 'EDIT':
            bpy.ops.object.mode_set(mode='OBJECT')
        if not keep_source_visible:
            src.hide_set(True)
    for o in context.view_layer.objects:
        if o.select_get():
            o.select_set(False)
    if context.view_layer.objects.get(target.name) is not None:
        target.select_set(True)
        context.view_layer.objects.active = target


class _ResultJobOperator(NativeJobOperator):
    """A job that writes its result as a new object beside the source (segment, remesh)."""
    keep_source_visible: BoolProperty(name="Keep Source Visible",
                                      description="Leave the source visible; off: hide it")
    keep_earlier: BoolProperty(name="Keep Earlier Results",
                               description="Keep this object's earlier result of the same "
                                           "operation; off: replace it")
    carry_data: BoolProperty(name="Carry UVs and Colours", default=True,
                             description="Carry the UV maps and colour attributes onto the "
                                         "result by projection onto the source; off: the result "
                                         "has none")


class LIVEWIRE_REMESH_OT_segment(_ResultJobOperator, bpy.types.Operator):
    """Split the active mesh along its live-wire curves into segments, written to a new object
    beside it (or in place)"""
    bl_idname = "livewire_remesh.segment"
    bl_label = "Segment Along Curves"
    # No 'REGISTER': a redo panel would rerun the whole job on the main thread, blocking
    # Blender; the parameters live in the sidebar panel instead.
    bl_options = {'UNDO'}
    stage = "segment"
    scene_props = ("segmentation", "in_place", "keep_source_visible", "keep_earlier",
                   "carry_data")

    segmentation: EnumProperty(name="Method", items=properties.SEGMENT_ITEMS,
                               description="Refine: the mesh changes only along the curves; "
                                           "cut: the baseline that cuts faces straight")
    in_place: BoolProperty(name="In Place",
                           description="Replace the active object's mesh; off: write "
                                       "<name>%s beside it" % C.SEGMENTED_SUFFIX)

    def prepare(self, context):
        obj = validate.mesh_object(context.active_object)
        V, F, tri_to_poly, F_blender = _checked_arrays(obj, self, blender_triangles=True)
        if self.in_place and obj.mode == 'EDIT':
            raise ValidationError("Leave Edit Mode to segment '%s' in place" % obj.name)
        curves = _source_curves(obj, V)
        method = self.segmentation
        name, in_place, polygons = obj.name, self.in_place, len(obj.data.polygons)
        source_polygons = dict(convert.polygon_loops(obj.data), tri_to_poly=tri_to_poly)
        poly_mat = _poly_materials(obj)
        corner = convert.read_corner_layers(obj.data) if self.carry_data else None
        from . import core

        def run(progress):
            stages = jobs.Stages(progress, lambda: core.Cancelled("segment cancelled"))
            V2, F2, labels, face_source, vertex_source = pipeline.segment(
                V, F, curves, method=method, progress=stages.step("segmenting", 0.6),
                sources=True)
            stages.step("keeping the faces the curves do not touch", 0.62)
            polys = pipeline.keep_polygons(source_polygons, F_blender, F, F2, labels,
                                           face_source, vertex_source)
            triangles = polys["source_polygon"] < 0
            stages.step("carrying materials", 0.65)
            materials = None
            if poly_mat is not None:
                per_tri = pipeline.carry_materials(poly_mat, V, F, tri_to_poly, V2, F2[polys["triangle"]])
                materials = np.where(triangles, per_tri,
                                     poly_mat[np.maximum(polys["source_polygon"], 0)])
            stages.step("carrying UVs and colours", 0.8)
            corner_values = None
            if corner is not None:
                # Kept polygons keep their own values; triangles take them by projection.
                per_loop = np.empty((len(source_polygons["vertices"]), corner["values"].shape[1]))
                per_loop[corner["loops"]] = corner["values"]
                corner_values = per_loop[np.maximum(polys["source_loop"], 0)]
                if triangles.any():
                    corner_values[polys["corner"] >= 0] = pipeline.carry_corners(
                        corner, V, F, V2, F2[polys["triangle"][triangles]])
            stages.step("measuring", 0.95)
            r = {"V": V2, "F": F2, "labels": labels, "materials": materials,
                 "corner_values": corner_values, "polygons": polys,
                 "q_in": pipeline.quality(V, F), "q_out": pipeline.quality(V2, F2)}
            stages.step("writing the result", 1.0)
            return r

        def finish(context, r):
            pipeline.check_result(r)
            src = bpy.data.objects[name]
            polys = r["polygons"]
            if in_place:
                new_mesh = convert.fill_mesh(bpy.data.meshes.new(src.data.name), r["V"],
                                             polys["vertices"], polys["totals"])
                for mat in src.data.materials:
                    new_mesh.materials.append(mat)
                old = src.data
                src.data = new_mesh
                if old.users == 0:
                    bpy.data.meshes.remove(old)
                src.livewire_remesh.curves.clear()   # their vertex indices no longer apply
                target = src
            else:
                target = convert.new_object_from_arrays(name + C.SEGMENTED_SUFFIX, r["V"],
                                                        polys["vertices"], like=src,
                                                        totals=polys["totals"])
            try:
                n = convert.write_segments(target, r["labels"][polys["triangle"]])
                if r["materials"] is not None:
                    convert.write_material_indices(target.data, r["materials"])
                if r["corner_values"] is not None:
                    convert.write_corner_layers(target.data, corner, r["corner_values"])
            except Exception:
                if not in_place:
                    _remove_object(target)
                raise
            if not in_place:
                _place_result(context, src, target, 'SEGMENTED', self.keep_source_visible,
                              self.keep_earlier)
            settings = context.scene.livewire_remesh
            properties.store_quality(settings.quality_input, r["q_in"],
                                     "" if in_place else name, polygons)
            properties.store_quality(settings.quality_segmented, r["q_out"], target.name,
                                     len(target.data.polygons))
            properties.clear_quality(settings.quality_remeshed)
            settings.hausdorff_percent = -1.0
            _redraw_views(context)
            self.report({'INFO'}, "%s: %d segments" % (target.name, n))

        key = pipeline.digest("segment", name, V, F, F_blender, source_polygons["totals"], curves,
                      method, corner["values"] if corner else 0,
                      repr(corner and corner["layers"]))
        return Job(None if in_place else key, run, finish)


class LIVEWIRE_REMESH_OT_remesh(_ResultJobOperator, bpy.types.Operator):
    """Remesh the active mesh segment by segment, then repair every angle below the minimum
    (and above the maximum) angle. Writes <name>_remeshed beside it; the active object is not
    modified"""
    bl_idname = "livewire_remesh.remesh"
    bl_label = "Live-wire Remesh"
    # No 'REGISTER': a redo panel would rerun the remesh on the main thread (tens of seconds on
    # a big mesh, no progress, no Esc); the parameters live in the sidebar panel instead.
    bl_options = {'UNDO'}
    stage = "remesh"
    scene_props = ("mode", "target_edge_length", "target_vertices", "tolerance", "iterations",
                   "min_angle", "max_angle", "crease_angle", "error_bound", "max_error",
                   "segmentation", "keep_source_visible", "keep_earlier", "carry_data")


    def prepare(self, context):
        obj, V, F, tri_to_poly = _source(context, self)
        labels = convert.read_triangle_labels(obj, tri_to_poly)
        curves = []
        if labels is None and len(obj.livewire_remesh.curves):
            curves = validate.curves(obj, V)
        params = pipeline.RemeshParams(
            mode=self.mode, target_edge_length=self.target_edge_length or None,
            target_vertices=self.target_vertices or None, tolerance=self.tolerance or None,
            iterations=self.iterations, min_angle=pipeline.degrees(self.min_angle),
            max_angle=pipeline.degrees(self.max_angle),
            feature_angle=pipeline.degrees(self.crease_angle),
            max_error=pipeline.max_error_option(self.error_bound, self.max_error))
        method, name, polygons = self.segmentation, obj.name, len(obj.data.polygons)
        made_from = obj.livewire_remesh.source
        made_from = made_from.name if made_from is not None else None
        poly_mat = _poly_materials(obj)
        corner = convert.read_corner_layers(obj.data) if self.carry_data else None
        from . import core

        def run(progress):
            stages = jobs.Stages(progress, lambda: core.Cancelled("remesh cancelled"))
            job = pipeline.remesh_job(V, F, labels, curves, params, method=method, stages=stages)
            stages.step("carrying materials", 0.97)
            materials = pipeline.carry_materials(poly_mat, V, F, tri_to_poly, job.V, job.F)
            stages.step("carrying UVs and colours", 0.99)
            corner_values = pipeline.carry_corners(corner, V, F, job.V, job.F)
            stages.step("writing the result", 1.0)
            return dict(V=job.V, F=job.F, labels=job.labels, small_angle=job.small_angle,
                        wide_angle=job.wide_angle, materials=materials,
                        corner_values=corner_values, report=job.report, job=job)

        def finish(context, r):
            pipeline.check_result(r)
            src = bpy.data.objects[name]
            target = convert.new_object_from_arrays(name + C.REMESHED_SUFFIX, r["V"], r["F"],
                                                    like=src)
            bad = (r["small_angle"] != 0) | (r["wide_angle"] != 0)
            try:
                n = convert.write_segments(target, r["labels"], bad=bad)
                if r["materials"] is not None:
                    convert.write_material_indices(target.data, r["materials"])
                convert.write_int_face_attribute(target.data, C.SMALL_ANGLE_ATTRIBUTE,
                                                 r["small_angle"])
                convert.write_int_face_attribute(target.data, C.WIDE_ANGLE_ATTRIBUTE,
                                                 r["wide_angle"])
                if r["corner_values"] is not None:
                    convert.write_corner_layers(target.data, corner, r["corner_values"])
                    convert.make_active_color(target.data, C.COLOR_ATTRIBUTE)
            except Exception:
                _remove_object(target)
                raise
            target.livewire_remesh.bad_faces = int(bad.sum())
            _place_result(context, src, target, 'REMESHED', self.keep_source_visible,
                          self.keep_earlier)
            settings = context.scene.livewire_remesh
            job = r["job"]
            _store_remesh_quality(settings, job, name, polygons, made_from, labels is not None)
            properties.store_quality(settings.quality_remeshed, job.q_out, target.name,
                                     len(target.data.polygons))
            settings.hausdorff_percent = job.hausdorff
            settings.hausdorff_from = name
            bound = job.bound["max_error_percent"]
            settings.error_bound_percent = -1.0 if bound is None else bound
            missed = pipeline.bound_warning(job.bound)
            if missed:
                self.report({'WARNING'}, "%s: %s" % (target.name, missed))
            for count, side, angle in ((job.bad_angles, "below", params.min_angle),
                                       (job.wide_angles, "above", params.max_angle)):
                if count:
                    self.report({'WARNING'}, "%s: %d triangles still have an angle %s %g degrees "
                                "(red; Select Bad Faces in the panel)"
                                % (target.name, count, side, angle))
            _redraw_views(context)
            self.report({'INFO'}, "%s: %d vertices, %d faces, %d segments"
                        % (target.name, len(r["V"]), len(r["F"]), n))

        key = pipeline.digest("remesh", name, V, F, labels if labels is not None else 0, curves,
                      method, params, corner["values"] if corner else 0,
                      repr(corner and corner["layers"]))
        return Job(key, run, finish)


def _store_remesh_quality(settings, job, name, polygons, made_from, input_segmented):
    """The quality box's Input and Segmented columns after a remesh of ``name``, each naming the
    object it measured: a segmented input is the Segmented column (Input stays when it is the
    object that one was made from); curves segmented inside the remesh make a Segmented column
    of a mesh that was not kept."""
    if input_segmented:
        properties.store_quality(settings.quality_segmented, job.q_in, name, polygons)
        if not (settings.quality_input.valid and settings.quality_input.source == made_from):
            properties.clear_quality(settings.quality_input)
        return
    properties.store_quality(settings.quality_input, job.q_in, name, polygons)
    if job.q_seg is not None:
        properties.store_quality(settings.quality_segmented, job.q_seg, "", job.q_seg["faces"])
    else:
        properties.clear_quality(settings.quality_segmented)


LIVEWIRE_REMESH_OT_remesh.__annotations__.update(properties.remesh_properties())

# ---------------------------------------------------------------------------------------------
# Seeing segments and bad faces


def _segment_view_areas(context):
    if context.area is not None and context.area.type == 'VIEW_3D':
        return [context.area]
    return [a for a in context.screen.areas if a.type == 'VIEW_3D'] if context.screen else []


class LIVEWIRE_REMESH_OT_show_segments(bpy.types.Operator):
    """Show the segment colours: Solid shading coloured by the active colour attribute"""
    bl_idname = "livewire_remesh.show_segments"
    bl_label = "Show Segment Colours"
    bl_options = {'REGISTER'}

    def execute(self, context):
        obj = context.active_object
        if obj is None or obj.type != 'MESH' or \
                obj.data.color_attributes.get(C.COLOR_ATTRIBUTE) is None:
            self.report({'ERROR'}, "The active object has no segment colours: Segment or "
                        "Remesh it first")
            return {'CANCELLED'}
        convert.make_active_color(obj.data, C.COLOR_ATTRIBUTE)
        areas = _segment_view_areas(context)
        if not areas:
            self.report({'ERROR'}, "No 3D view to shade")
            return {'CANCELLED'}
        for area in areas:
            shading = area.spaces.active.shading
            shading.type = 'SOLID'
            shading.color_type = 'VERTEX'    # the UI's "Attribute"
            area.tag_redraw()
        return {'FINISHED'}


class LIVEWIRE_REMESH_OT_select_segment(_ListItemOperator, bpy.types.Operator):
    """Select the faces of this segment in Edit Mode"""
    bl_idname = "livewire_remesh.select_segment"
    bl_label = "Select Segment"
    item_list = ("segments", "active_segment_index", "'{name}' has no segment {number}")

    def apply(self, context, obj, settings, index):
        if obj.mode == 'EDIT':
            # In Edit Mode attribute values are not readable through the mesh.
            bpy.ops.object.mode_set(mode='OBJECT')
        labels = convert.read_int_face_attribute(obj.data, C.SEGMENT_ATTRIBUTE)
        if labels is None:
            self.report({'ERROR'}, "'%s' has no '%s' attribute" % (obj.name, C.SEGMENT_ATTRIBUTE))
            return {'CANCELLED'}
        settings.active_segment_index = index
        item = settings.segments[index]
        n = convert.select_faces(obj, labels == item.label)
        self.report({'INFO'}, "%s: %d faces selected" % (item.name, n))
        return {'FINISHED'}


class LIVEWIRE_REMESH_OT_select_bad_faces(bpy.types.Operator):
    """Select the faces with an angle below Min Angle or above Max Angle in Edit Mode"""
    bl_idname = "livewire_remesh.select_bad_faces"
    bl_label = "Select Bad Faces"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return _core_poll(cls)

    def execute(self, context):
        obj = context.active_object
        try:
            validate.mesh_object(obj)
            V, F, tri_to_poly = convert.mesh_to_arrays(obj)
            if len(F) == 0:
                raise ValidationError("'%s' has no faces" % obj.name)
            settings = context.scene.livewire_remesh
            small, wide = pipeline.bad_flags(V, F, pipeline.degrees(settings.min_angle),
                                             pipeline.degrees(settings.max_angle))
        except ValueError as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        bad = np.zeros(len(obj.data.polygons), dtype=bool)
        bad[tri_to_poly[(small != 0) | (wide != 0)]] = True
        n = convert.select_faces(obj, bad)
        self.report({'INFO'}, "%d faces with an angle below %.4g or above %.4g degrees"
                    % (n, pipeline.degrees(settings.min_angle), pipeline.degrees(settings.max_angle)))
        return {'FINISHED'}


classes = (LIVEWIRE_REMESH_OT_add_curve, LIVEWIRE_REMESH_OT_remove_curve,
           LIVEWIRE_REMESH_OT_select_curve, LIVEWIRE_REMESH_OT_measure,
           LIVEWIRE_REMESH_OT_trace, LIVEWIRE_REMESH_OT_segment, LIVEWIRE_REMESH_OT_remesh,
           LIVEWIRE_REMESH_OT_show_segments, LIVEWIRE_REMESH_OT_select_segment,
           LIVEWIRE_REMESH_OT_select_bad_faces)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)


def unregister():
    _result_cache.update(key=None, result=None)
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
