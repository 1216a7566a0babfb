"""Helpers for the add-on tests (imported by name: ``from addon_helpers import ...``)."""

import os
import sys

import bmesh
import bpy

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ADDON_DIR = os.path.join(REPO, "addon")
if ADDON_DIR not in sys.path:
    sys.path.insert(0, ADDON_DIR)


def link_active(obj):
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj


def make_mesh_object(name="Test", kind="sphere", subdivisions=2):
    """A mesh object built here: 'sphere' (closed ico sphere), 'grid' (open quad grid) or
    'empty' (no geometry)."""
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    if kind == "sphere":
        bmesh.ops.create_icosphere(bm, subdivisions=subdivisions, radius=1.0)
    elif kind == "grid":
        bmesh.ops.create_grid(bm, x_segments=4, y_segments=4, size=1.0)
    elif kind != "empty":
        raise ValueError(kind)
    bm.to_mesh(mesh)
    bm.free()
    return link_active(bpy.data.objects.new(name, mesh))


def select_in_order(obj, indices):
    """In Edit Mode: select the vertices and put them into bm.select_history in that order."""
    if obj.mode != 'EDIT':
        bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_mode(type='VERT')
    bpy.ops.mesh.select_all(action='DESELECT')
    bm = bmesh.from_edit_mesh(obj.data)
    bm.verts.ensure_lookup_table()
    bm.select_history.clear()
    for i in indices:
        bm.verts[i].select = True
        bm.select_history.add(bm.verts[i])
    bmesh.update_edit_mesh(obj.data)


def mesh_snapshot(obj):
    """Vertex positions and face indices of an object's mesh, for 'untouched' checks."""
    import numpy as np
    me = obj.data
    co = np.empty(len(me.vertices) * 3)
    me.vertices.foreach_get("co", co)
    loops = np.empty(len(me.loops), dtype=np.int32)
    me.loops.foreach_get("vertex_index", loops)
    return co, loops


def ball_with_curve(name="Ball"):
    """An ico sphere with one closed curve through six vertices around its equator, in angular
    order; back in Object Mode."""
    from livewire_remesh import convert
    import numpy as np
    obj = make_mesh_object(name, subdivisions=3)
    V, _, _ = convert.mesh_to_arrays(obj)
    ring = np.where(np.abs(V[:, 2]) < 0.2)[0]
    ring = ring[np.argsort(np.arctan2(V[ring, 1], V[ring, 0]))]
    select_in_order(obj, [int(i) for i in ring[::max(1, len(ring) // 6)]])
    assert bpy.ops.livewire_remesh.add_curve(closed=True) == {'FINISHED'}
    bpy.ops.object.mode_set(mode='OBJECT')
    return obj
