"""An Edit Mode mesh read the live-wire tool's way (convert.edit_mesh_reads: straight from the
edit mesh, in slices) gives the arrays Object Mode reads of the same mesh: the positions, the
vertex indices the mesh has once the edit mesh is written back, tris and quads split as Object
Mode's reads split them, n-gons as Blender splits them."""

import bmesh
import bpy
import numpy as np
import pytest

import tool_reads
from addon_helpers import link_active
from livewire_remesh import convert


def mixed_mesh(name="Mixed"):
    """Quads (one of them not flat), triangles, a convex 12-gon with corners on straight lines
    and a concave 8-gon (an L), from a 6 x 6 grid."""
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    bmesh.ops.create_grid(bm, x_segments=6, y_segments=6, size=1.0)
    bm.faces.ensure_lookup_table()
    centre = lambda f: f.calc_center_median()   # noqa: E731

    def faces_in(x0, x1, y0, y1):
        return [f for f in bm.faces if x0 < centre(f).x < x1 and y0 < centre(f).y < y1]

    bmesh.ops.dissolve_faces(bm, faces=faces_in(-1, -0.1, -1, -0.1))           # 3 x 3: a 12-gon
    bmesh.ops.dissolve_faces(bm, faces=faces_in(0.1, 1, 0.1, 1)[:3])            # an L: 8 corners
    bmesh.ops.triangulate(bm, faces=faces_in(0.1, 1, -1, -0.4))
    # A non-planar quad.
    next(v for v in bm.verts if v.co.x > 0.9 and v.co.y < -0.9).co.z = 0.2
    bm.to_mesh(mesh)
    bm.free()
    obj = link_active(bpy.data.objects.new(name, mesh))
    totals = [len(p.vertices) for p in mesh.polygons]
    assert {3, 4, 8, 12} <= set(totals), sorted(set(totals))
    return obj


def edit(obj):
    """Edits that leave the edit mesh's order unlike a fresh one's: vertices deleted (gaps),
    a face extruded (new vertices at the end), one n-gon made of a new face."""
    bm = bmesh.from_edit_mesh(obj.data)
    among_quads = [v for v in bm.verts if all(len(f.verts) == 4 for f in v.link_faces)]
    bmesh.ops.delete(bm, geom=among_quads[1:3], context='VERTS')
    quad = next(f for f in bm.faces if len(f.verts) == 4)
    out = bmesh.ops.extrude_discrete_faces(bm, faces=[quad])
    for v in out["faces"][0].verts:
        v.co.z += 0.3
    ring = [bm.verts.new((2.0 + np.cos(t), np.sin(t), 0.0)) for t in np.linspace(0, 6, 7)]
    bm.faces.new(ring)
    bmesh.update_edit_mesh(obj.data)


@pytest.mark.parametrize("size", [None, 5])
def test_edit_mode_reads_are_object_mode_reads(size):
    obj = mixed_mesh()
    bpy.ops.object.mode_set(mode='EDIT')
    edit(obj)
    V, F, slices = tool_reads.edit_mode(obj, size)
    # The sync read of the same edit mesh, then the Object Mode reads after leaving Edit Mode.
    V1, F1 = convert.mesh_triangles(obj)
    bpy.ops.object.mode_set(mode='OBJECT')
    V2, F2 = tool_reads.object_mode(obj)
    assert V.dtype == np.float64 and F.dtype == np.int32
    for W, G in ((V1, F1), (V2, F2)):
        assert np.array_equal(V, W)
        assert np.array_equal(F, G)
    mesh = obj.data
    mesh.calc_loop_triangles()
    assert len(F) == len(mesh.loop_triangles)
    totals = np.array([len(p.vertices) for p in mesh.polygons])
    assert (totals > 4).sum() == 3
    kinds = [what for what, _ in slices]
    assert set(kinds) == {"reading the vertices", "reading the faces", "splitting the n-gons"}
    assert sum(n for what, n in slices if what == "reading the vertices") == len(V)
    assert sum(n for what, n in slices if what == "reading the faces") == len(totals)
    assert sum(n for what, n in slices if what == "splitting the n-gons") == \
        totals[totals > 4].sum()
    if size is not None:
        # Each slice reads at most ``size`` elements (an n-gon larger than that alone).
        assert all(n <= size or (what == "splitting the n-gons" and n in totals)
                   for what, n in slices), slices
        assert len(slices) > len(V) // size


def test_the_edit_mesh_is_read_as_it_is_now():
    """No stale arrays: an edit made after the mesh was last written is in what is read."""
    obj = mixed_mesh()
    bpy.ops.object.mode_set(mode='EDIT')
    bm = bmesh.from_edit_mesh(obj.data)
    bm.verts.ensure_lookup_table()
    bm.verts[0].co.x = 7.0
    bmesh.update_edit_mesh(obj.data)
    V, F, _ = tool_reads.edit_mode(obj)
    assert V[0, 0] == 7.0 and obj.data.vertices[0].co.x != 7.0
    assert np.array_equal(F, convert.mesh_triangles(obj)[1])


def test_an_edit_between_slices_is_an_error():
    obj = mixed_mesh()
    bpy.ops.object.mode_set(mode='EDIT')
    reads = convert.edit_mesh_reads(obj.data, 4)
    next(reads)
    bm = bmesh.from_edit_mesh(obj.data)
    bm.verts.new((5.0, 5.0, 5.0))
    with pytest.raises(ValueError, match="changed while"):
        for _ in reads:
            pass
