"""The live-wire drawing tool: ``livewire_remesh.draw_curve`` (a modal operator in the 3D view)
and the "Live-wire" tool of Edit Mode's toolbar that starts it.

At tool start the main thread only reads the mesh into arrays, one read per event-loop tick
(convert.face_reads; in Edit Mode the edit mesh itself, in slices, as many per tick as fit in a
few milliseconds: convert.edit_mesh_reads), so no handler holds Blender for long; a worker
thread then makes the triangles of what was read, checks them and builds the mesh's LiveWire
and its RayCaster (the last ones are kept for the next start on the same mesh). Each click
seeds the LiveWire in another thread (live_drawing.SeedWorker), and the paths drawn and stored
are the native LiveWire's. Picking (the native ray cast on the same triangles the LiveWire has,
so indices agree) and drawing are the only work done here.
"""

import time
import traceback

import bpy
import gpu
import numpy as np
from bpy.props import IntProperty
from bpy_extras import view3d_utils
from gpu_extras.batch import batch_for_shader
from mathutils import Vector

from . import constants as C
from . import convert, jobs, live_drawing, operators, pipeline, validate
from .validate import ValidationError

STATUS_KEYS = ("LMB: add point  |  LMB on a point: drag it (first point: close)  |  "
               "drag a stored curve's point: edit that curve  |  "
               "Ctrl LMB: insert point  |  Shift LMB: new curve  |  C: close/open  |  "
               "Backspace: remove last  |  Enter/Space: confirm  |  Esc/RMB: cancel  |  "
               "MMB/wheel/numpad: navigate")

# Events the 3D view keeps while the tool runs (looking around, not editing).
NAVIGATION = {'MIDDLEMOUSE', 'WHEELUPMOUSE', 'WHEELDOWNMOUSE', 'WHEELINMOUSE',
              'WHEELOUTMOUSE', 'TRACKPADPAN', 'TRACKPADZOOM', 'MOUSEROTATE', 'MOUSESMARTZOOM'}
CONFIRM = {'RET', 'NUMPAD_ENTER', 'SPACE'}
CANCEL = {'ESC', 'RIGHTMOUSE'}

# The tool runs at most once at a time; its state lives here (not on the operator) so that a
# file load, an unregister or a failure can always take its draw handler and texts away.
_active = []
# The last mesh prepared: (key, Prepared), the key being the object's name and the digest of its
# arrays as read. One tuple, so a worker reading it never sees half of an update.
_built = {"last": None}
# Per-event handler times of the last run (seconds), for bench/ and the UI tests; timer ticks
# also by what they did ("TIMER reading the faces", "TIMER ready", ...).
last_stats = {}
# The mesh reads of the last run's start, per timer tick: [(what, how many or None, seconds,
# this thread's CPU seconds)].
last_reads = []


def _is_navigation(event):
    return (event.type in NAVIGATION or event.type.startswith('NDOF')
            or event.type.startswith('NUMPAD_') and event.type != 'NUMPAD_ENTER')


def _shader(*names):
    """The first built-in shader of ``names`` this Blender has (names differ between 3.x and
    4.x+; test what exists, not the version)."""
    for name in names:
        try:
            return gpu.shader.from_builtin(name)
        except (ValueError, KeyError, SystemError):
            continue
    raise RuntimeError("no built-in shader among %s" % (names,))


def _line_shader():
    return _shader('POLYLINE_UNIFORM_COLOR', '3D_POLYLINE_UNIFORM_COLOR')


def _point_shader():
    return _shader('POINT_UNIFORM_COLOR', 'UNIFORM_COLOR', '3D_UNIFORM_COLOR')


def _depth_biased(projection, view_distance):
    """The projection pulled slightly toward the viewer, so a line lying on the surface wins the
    depth test against it (Blender's own polygon offset for edit-mode wires does the same)."""
    m = projection.copy()
    if m[3][3] > 0.5:   # orthographic
        m[2][3] -= 1e-5 * view_distance
    else:
        m[2][3] *= 1.0 + 0.0025
    return m


def _segments(polylines):
    """Line-list vertices (2k x 3 float32) of polylines (each n x 3)."""
    parts = [np.stack([p[:-1], p[1:]], axis=1).reshape(-1, 3) for p in polylines if len(p) >= 2]
    if not parts:
        return None
    return np.ascontiguousarray(np.concatenate(parts), dtype=np.float32)


# Colours: the live path, the pieces of the curve being drawn, curves finished in this run.
COLOR_LIVE = (1.0, 1.0, 0.0, 1.0)
COLOR_CURVE = (1.0, 0.45, 0.0, 1.0)
COLOR_FINISHED = (0.2, 0.75, 1.0, 1.0)
COLOR_POINT = (1.0, 1.0, 1.0, 1.0)
COLOR_FIRST = (0.2, 1.0, 0.3, 1.0)
HIDDEN_ALPHA = 0.3
LINE_WIDTH = 3.0
POINT_SIZE = 8.0


class _Tool:
    """Everything one run of the tool holds. Plain Python: the draw callback and the clean-up
    never touch the operator, which Blender may have freed."""

    def __init__(self, context, obj, V, reads, faces, region, edit_index):
        self.obj_name = obj.name
        self.V, self.F = V, None     # V None: the reads give it (Edit Mode)
        self.reads = reads           # the mesh reads under way, until the worker starts
        # Seconds of reading per timer tick past its first read (0: one read per tick).
        self.budget = C.EDIT_READ_BUDGET if V is None else 0.0
        self.read_ticks = []
        self.faces = faces
        self.window, self.area, self.region = context.window, context.area, region
        self.workspace = context.workspace
        self.edit_index = edit_index
        self.drawing = None
        self.caster = None
        self.build = None
        self.hover = None
        self.pressed = None          # control vertex index under a left press
        self.reopen = None           # (curve, control index, vertex) a drag from the press opens
        self.dragged = False
        self.confirming = False
        self.pending_click = None
        self.handle = None
        self.timer = None
        self.ended = False
        self.draw_data = {}
        self.batches = None
        self.length = 0.0
        self.stats = {}
        self.draw_error = None

    # -- set-up and clean-up --------------------------------------------------------------------

    def start(self, context):
        wm = context.window_manager
        self.handle = bpy.types.SpaceView3D.draw_handler_add(_draw, (self,), 'WINDOW',
                                                             'POST_VIEW')
        self.timer = wm.event_timer_add(0.02, window=self.window)
        self.window.cursor_modal_set('CROSSHAIR')
        _active.append(self)

    def end(self):
        """Idempotent; safe after a file load freed the window (every step guarded)."""
        if self.ended:
            return
        self.ended = True
        if self in _active:
            _active.remove(self)
        if self.handle is not None:
            bpy.types.SpaceView3D.draw_handler_remove(self.handle, 'WINDOW')
            self.handle = None
        if self.drawing is not None:
            self.drawing.stop()
        if self.build is not None:
            self.build.cancel()    # stops at its next stage; its result is dropped
        if self.reads is not None:
            self.reads.close()
            self.reads = None
        for step in (lambda: bpy.context.window_manager.event_timer_remove(self.timer),
                     lambda: self.window.cursor_modal_restore(),
                     lambda: self.workspace.status_text_set(None),
                     lambda: self.area.header_text_set(None),
                     lambda: self.area.tag_redraw()):
            try:
                step()
            except (ReferenceError, AttributeError, RuntimeError, TypeError, ValueError):
                pass     # the window or area is gone (file load): nothing left to reset
        self.timer = None
        last_stats.clear()
        last_stats.update({k: list(v) for k, v in self.stats.items()})
        last_reads[:] = self.read_ticks

    def record(self, kind, seconds):
        self.stats.setdefault(kind, []).append(seconds)

    # -- picking ------------------------------------------------------------------------------

    def matrix(self):
        return bpy.data.objects[self.obj_name].matrix_world

    def region_coord(self, event):
        """The cursor in the tool's region, or None outside it."""
        x, y = event.mouse_x - self.region.x, event.mouse_y - self.region.y
        if 0 <= x < self.region.width and 0 <= y < self.region.height:
            return (x, y)
        return None

    def to_screen(self, indices, M):
        rv3d = self.region.data
        return [view3d_utils.location_3d_to_region_2d(self.region, rv3d,
                                                      M @ Vector(self.V[i])) for i in indices]

    def pick(self, coord):
        """The mesh vertex under the cursor: the ray's first hit, then that triangle's corner
        nearest to the cursor on screen."""
        rv3d = self.region.data
        M = self.matrix()
        origin = view3d_utils.region_2d_to_origin_3d(self.region, rv3d, coord)
        direction = view3d_utils.region_2d_to_vector_3d(self.region, rv3d, coord)
        inv = M.inverted_safe()
        hit = self.caster.cast(inv @ origin, inv.to_3x3() @ direction)
        if hit is None:
            return None
        corners = [int(v) for v in self.F[hit[0]]]
        k = live_drawing.nearest_within(self.to_screen(corners, M), coord, float("inf"))
        return None if k is None else corners[k]

    def control_at(self, coord):
        """Index (into the controls) of the control vertex within the snap radius, or None."""
        controls = self.drawing.curve.controls
        radius = C.DRAW_SNAP_PIXELS * bpy.context.preferences.view.ui_scale
        return live_drawing.nearest_within(self.to_screen(controls, self.matrix()), coord,
                                           radius)

    def stored_control_at(self, coord):
        """(curve index, control index) of the stored curve's control vertex within the snap
        radius of coord (the nearest), or None."""
        obj = bpy.data.objects[self.obj_name]
        radius = C.DRAW_SNAP_PIXELS * bpy.context.preferences.view.ui_scale
        best, best_d = None, None
        for k, crv in enumerate(obj.livewire_remesh.curves):
            controls = [i for i in crv.indices() if 0 <= i < len(self.V)]
            screen = self.to_screen(controls, self.matrix())
            i = live_drawing.nearest_within(screen, coord, radius)
            if i is None:
                continue
            d = (screen[i][0] - coord[0]) ** 2 + (screen[i][1] - coord[1]) ** 2
            if best is None or d < best_d:
                best, best_d = (k, crv.indices().index(controls[i])), d
        return best

    def hover_at(self, coord):
        """What a click at coord would take: a control vertex within the snap radius (so the
        first one is easy to hit to close a loop), else the picked vertex."""
        i = self.control_at(coord)
        return self.drawing.curve.controls[i] if i is not None else self.pick(coord)

    # -- what is drawn ------------------------------------------------------------------------

    def refresh(self):
        """Recompute the drawn polylines (object space -> world) and the header."""
        s = self.drawing
        M = np.array(self.matrix(), dtype=np.float64)

        def world(p):
            return np.asarray(p, dtype=np.float64) @ M[:3, :3].T + M[:3, 3]

        solid, dashed, finished = [], [], []
        for crv in s.finished:
            finished += [world(s.pieces[p].points) for p in crv.pairs() if p in s.pieces]
        for a, b in s.curve.pairs():
            if (a, b) in s.pieces:
                solid.append(world(s.pieces[(a, b)].points))
            else:
                dashed.append(world(live_drawing.dashes(self.V[a], self.V[b], 12)))
        live = []
        last = s.last_control()
        if self.hover is not None and last is not None and not s.curve.closed \
                and self.pressed is None:
            piece = s.live_piece(self.hover)
            if piece is not None:
                live.append(world(piece.points))
            elif self.hover != last:
                dashed.append(world(live_drawing.dashes(self.V[last], self.V[self.hover], 12)))
        points = [world(self.V[s.curve.controls])] if s.curve.controls else []
        if self.hover is not None:
            points.append(world(self.V[[self.hover]]))
        self.length = float(sum(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()
                                for p in solid + live))
        self.draw_data = {
            "finished": _segments(finished), "solid": _segments(solid), "live": _segments(live),
            "dashed": (np.ascontiguousarray(np.concatenate(dashed), dtype=np.float32)
                       if dashed else None),
            "points": (np.ascontiguousarray(np.concatenate(points), dtype=np.float32)
                       if points else None),
            "first": (np.ascontiguousarray(world(self.V[s.curve.controls[:1]]), np.float32)
                      if s.curve.controls else None),
        }
        self.batches = None
        self.header()
        self.area.tag_redraw()

    def header(self, text=None):
        if text is None:
            c = self.drawing.curve
            unit = bpy.context.scene.unit_settings
            length = bpy.utils.units.to_string(unit.system, 'LENGTH',
                                               self.length * unit.scale_length)
            text = "Live-wire: %d point%s%s, length %s" % (
                len(c.controls), "" if len(c.controls) == 1 else "s",
                ", closed" if c.closed else "", length)
            if self.drawing.finished:
                text += "  (%d more curve%s finished)" % (
                    len(self.drawing.finished), "" if len(self.drawing.finished) == 1 else "s")
            if not self.drawing.worker.idle:
                text += "  (tracing...)"
        self.area.header_text_set(text)

    def draw(self):
        data = self.draw_data
        if not data:
            return
        if self.batches is None:
            line, point = _line_shader(), _point_shader()
            self.batches = []
            for key, primitive, color, shader in (
                    ("finished", 'LINES', COLOR_FINISHED, line),
                    ("solid", 'LINES', COLOR_CURVE, line),
                    ("dashed", 'LINES', COLOR_LIVE, line),
                    ("live", 'LINES', COLOR_LIVE, line),
                    ("points", 'POINTS', COLOR_POINT, point),
                    ("first", 'POINTS', COLOR_FIRST, point)):
                if data.get(key) is not None:
                    self.batches.append((batch_for_shader(shader, primitive, {"pos": data[key]}),
                                         shader, color, primitive))
        rv3d = self.region.data
        viewport = gpu.state.viewport_get()
        scale = bpy.context.preferences.view.ui_scale
        with gpu.matrix.push_pop_projection():
            gpu.matrix.load_projection_matrix(
                _depth_biased(gpu.matrix.get_projection_matrix(), rv3d.view_distance))
            gpu.state.blend_set('ALPHA')
            gpu.state.depth_mask_set(False)
            gpu.state.point_size_set(POINT_SIZE * scale)
            # Hidden parts first, faint; then what the surface does not hide.
            for depth, alpha in (('GREATER', HIDDEN_ALPHA), ('LESS_EQUAL', 1.0)):
                gpu.state.depth_test_set(depth)
                for batch, shader, color, primitive in self.batches:
                    shader.bind()
                    if primitive == 'LINES':
                        shader.uniform_float("viewportSize", (viewport[2], viewport[3]))
                        shader.uniform_float("lineWidth", LINE_WIDTH * scale)
                    shader.uniform_float("color", color[:3] + (color[3] * alpha,))
                    batch.draw(shader)
            gpu.state.depth_test_set('NONE')
            gpu.state.blend_set('NONE')
            gpu.state.point_size_set(1.0)


def _draw(tool):
    """POST_VIEW callback: never raises into Blender's draw loop."""
    if tool.ended or bpy.context.area != tool.area:
        return
    try:
        tool.draw()
    except Exception as exc:
        if tool.draw_error is None:
            tool.draw_error = str(exc)
            traceback.print_exc()


def end_all(*_args):
    """Take every running tool's handler, timer, cursor and texts away (file load, unregister)."""
    for tool in list(_active):
        tool.end()


class Prepared:
    """What the tool needs of a mesh, made off the main thread: the arrays as checked (and
    repaired) for the core, their LiveWire and RayCaster, and notes on the repairs."""

    def __init__(self, V, F, lw, caster, notes):
        self.V, self.F, self.lw, self.caster, self.notes = V, F, lw, caster, notes


def prepare(V, F, name, progress=None):
    """The worker's part of a tool start (no bpy; the native builds release the GIL), in stages
    named for the progress text. ``progress`` as jobs.BackgroundJob gives it; a cancel stops at
    the next stage (core.Cancelled)."""
    from . import core
    stages = jobs.Stages(progress, core.Cancelled)
    stages.step("checking the mesh", 0.05)
    V, F, notes = validate.mesh_arrays(V, F, name)
    stages.step("building the live-wire graph", 0.9)
    lw = pipeline.live_wire(V, F)
    stages.step("building the ray-cast tree", 1.0)
    return Prepared(V, F, lw, core.RayCaster(V, F), notes)


class LIVEWIRE_REMESH_OT_draw_curve(bpy.types.Operator):
    """Draw a live-wire curve on the active mesh: click control vertices, the curve follows
    the cursor along ridges and valleys"""
    bl_idname = "livewire_remesh.draw_curve"
    bl_label = "Draw Live-wire Curve"
    bl_options = {'UNDO'}

    curve: IntProperty(name="Curve", default=-1, min=-1,
                       description="Stored curve to reopen for editing; -1: draw a new one")

    @classmethod
    def poll(cls, context):
        reason = pipeline.core_error()
        if reason is None and (context.area is None or context.area.type != 'VIEW_3D'):
            reason = "Needs a 3D viewport"
        if reason:
            cls.poll_message_set(reason)
            return False
        return True

    def invoke(self, context, event):
        start = time.perf_counter()
        if _active:
            self.report({'ERROR'}, "The live-wire tool is already running")
            return {'CANCELLED'}
        region = _window_region(context.area, event)
        if region is None:
            self.report({'ERROR'}, "The 3D viewport has no main region")
            return {'CANCELLED'}
        try:
            obj = validate.mesh_object(context.active_object)
            # Only reading the mesh is done on the main thread (bpy is main-thread only), one
            # read per tick: the positions here, the faces on the next timer ticks (_read). In
            # Edit Mode all of it from the edit mesh, slice by slice on those ticks (syncing it
            # into the mesh first would be one long call). Making the triangles, checking them
            # and every build run in the worker.
            if obj.mode == 'EDIT':
                V, reads = None, convert.edit_mesh_reads(obj.data)
            else:
                V, reads = convert.mesh_vertices(obj), convert.face_reads(obj.data)
            edit = None
            if self.curve >= 0:
                curves = obj.livewire_remesh.curves
                if self.curve >= len(curves):
                    raise ValidationError("'%s' has no curve %d (it has %d)"
                                          % (obj.name, self.curve, len(curves)))
                if V is not None:
                    validate.curve(curves[self.curve], V, obj.name)
                edit = (curves[self.curve].indices(), curves[self.curve].closed)
        except ValueError as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        tool = self._tool = _Tool(context, obj, V, reads, convert.face_count(obj), region,
                                  self.curve)
        tool.edit = edit
        tool.start(context)
        tool.header("Live-wire: preparing %s (%d faces)..." % (obj.name, tool.faces))
        context.workspace.status_text_set("Live-wire: preparing %d faces...  Esc: cancel"
                                          % tool.faces)
        if event.type == 'LEFTMOUSE' and event.value == 'PRESS':
            # The click that started the tool (its keymap) is its first point.
            tool.pending_click = _Click(event)
        context.window_manager.modal_handler_add(self)
        tool.record("invoke", time.perf_counter() - start)
        return {'RUNNING_MODAL'}

    def _ready(self, prepared):
        tool = self._tool
        tool.V, tool.F, tool.caster = prepared.V, prepared.F, prepared.caster
        for note in prepared.notes:
            self.report({'WARNING'}, note)
        tool.drawing = live_drawing.Drawing(prepared.lw, tool.V)
        if tool.edit is not None:
            tool.drawing.open(*tool.edit)
        tool.workspace.status_text_set(STATUS_KEYS)
        tool.refresh()

    # -- events -------------------------------------------------------------------------------

    def modal(self, context, event):
        tool = self._tool
        start = time.perf_counter()
        result = {'CANCELLED'}
        try:
            result = self._modal(context, event)
        except Exception as exc:  # never leave the tool half-running
            traceback.print_exc()
            self.report({'ERROR'}, "Live-wire tool stopped: %s" % exc)
            result = {'CANCELLED'}
        finally:
            tool.record(event.type, time.perf_counter() - start)
            if result & {'FINISHED', 'CANCELLED'}:
                tool.end()
        return result

    def cancel(self, context):
        # Blender calls this when it frees the handler (file load, window closed).
        self._tool.end()

    def _modal(self, context, event):
        tool = self._tool
        if tool.ended:
            return {'CANCELLED'}
        if event.type == 'TIMER':
            return self._timer()
        if _is_navigation(event):
            return {'PASS_THROUGH'}
        if event.type in CANCEL and event.value == 'PRESS':
            self.report({'INFO'}, "Live-wire drawing cancelled: the curves are as before")
            return {'CANCELLED'}
        if tool.drawing is None:
            if event.type == 'LEFTMOUSE' and event.value == 'PRESS':
                tool.pending_click = _Click(event)
            return {'RUNNING_MODAL'}
        s = tool.drawing
        if event.type == 'MOUSEMOVE':
            coord = tool.region_coord(event)
            if coord is None:
                return {'PASS_THROUGH'}
            if tool.reopen is not None:
                self._reopen(coord)
            hover = tool.hover_at(coord) if tool.pressed is None else tool.pick(coord)
            if hover != tool.hover:
                tool.hover = hover
                if tool.pressed is not None and hover is not None:
                    tool.dragged = s.move(tool.pressed, hover) or tool.dragged
                tool.refresh()
            return {'PASS_THROUGH'}
        if event.type == 'INBETWEEN_MOUSEMOVE':
            return {'PASS_THROUGH'}
        if event.type == 'LEFTMOUSE':
            if event.value == 'PRESS':
                self._press(event)
            elif event.value == 'RELEASE':
                self._release()
            return {'RUNNING_MODAL'}
        if event.value != 'PRESS':
            return {'RUNNING_MODAL'}
        if event.type == 'BACK_SPACE':
            s.backspace()
            tool.refresh()
        elif event.type == 'C':
            s.toggle_closed()
            tool.refresh()
        elif event.type in CONFIRM:
            tool.confirming = True
            return self._confirm()
        return {'RUNNING_MODAL'}

    def _read(self):
        """One read of the mesh per timer tick (Edit Mode: slices while the tick is within its
        budget); after the last, the worker makes the triangles and prepares them."""
        tool = self._tool
        start = time.perf_counter()
        tick = []
        tool.read_ticks.append(tick)
        try:
            while True:
                t, cpu = time.perf_counter(), time.thread_time()
                step = next(tool.reads)
                text, count = step if isinstance(step, tuple) else (step, None)
                tick.append((text, count, time.perf_counter() - t, time.thread_time() - cpu))
                if time.perf_counter() - start >= tool.budget:
                    break
            tool.record("TIMER " + text, time.perf_counter() - start)
        except StopIteration as done:
            tool.record("TIMER last read", time.perf_counter() - start)
            tool.reads = None
            parts, name = done.value, tool.obj_name
            if tool.V is None:
                tool.V = parts.pop("V")
                if tool.edit is not None:
                    try:
                        validate.curve(bpy.data.objects[name].livewire_remesh.curves[
                            tool.edit_index], tool.V, name)
                    except ValueError as exc:
                        self.report({'ERROR'}, str(exc))
                        return {'CANCELLED'}
            V = tool.V

            def build(progress):
                return _prepare_or_reuse(V, convert.triangles_from_reads(parts), name, progress)

            tool.build = jobs.BackgroundJob(build, name="livewire_remesh build").start()
            text = "preparing %s" % name
        tool.header("Live-wire: %s (%d faces)..." % (text, tool.faces))
        return {'PASS_THROUGH'}

    def _timer(self):
        tool = self._tool
        if tool.reads is not None:
            return self._read()
        if tool.drawing is None:
            start = time.perf_counter()
            text = tool.build.text
            _, done = tool.build.poll()
            if not done:
                if tool.build.text != text:
                    tool.header("Live-wire: %s (%d faces)..." % (tool.build.text, tool.faces))
                tool.record("TIMER building", time.perf_counter() - start)
                return {'PASS_THROUGH'}
            if tool.build.error is not None:
                self.report({'ERROR'}, "Live-wire tool: %s" % tool.build.error)
                return {'CANCELLED'}
            _built["last"] = tool.build.result
            tool.build = None
            start = time.perf_counter()
            self._ready(_built["last"][1])
            tool.record("TIMER ready", time.perf_counter() - start)
            if tool.pending_click is not None:
                self._press(tool.pending_click)
                tool.pressed = None
                if tool.reopen is not None:    # released before the tool was ready: a click
                    self._release()
            return {'PASS_THROUGH'}
        s = tool.drawing
        start = time.perf_counter()
        if s.poll():
            tool.refresh()
            tool.record("TIMER refresh", time.perf_counter() - start)
        for message in s.errors:
            self.report({'WARNING'}, "Live-wire: %s" % message)
        s.errors.clear()
        if tool.confirming:
            return self._confirm()
        return {'PASS_THROUGH'}

    def _press(self, event):
        tool = self._tool
        s = tool.drawing
        tool.pending_click = None
        coord = tool.region_coord(event)
        if coord is None:
            return
        i = tool.control_at(coord)
        if event.shift:
            v = tool.pick(coord)
            if v is not None:
                s.new_curve(v)
        elif event.ctrl:
            v = tool.pick(coord)
            if v is not None and s.insert(v) is None:
                self.report({'INFO'}, "Live-wire: cannot insert there")
        elif i is not None:
            tool.pressed, tool.dragged = i, False
        elif self._reopen_at(coord):
            pass
        else:
            v = tool.pick(coord)
            if v is not None:
                try:
                    s.add(v)
                except ValueError as exc:
                    self.report({'WARNING'}, "Live-wire: %s" % exc)
        tool.hover = tool.hover_at(coord)
        tool.refresh()

    def _reopen_at(self, coord):
        """A press on a stored curve's control vertex while nothing is drawn yet: dragging from
        it reopens that curve for editing (Enter stores it in its place) and moves the vertex;
        released where it was, it is a click (a new point there)."""
        tool = self._tool
        s = tool.drawing
        if s.curve.controls or s.finished or tool.edit_index >= 0:
            return False
        hit = tool.stored_control_at(coord)
        if hit is None:
            return False
        k, i = hit
        tool.reopen = (k, i, bpy.data.objects[tool.obj_name].livewire_remesh.curves[k]
                       .indices()[i])
        return True

    def _reopen(self, coord):
        """The drag from a stored control vertex left it: that curve is reopened, the vertex
        being dragged."""
        tool = self._tool
        k, i, v = tool.reopen
        picked = tool.pick(coord)
        if picked is None or picked == v:
            return
        tool.reopen = None
        obj = bpy.data.objects[tool.obj_name]
        crv = obj.livewire_remesh.curves[k]
        try:
            validate.curve(crv, tool.V, obj.name)
        except ValueError as exc:
            self.report({'WARNING'}, "Live-wire: %s" % exc)
            return
        tool.edit_index = k
        tool.drawing.open(crv.indices(), crv.closed)
        tool.pressed, tool.dragged = i, False

    def _release(self):
        tool = self._tool
        if tool.reopen is not None:
            # No drag: a click on that vertex, a new point as anywhere else.
            v = tool.reopen[2]
            tool.reopen = None
            try:
                tool.drawing.add(v)
            except ValueError as exc:
                self.report({'WARNING'}, "Live-wire: %s" % exc)
            tool.refresh()
            return
        if tool.pressed is None:
            return
        i, dragged = tool.pressed, tool.dragged
        tool.pressed, tool.dragged = None, False
        if not dragged and i == 0:
            tool.drawing.add(tool.drawing.curve.controls[0])   # closes the loop
        tool.refresh()

    def _confirm(self):
        """Store when every piece is traced; until then the timer calls again (never blocks)."""
        tool = self._tool
        s = tool.drawing
        curves = s.all_curves()
        if not curves:
            self.report({'WARNING'}, "Live-wire: no curve to store (click at least two vertices)")
            tool.confirming = False
            return {'RUNNING_MODAL'}
        paths = [s.curve_points(c) for c in curves]
        if any(p is None for p in paths):
            tool.header("Live-wire: tracing the last pieces...")
            return {'RUNNING_MODAL'}
        obj = bpy.data.objects.get(tool.obj_name)
        if obj is None:
            self.report({'ERROR'}, "Live-wire: the object '%s' is gone" % tool.obj_name)
            return {'CANCELLED'}
        store_curves(obj, tool.V, curves, paths, tool.edit_index)
        self.report({'INFO'}, "Live-wire: stored %d curve%s on %s" % (
            len(curves), "" if len(curves) == 1 else "s", obj.name))
        return {'FINISHED'}


def store_curves(obj, V, curves, paths, edit_index=-1):
    """Write drawn curves into ``obj.livewire_remesh.curves`` (the first replaces curve
    ``edit_index`` when >= 0), with their traced paths, and show them."""
    settings = obj.livewire_remesh
    stored = settings.curves
    index = edit_index
    for k, (crv, pts) in enumerate(zip(curves, paths)):
        if k == 0 and 0 <= edit_index < len(stored):
            target = stored[edit_index]
            target.control_vertices.clear()
        else:
            target = stored.add()
            target.name = "Curve %d" % len(stored)
            index = len(stored) - 1
        target.closed = crv.closed
        for v in crv.controls:
            cv = target.control_vertices.add()
            cv.index = v
            cv.co = V[v]
        target.path.clear()
        for p in pts:
            target.path.add().co = p
    settings.active_curve_index = index
    operators._redraw_views(bpy.context)  # the curves overlay draws the stored paths


def _prepare_or_reuse(V, F, name, progress):
    """(key, Prepared) for the worker: the kept one when the mesh is the one prepared last."""
    key = (name, pipeline.digest(V, F))
    last = _built["last"]
    if last is not None and last[0] == key:
        return last
    return key, prepare(V, F, name, progress)


class _Click:
    """What a left press needs, kept past the event (Blender frees events after the call)."""

    def __init__(self, event):
        self.mouse_x, self.mouse_y = event.mouse_x, event.mouse_y
        self.shift, self.ctrl = event.shift, event.ctrl


def _window_region(area, event):
    """The area's main region under the cursor (quad view has several), else the largest."""
    regions = [r for r in area.regions if r.type == 'WINDOW']
    for r in regions:
        if r.x <= event.mouse_x < r.x + r.width and r.y <= event.mouse_y < r.y + r.height:
            return r
    return max(regions, key=lambda r: r.width * r.height) if regions else None


class LIVEWIRE_REMESH_TL_draw(bpy.types.WorkSpaceTool):
    bl_space_type = 'VIEW_3D'
    bl_context_mode = 'EDIT_MESH'
    bl_idname = "livewire_remesh.draw_tool"
    bl_label = "Live-wire"
    bl_description = ("Draw live-wire curves: click control vertices, the curve follows the "
                      "cursor along ridges and valleys")
    bl_icon = "ops.mesh.knife_tool"
    bl_keymap = (
        ("livewire_remesh.draw_curve", {"type": 'LEFTMOUSE', "value": 'PRESS'}, None),
    )

    def draw_settings(context, layout, tool):
        obj = context.active_object
        if obj is not None and obj.type == 'MESH' and len(obj.livewire_remesh.curves):
            op = layout.operator("livewire_remesh.draw_curve", text="Edit Active Curve")
            op.curve = obj.livewire_remesh.active_curve_index


classes = (LIVEWIRE_REMESH_OT_draw_curve,)


def register():
    for cls in classes:
        bpy.utils.register_class(cls)
    bpy.utils.register_tool(LIVEWIRE_REMESH_TL_draw, after={"builtin.knife"}, separator=True)
    bpy.app.handlers.load_pre.append(end_all)


def unregister():
    end_all()
    if end_all in bpy.app.handlers.load_pre:
        bpy.app.handlers.load_pre.remove(end_all)
    bpy.utils.unregister_tool(LIVEWIRE_REMESH_TL_draw)
    _built["last"] = None
    for cls in reversed(classes):
        bpy.utils.unregister_class(cls)
