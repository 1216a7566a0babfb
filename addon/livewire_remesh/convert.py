"""Blender mesh <-> numpy arrays, and writing per-face results (segments, flags, materials).

Only data conversion: no geometry is computed here.
"""

import bpy
import numpy as np

from . import constants as C


def has_face_maps():
    """Face maps exist (Blender 3.x); 4.x replaced them by attributes. Feature test, not version."""
    return 'face_maps' in bpy.types.Object.bl_rna.properties


def selection_history(bm):
    """The elements of ``bm.select_history`` in click order. 4.x's history is not iterable
    (``BMEditSelIter``), but it has a length and an index on every Blender."""
    history = bm.select_history
    return [history[i] for i in range(len(history))]


def mesh_to_arrays(obj_or_mesh):
    """(V float64 n x 3, F int32 m x 3, tri_to_poly int32 m) of the object's own mesh data.

    Works in Edit Mode (syncs the edit mesh first). Polygons are split by Blender's loop
    triangulation; ``tri_to_poly[t]`` is the polygon triangle ``t`` came from.
    """
    if isinstance(obj_or_mesh, bpy.types.Object):
        if obj_or_mesh.mode == 'EDIT':
            obj_or_mesh.update_from_editmode()
        mesh = obj_or_mesh.data
    else:
        mesh = obj_or_mesh
    n = len(mesh.vertices)
    V = np.empty(n * 3, dtype=np.float64)
    mesh.vertices.foreach_get("co", V)
    mesh.calc_loop_triangles()
    m = len(mesh.loop_triangles)
    F = np.empty(m * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", F)
    tri_to_poly = np.empty(m, dtype=np.int32)
    mesh.loop_triangles.foreach_get("polygon_index", tri_to_poly)
    return V.reshape(n, 3), F.reshape(m, 3), tri_to_poly


def fill_mesh(mesh, V, F):
    """Replace ``mesh``'s geometry by the triangles (V, F)."""
    V = np.ascontiguousarray(V, dtype=np.float64).reshape(-1, 3)
    F = np.ascontiguousarray(F, dtype=np.int32).reshape(-1, 3)
    mesh.clear_geometry()
    mesh.vertices.add(len(V))
    mesh.vertices.foreach_set("co", V.astype(np.float32).ravel())
    mesh.loops.add(F.size)
    mesh.loops.foreach_set("vertex_index", F.ravel())
    mesh.polygons.add(len(F))
    mesh.polygons.foreach_set("loop_start", np.arange(0, F.size, 3, dtype=np.int32))
    mesh.polygons.foreach_set("loop_total", np.full(len(F), 3, dtype=np.int32))
    mesh.update(calc_edges=True)
    mesh.validate()
    return mesh


def new_object_from_arrays(name, V, F, like=None):
    """A new mesh object (V, F) named ``name``, linked next to ``like`` with its transform and
    material slots."""
    mesh = fill_mesh(bpy.data.meshes.new(name), V, F)
    obj = bpy.data.objects.new(name, mesh)
    if like is not None:
        collections = like.users_collection or (bpy.context.scene.collection,)
        collections[0].objects.link(obj)
        obj.matrix_world = like.matrix_world.copy()
        for mat in like.data.materials:
            mesh.materials.append(mat)
    else:
        bpy.context.scene.collection.objects.link(obj)
    return obj


def write_int_face_attribute(mesh, name, values):
    values = np.ascontiguousarray(values, dtype=np.int32).ravel()
    if len(values) != len(mesh.polygons):
        raise ValueError("%s: %d values for %d faces" % (name, len(values), len(mesh.polygons)))
    attr = mesh.attributes.get(name)
    if attr is not None and (attr.domain != 'FACE' or attr.data_type != 'INT'):
        mesh.attributes.remove(attr)
        attr = None
    if attr is None:
        attr = mesh.attributes.new(name, 'INT', 'FACE')
    attr.data.foreach_set("value", values)
    return attr


def read_int_face_attribute(mesh, name):
    """int32 per polygon, or None when the mesh has no such INT face attribute."""
    attr = mesh.attributes.get(name)
    if attr is None or attr.domain != 'FACE' or attr.data_type != 'INT':
        return None
    out = np.empty(len(mesh.polygons), dtype=np.int32)
    attr.data.foreach_get("value", out)
    return out


def write_segments(obj, labels):
    """Write per-face segment labels: INT face attribute ``segment`` always, and, one per
    distinct label in increasing label order, face maps "Segment 1..N" where face maps exist
    (3.x), else Sculpt Face Sets 1..N (4.x and later), which the viewport shows and selects.
    Returns the number of segments."""
    mesh = obj.data
    labels = np.ascontiguousarray(labels, dtype=np.int32).ravel()
    write_int_face_attribute(mesh, C.SEGMENT_ATTRIBUTE, labels)
    distinct = np.unique(labels)
    if not has_face_maps():
        write_int_face_attribute(mesh, C.FACE_SET_ATTRIBUTE,
                                 (np.searchsorted(distinct, labels) + 1).astype(np.int32))
    else:
        for fm in [fm for fm in obj.face_maps if fm.name.startswith(C.FACE_MAP_PREFIX)]:
            obj.face_maps.remove(fm)
        first = len(obj.face_maps)
        for k in range(len(distinct)):
            obj.face_maps.new(name="%s%d" % (C.FACE_MAP_PREFIX, k + 1))
        if not mesh.face_maps:
            mesh.face_maps.new()
        values = (np.searchsorted(distinct, labels) + first).astype(np.int32)
        mesh.face_maps[0].data.foreach_set("value", values)
    mesh.update()
    return len(distinct)


def read_triangle_labels(obj, tri_to_poly):
    """Segment label of each loop triangle (from the ``segment`` attribute), or None."""
    per_poly = read_int_face_attribute(obj.data, C.SEGMENT_ATTRIBUTE)
    return None if per_poly is None else np.ascontiguousarray(per_poly[tri_to_poly])


def material_indices(mesh):
    out = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("material_index", out)
    return out


def write_material_indices(mesh, values):
    mesh.polygons.foreach_set("material_index", np.ascontiguousarray(values, np.int32).ravel())
    mesh.update()


def paths_to_curve_object(name, paths, closed, like):
    """Show traced polylines as a poly-curve object ``name`` (replaced if it exists), with
    ``like``'s transform. Returns the object."""
    old = bpy.data.objects.get(name)
    if old is not None:
        data = old.data
        bpy.data.objects.remove(old)
        if data is not None and data.users == 0:
            bpy.data.curves.remove(data)
    cu = bpy.data.curves.new(name, 'CURVE')
    cu.dimensions = '3D'
    for pts, is_closed in zip(paths, closed):
        pts = np.asarray(pts, dtype=np.float64).reshape(-1, 3)
        if len(pts) < 2:
            continue
        spline = cu.splines.new('POLY')
        spline.points.add(len(pts) - 1)
        co = np.hstack([pts, np.ones((len(pts), 1))]).astype(np.float32)
        spline.points.foreach_set("co", co.ravel())
        spline.use_cyclic_u = bool(is_closed)
    obj = bpy.data.objects.new(name, cu)
    collections = like.users_collection or (bpy.context.scene.collection,)
    collections[0].objects.link(obj)
    obj.matrix_world = like.matrix_world.copy()
    return obj
