"""The curves overlay: every visible mesh object's live-wire curves drawn over the surface in the
3D view with the ``gpu`` module (traced paths as lines a few pixels wide, control vertices as
dots, the active curve highlighted). Parts behind the surface are drawn faintly.

Display only: nothing here changes Blender data. Built-in shader names differ between versions
(3.4 has '3D_POLYLINE_UNIFORM_COLOR', 4.x and later 'POLYLINE_UNIFORM_COLOR'), so they are looked
up by trying, not by version number.
"""

import bpy
import gpu
import numpy as np
from gpu_extras.batch import batch_for_shader

from . import constants as C

_handle = None
_shaders = {}


def _builtin(*names):
    """The first of these built-in shaders this Blender has (cached)."""
    key = names[0]
    if key not in _shaders:
        for name in names:
            try:
                _shaders[key] = gpu.shader.from_builtin(name)
                break
            except ValueError:
                continue
        else:
            raise ValueError("none of the built-in shaders %s exists" % (names,))
    return _shaders[key]


def _coords(collection):
    """(N, 3) float32 of the ``co`` of a collection of points."""
    out = np.empty(len(collection) * 3, dtype=np.float32)
    collection.foreach_get("co", out)
    return out.reshape(-1, 3)


def curve_geometry(obj):
    """[(line points (K, 3) or None, control points (M, 3), is active)] of ``obj``'s curves in
    object coordinates; a closed path ends where it starts."""
    settings = obj.livewire_remesh
    out = []
    for k, crv in enumerate(settings.curves):
        line = _coords(crv.path) if len(crv.path) >= 2 else None
        if line is not None and crv.closed and not np.array_equal(line[0], line[-1]):
            line = np.vstack([line, line[:1]])
        out.append((line, _coords(crv.control_vertices), k == settings.active_curve_index))
    return out


def _depth_bias(context):
    """How far (in clip-space z) lines are pulled towards the viewer so that the surface they
    lie on does not hide them in turns (z-fighting): about 0.2 % of the distance to the eye,
    as Blender offsets its own edit-mode wires."""
    rv3d, v3d = context.region_data, context.space_data
    if rv3d.is_perspective:
        return 0.004 * v3d.clip_start
    return 0.004 * rv3d.view_distance / max(v3d.clip_end, 1e-6)


def _draw():
    context = bpy.context
    scene = context.scene
    settings = getattr(scene, "livewire_remesh", None)
    if settings is None or not settings.show_curves:
        return
    space = context.space_data
    if space is None or not getattr(space.overlay, "show_overlays", True):
        return
    objects = [o for o in context.visible_objects
               if o.type == 'MESH' and len(o.livewire_remesh.curves)]
    if not objects:
        return
    line_shader = _builtin('POLYLINE_UNIFORM_COLOR', '3D_POLYLINE_UNIFORM_COLOR')
    point_shader = _builtin('POINT_UNIFORM_COLOR', 'UNIFORM_COLOR', '3D_UNIFORM_COLOR')
    scale = context.preferences.view.ui_scale
    region = context.region
    active = context.active_object

    projection = gpu.matrix.get_projection_matrix()
    biased = projection.copy()
    biased[2][3] -= _depth_bias(context)
    gpu.state.blend_set('ALPHA')
    gpu.state.depth_mask_set(False)
    gpu.state.point_size_set(C.CURVE_POINT_SIZE * scale)
    with gpu.matrix.push_pop_projection():
        gpu.matrix.load_projection_matrix(biased)
        for obj in objects:
            with gpu.matrix.push_pop():
                gpu.matrix.multiply_matrix(obj.matrix_world)
                for line, controls, is_active in curve_geometry(obj):
                    color = C.ACTIVE_CURVE_COLOR if is_active and obj == active else C.CURVE_COLOR
                    # Behind the surface faintly (GREATER), then in front fully (LESS_EQUAL).
                    for depth, alpha in (('GREATER', C.HIDDEN_CURVE_ALPHA), ('LESS_EQUAL', 1.0)):
                        gpu.state.depth_test_set(depth)
                        rgba = color[:3] + (color[3] * alpha,)
                        if line is not None:
                            line_shader.bind()
                            line_shader.uniform_float("viewportSize", (region.width,
                                                                       region.height))
                            line_shader.uniform_float("lineWidth", C.CURVE_LINE_WIDTH * scale)
                            line_shader.uniform_float("color", rgba)
                            batch_for_shader(line_shader, 'LINE_STRIP',
                                             {"pos": line}).draw(line_shader)
                        if len(controls):
                            point_shader.bind()
                            point_shader.uniform_float("color", rgba)
                            batch_for_shader(point_shader, 'POINTS',
                                             {"pos": controls}).draw(point_shader)
    gpu.state.depth_test_set('NONE')
    gpu.state.depth_mask_set(True)
    gpu.state.blend_set('NONE')
    gpu.state.point_size_set(1.0)


def register():
    global _handle
    if _handle is None:
        _handle = bpy.types.SpaceView3D.draw_handler_add(_draw, (), 'WINDOW', 'POST_VIEW')


def unregister():
    global _handle
    if _handle is not None:
        bpy.types.SpaceView3D.draw_handler_remove(_handle, 'WINDOW')
        _handle = None
    _shaders.clear()
