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


def mesh_triangles(obj_or_mesh):
    """(V float64 n x 3, F int32 m x 3) of the object's own mesh data.

    Works in Edit Mode (syncs the edit mesh first). Polygons are split by Blender's loop
    triangulation (left up to date on the mesh).
    """
    if isinstance(obj_or_mesh, bpy.types.Object):
        V = mesh_vertices(obj_or_mesh)
        mesh = obj_or_mesh.data
    else:
        mesh = obj_or_mesh
        V = _vertices(mesh)
    mesh.calc_loop_triangles()
    return V, _loop_triangles(mesh)


def _vertices(mesh):
    # Read in Blender's own float32 (a plain copy, far faster than a converting read), then
    # widened: the same values.
    V = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", V)
    return V.astype(np.float64).reshape(-1, 3)


def _indices(collection, name, count):
    """An index property of every item (int32). Read into unsigned 32-bit, the type Blender
    stores indices in: that is its plain-copy read (a signed buffer takes the converting read,
    ten times slower); no index comes near 2**31."""
    out = np.empty(count, dtype=np.uint32)
    collection.foreach_get(name, out)
    return out.view(np.int32)


def _loop_triangles(mesh):
    return _indices(mesh.loop_triangles, "vertices", len(mesh.loop_triangles) * 3).reshape(-1, 3)


def mesh_vertices(obj):
    """V (float64 n x 3) of the object's own mesh data, as ``mesh_triangles`` reads it (syncs
    the edit mesh first in Edit Mode)."""
    if obj.mode == 'EDIT':
        obj.update_from_editmode()
    return _vertices(obj.data)


def face_count(obj):
    """Polygons of the object's mesh as they are now (in Edit Mode its edit mesh's)."""
    if obj.mode == 'EDIT':
        import bmesh
        return len(bmesh.from_edit_mesh(obj.data).faces)
    return len(obj.data.polygons)


def face_reads(mesh):
    """The face reads of ``mesh_triangles`` one at a time, for a caller that spreads them over
    several event-loop ticks (the live-wire tool's start). A generator: each ``next()`` does one
    read of ``mesh`` and yields its name; it returns what ``triangles_from_reads`` turns into the
    same F as ``mesh_triangles`` (numpy only, so off the main thread too).

    Tris and quads come from the polygons' loops, cheaper reads than the loop triangles (Blender
    splits a quad 0-1-2, 0-2-3, the pattern of ``triangles_from_reads``); a mesh with n-gons
    reads Blender's loop triangles, as its n-gons are split by Blender's polygon fill.
    """
    totals = _indices(mesh.polygons, "loop_total", len(mesh.polygons))
    yield "reading the faces"
    if len(totals) and int(totals.max()) > 4:
        mesh.calc_loop_triangles()
        return {"F": _loop_triangles(mesh)}
    starts = _indices(mesh.polygons, "loop_start", len(mesh.polygons))
    yield "reading the faces' corners"
    # 4.x keeps the corners' vertices as an attribute: a plain copy; 3.x: the loops' index.
    corner_vert = mesh.attributes.get(".corner_vert")
    if corner_vert is not None and corner_vert.data_type == 'INT' and \
            len(corner_vert.data) == len(mesh.loops):
        loops = np.empty(len(mesh.loops), dtype=np.int32)
        corner_vert.data.foreach_get("value", loops)
    else:
        loops = _indices(mesh.loops, "vertex_index", len(mesh.loops))
    return {"loops": loops, "starts": starts, "totals": totals}


def edit_mesh_reads(mesh, size=C.EDIT_READ_SLICE):
    """The reads of ``face_reads``, and the positions, of a mesh in Edit Mode, straight from its
    edit mesh (``bmesh.from_edit_mesh``: no copy, where ``Object.update_from_editmode`` copies
    the whole edit mesh into the mesh in one call). A generator: each ``next()`` reads one slice
    (``size`` vertices, faces, or n-gon corners) and yields (what it read, how many); it returns
    the ``parts`` of ``triangles_from_reads``, with the positions V (float64 n x 3) added. Raises
    ValueError when the edit mesh changes between slices.

    V, F and their vertex indices are those ``mesh_triangles`` gives after the sync: a vertex's
    index is its place in the edit mesh, the one it takes when the edit mesh is written back;
    tris and quads are split as ``face_reads`` splits them, n-gons by Blender's tessellation of a
    mesh (the one Object Mode reads) made of their corners alone."""
    import bmesh
    bm = bmesh.from_edit_mesh(mesh)
    counts = (len(bm.verts), len(bm.faces))

    def check():
        if (len(bm.verts), len(bm.faces)) != counts:
            raise ValueError("'%s' changed while the live-wire tool read it (%d vertices, %d "
                             "faces, then %d and %d)" % ((mesh.name,) + counts
                                                         + (len(bm.verts), len(bm.faces))))
        bm.verts.index_update()     # indices are their places (a no-op while they are)

    nv, nf = counts
    V = np.empty((nv, 3), dtype=np.float64)
    for a in range(0, nv, size):
        check()
        part = bm.verts[a:a + size]
        V[a:a + len(part)] = [v.co[:] for v in part]
        yield "reading the vertices", len(part)
    totals = np.empty(nf, dtype=np.int64)
    loops = []
    for a in range(0, nf, size):
        check()
        part = bm.faces[a:a + size]
        totals[a:a + len(part)] = [len(f.verts) for f in part]
        loops.append(np.array([v.index for f in part for v in f.verts], dtype=np.int32))
        yield "reading the faces", len(part)
    # Joining the slices is left to triangles_from_reads (off the main thread) unless n-gons
    # need them here.
    parts = {"V": V, "loops": loops, "totals": totals}
    ngons = np.flatnonzero(totals > 4)
    if len(ngons):
        loops = parts["loops"] = _joined(loops)
        starts = parts["starts"] = np.cumsum(totals) - totals
        pieces, k = [], 0
        corners = np.cumsum(totals[ngons])
        while k < len(ngons):
            # As many n-gons as fit in ``size`` corners, at least one.
            done = int(corners[k - 1]) if k else 0
            end = max(k + 1, int(np.searchsorted(corners, done + size, 'right')))
            pieces.append(_ngon_triangles(V, loops, starts[ngons[k:end]], totals[ngons[k:end]]))
            yield "splitting the n-gons", int(corners[end - 1]) - done
            k = end
        parts["ngon_F"] = np.concatenate(pieces)
    return parts


def _joined(arrays):
    return np.concatenate(arrays) if len(arrays) else np.empty(0, dtype=np.int32)


def _ngon_triangles(V, loops, starts, totals):
    """Blender's loop triangles (vertex indices, int32 m x 3) of the polygons whose corners are
    ``loops[starts[i]:starts[i] + totals[i]]``, from a scratch mesh holding those polygons alone
    (one vertex per corner: a polygon's triangles depend on its corners' positions only)."""
    corners = np.concatenate([loops[s:s + n] for s, n in zip(starts.tolist(), totals.tolist())])
    mesh = bpy.data.meshes.new("livewire_remesh n-gons")
    try:
        mesh.vertices.add(len(corners))
        mesh.vertices.foreach_set("co", V[corners].astype(np.float32).ravel())
        mesh.loops.add(len(corners))
        mesh.loops.foreach_set("vertex_index", np.arange(len(corners), dtype=np.int32))
        mesh.polygons.add(len(totals))
        mesh.polygons.foreach_set("loop_start", (np.cumsum(totals) - totals).astype(np.int32))
        mesh.polygons.foreach_set("loop_total", totals.astype(np.int32))
        mesh.update()
        mesh.calc_loop_triangles()
        return corners[_loop_triangles(mesh)]
    finally:
        bpy.data.meshes.remove(mesh)


def triangles_from_reads(parts):
    """F (int32 m x 3) of what ``face_reads`` or ``edit_mesh_reads`` read: polygon p's
    triangles in polygon order, its corners k = 0..n-3 giving (l0, l(k+1), l(k+2)), as Blender's
    loop triangles of tris and quads; n-gons' rows from ``ngon_F`` when read apart."""
    if "F" in parts:
        return parts["F"]
    totals, loops = parts["totals"], parts["loops"]
    loops = _joined(loops) if isinstance(loops, list) else loops
    starts = parts["starts"] if "starts" in parts else np.cumsum(totals) - totals
    count = totals.astype(np.int64) - 2
    first = np.repeat(starts.astype(np.int64), count)
    k = np.arange(len(first)) - np.repeat(np.cumsum(count) - count, count)
    corners = np.stack([first, first + 1 + k, first + 2 + k], axis=1)
    F = np.ascontiguousarray(loops[corners], dtype=np.int32)
    if "ngon_F" in parts:
        F[np.repeat(totals > 4, count)] = parts["ngon_F"]
    return F


def mesh_to_arrays(obj_or_mesh):
    """(V, F, tri_to_poly int32 m): mesh_triangles, and the polygon ``tri_to_poly[t]`` that
    triangle ``t`` came from."""
    V, F = mesh_triangles(obj_or_mesh)
    mesh = obj_or_mesh.data if isinstance(obj_or_mesh, bpy.types.Object) else obj_or_mesh
    tri_to_poly = np.empty(len(F), dtype=np.int32)
    mesh.loop_triangles.foreach_get("polygon_index", tri_to_poly)
    return V, F, tri_to_poly


def polygon_loops(mesh):
    """{"totals": loops per polygon, "vertices": vertex per loop} (int32) of ``mesh``."""
    totals = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", totals)
    vertices = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", vertices)
    return {"totals": totals, "vertices": vertices}


def fill_mesh(mesh, V, F, totals=None):
    """Replace ``mesh``'s geometry by the triangles (V, F), or, with ``totals`` (loops per
    polygon), by the polygons whose vertices follow one another in the flat array F."""
    V = np.ascontiguousarray(V, dtype=np.float64).reshape(-1, 3)
    F = np.ascontiguousarray(F, dtype=np.int32).ravel()
    if totals is None:
        totals = np.full(len(F) // 3, 3, dtype=np.int32)
    totals = np.ascontiguousarray(totals, dtype=np.int32)
    if int(totals.sum()) != len(F):
        raise ValueError("%d polygon loops for %d vertex indices" % (int(totals.sum()), len(F)))
    mesh.clear_geometry()
    mesh.vertices.add(len(V))
    mesh.vertices.foreach_set("co", V.astype(np.float32).ravel())
    mesh.loops.add(len(F))
    mesh.loops.foreach_set("vertex_index", F)
    mesh.polygons.add(len(totals))
    mesh.polygons.foreach_set("loop_start", (np.cumsum(totals) - totals).astype(np.int32))
    mesh.polygons.foreach_set("loop_total", totals)
    mesh.update(calc_edges=True)
    mesh.validate()
    return mesh


def new_object_from_arrays(name, V, F, like=None, totals=None):
    """A new mesh object (V, F) named ``name`` (``totals``: as in fill_mesh), linked next to
    ``like`` with its transform and material slots."""
    mesh = fill_mesh(bpy.data.meshes.new(name), V, F, totals)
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


def write_segments(obj, labels, bad=None):
    """Write per-face segment labels: INT face attribute ``segment`` always, and, one per
    distinct label in increasing label order, face maps "Segment 1..N" where face maps exist
    (3.x), else Sculpt Face Sets 1..N (4.x and later); the colour attribute ``segment_color``
    (``bad`` faces red) and the object's segment list (label, colour, face count) for the panel.
    Returns the number of segments."""
    mesh = obj.data
    labels = np.ascontiguousarray(labels, dtype=np.int32).ravel()
    write_int_face_attribute(mesh, C.SEGMENT_ATTRIBUTE, labels)
    distinct, counts = np.unique(labels, return_counts=True)
    colors = segment_palette(len(distinct))
    write_segment_colors(mesh, labels, colors, bad)
    items = obj.livewire_remesh.segments
    items.clear()
    for label, color, count in zip(distinct.tolist(), colors, counts.tolist()):
        item = items.add()
        item.name = "Segment %d" % (len(items))
        item.label = label
        with _repaint_suppressed():   # the attribute has these colours already
            item.color = color
        item.faces = count
    obj.livewire_remesh.active_segment_index = 0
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


def read_corner_layers(mesh):
    """The face-corner data Segment and Remesh carry over: every UV map and every colour
    attribute but the segment colours (written anew), as (layers, values). ``layers``:
    [(kind 'UV' or 'COLOR', name, data type, columns)]; ``active``: the active and render UV
    maps' names; ``values``: float64, one row per corner of the loop triangles in
    mesh_to_arrays' order (call it first), the layers' columns side by side; ``loops``: the loop
    of each of those corners. Returns a dict of those four, or None when there is no such
    data."""
    tris = len(mesh.loop_triangles)
    if tris == 0:
        return None
    loops = np.empty(tris * 3, dtype=np.int32)
    mesh.loop_triangles.foreach_get("loops", loops)
    layers, blocks = [], []
    for uv in mesh.uv_layers:
        data = np.empty(len(mesh.loops) * 2, dtype=np.float32)
        uv.data.foreach_get("uv", data)
        layers.append(('UV', uv.name, 'FLOAT2', 2))
        blocks.append(data.reshape(-1, 2)[loops])
    corner_vertex = None
    for attr in mesh.color_attributes:
        if attr.name == C.COLOR_ATTRIBUTE or attr.domain not in {'CORNER', 'POINT'}:
            continue
        data = np.empty(len(attr.data) * 4, dtype=np.float32)
        attr.data.foreach_get("color", data)
        data = data.reshape(-1, 4)
        if attr.domain == 'POINT':
            if corner_vertex is None:
                corner_vertex = np.empty(len(mesh.loops), dtype=np.int32)
                mesh.loops.foreach_get("vertex_index", corner_vertex)
            data = data[corner_vertex]
        layers.append(('COLOR', attr.name, attr.data_type, 4))
        blocks.append(data[loops])
    if not layers:
        return None
    active = {"uv": mesh.uv_layers.active.name if mesh.uv_layers.active else None,
              "uv_render": next((u.name for u in mesh.uv_layers if u.active_render), None)}
    return {"layers": layers, "active": active, "loops": loops,
            "values": np.ascontiguousarray(np.hstack(blocks), dtype=np.float64)}


def write_corner_layers(mesh, data, values):
    """Write what read_corner_layers read (its ``data``) onto ``mesh``, one row of ``values``
    per loop (for a mesh of triangles, row 3 f + j is corner j of face f); colours go to the
    face-corner domain."""
    values = np.asarray(values, dtype=np.float64)
    if values.shape != (len(mesh.loops), sum(w for *_, w in data["layers"])):
        raise ValueError("corner data: %s values for %d corners" % (values.shape, len(mesh.loops)))
    col = 0
    for kind, name, data_type, width in data["layers"]:
        block = np.ascontiguousarray(values[:, col:col + width], dtype=np.float32)
        col += width
        if kind == 'UV':
            layer = mesh.uv_layers.get(name) or mesh.uv_layers.new(name=name)
            layer.data.foreach_set("uv", block.ravel())
        else:
            old = mesh.color_attributes.get(name)
            if old is not None:
                mesh.color_attributes.remove(old)
            attr = mesh.color_attributes.new(name, data_type, 'CORNER')
            attr.data.foreach_set("color", block.ravel())
    active = data["active"]
    if active["uv"] in mesh.uv_layers:
        mesh.uv_layers.active = mesh.uv_layers[active["uv"]]
    if active["uv_render"] in mesh.uv_layers:
        mesh.uv_layers[active["uv_render"]].active_render = True
    mesh.update()


def store_curves(obj, curves, V):
    """Replace the object's curves by ``curves`` [(vertex indices, closed)], with the positions
    of those vertices in ``V`` (what validate.curve checks them against later)."""
    items = obj.livewire_remesh.curves
    items.clear()
    for k, (indices, closed) in enumerate(curves):
        crv = items.add()
        crv.name = "Curve %d" % (k + 1)
        crv.closed = bool(closed)
        for i in indices:
            cv = crv.control_vertices.add()
            cv.index = int(i)
            cv.co = V[int(i)]


def store_paths(obj, paths):
    """Store traced polylines (object coordinates) on the object's curves, in order: the curves
    overlay draws them."""
    for crv, pts in zip(obj.livewire_remesh.curves, paths):
        crv.path.clear()
        for p in np.asarray(pts, dtype=np.float64).reshape(-1, 3):
            crv.path.add().co = p


def segment_palette(n):
    """``n`` distinct colours (linear RGB) for segments: hues spread by the golden angle,
    leaving out red, which marks bad faces."""
    import colorsys
    out = []
    for k in range(n):
        hue = 0.08 + 0.8 * ((0.5 + k * 0.618033988749895) % 1.0)
        out.append(colorsys.hsv_to_rgb(hue, 0.6 if k % 2 else 0.45, 0.95))
    return out


def _corner_polygons(mesh):
    """Polygon index of every face corner (loop)."""
    n = len(mesh.polygons)
    totals = np.empty(n, dtype=np.int32)
    mesh.polygons.foreach_get("loop_total", totals)
    return np.repeat(np.arange(n, dtype=np.int32), totals)


def _color_attribute(mesh):
    attr = mesh.color_attributes.get(C.COLOR_ATTRIBUTE)
    if attr is not None and (attr.domain != 'CORNER' or attr.data_type != 'BYTE_COLOR'):
        mesh.color_attributes.remove(attr)
        attr = None
    if attr is None:
        attr = mesh.color_attributes.new(C.COLOR_ATTRIBUTE, 'BYTE_COLOR', 'CORNER')
    return attr


def make_active_color(mesh, name):
    """Make colour attribute ``name`` the one Solid shading > Attribute shows and renders use.
    Every Blender here has ``active_color`` (an attribute) and ``render_color_index``; 4.x also
    writable names (``active_color_name``, ``default_color_name``: read-only on 3.4)."""
    colors = mesh.color_attributes
    index = [a.name for a in colors].index(name)
    rna = colors.bl_rna.properties
    if "active_color" in rna:
        colors.active_color = colors[index]
    for prop in ("active_color_name", "default_color_name", "render_color_index"):
        if prop in rna and not rna[prop].is_readonly:
            setattr(colors, prop, index if prop == "render_color_index" else name)


def write_segment_colors(mesh, labels, colors, bad=None):
    """Face-corner colour attribute ``segment_color``: each face the colour of its segment
    (``colors[k]`` for the k-th distinct label, in increasing order), faces where ``bad`` is
    true red; made the active colour."""
    labels = np.ascontiguousarray(labels, dtype=np.int32).ravel()
    if len(labels) != len(mesh.polygons):
        raise ValueError("%s: %d labels for %d faces" % (C.COLOR_ATTRIBUTE, len(labels),
                                                         len(mesh.polygons)))
    distinct = np.unique(labels)
    table = np.ones((len(distinct), 4), dtype=np.float32)
    table[:, :3] = np.asarray(colors, dtype=np.float32).reshape(-1, 3)[:len(distinct)]
    face_rgba = table[np.searchsorted(distinct, labels)]
    if bad is not None:
        face_rgba[np.asarray(bad, dtype=bool).ravel()] = C.BAD_FACE_COLOR + (1.0,)
    attr = _color_attribute(mesh)
    attr.data.foreach_set("color", face_rgba[_corner_polygons(mesh)].ravel())
    make_active_color(mesh, attr.name)
    return attr


_repaint = {"suppressed": 0}


class _repaint_suppressed:
    def __enter__(self):
        _repaint["suppressed"] += 1

    def __exit__(self, *exc):
        _repaint["suppressed"] -= 1


def paint_segment(mesh, label, color):
    """Recolour the faces of segment ``label`` in ``segment_color`` (bad faces stay red): the
    panel's colour swatch of a segment calls this when the user changes it."""
    if _repaint["suppressed"] or mesh.is_editmode:
        return      # in Edit Mode the attribute's values are not reachable through the mesh
    labels = read_int_face_attribute(mesh, C.SEGMENT_ATTRIBUTE)
    attr = mesh.color_attributes.get(C.COLOR_ATTRIBUTE)
    if labels is None or attr is None or attr.domain != 'CORNER':
        return
    rgba = np.empty(len(mesh.loops) * 4, dtype=np.float32)
    attr.data.foreach_get("color", rgba)
    rgba = rgba.reshape(-1, 4)
    bad = bad_face_flags(mesh)
    faces = labels == label
    if bad is not None:
        faces &= ~bad
    rgba[faces[_corner_polygons(mesh)], :3] = color
    attr.data.foreach_set("color", rgba.ravel())
    mesh.update()


def bad_face_flags(mesh):
    """bool per polygon from the ``small_angle`` / ``wide_angle`` attributes, or None."""
    flags = [read_int_face_attribute(mesh, name)
             for name in (C.SMALL_ANGLE_ATTRIBUTE, C.WIDE_ANGLE_ATTRIBUTE)]
    flags = [f != 0 for f in flags if f is not None]
    if not flags:
        return None
    return np.logical_or.reduce(flags)


def select_faces(obj, mask):
    """In Edit Mode (entered if needed), face select mode: select exactly the polygons where
    ``mask`` is true. Returns how many."""
    import bmesh
    mask = np.asarray(mask, dtype=bool).ravel()
    if obj.mode != 'EDIT':
        bpy.ops.object.mode_set(mode='EDIT')
    bm = bmesh.from_edit_mesh(obj.data)
    if len(bm.faces) != len(mask):
        raise ValueError("'%s': %d faces in Edit Mode, %d expected" % (obj.name, len(bm.faces),
                                                                        len(mask)))
    bpy.context.tool_settings.mesh_select_mode = (False, False, True)
    bm.select_mode = {'FACE'}
    for v in bm.verts:
        v.select_set(False)
    for e in bm.edges:
        e.select_set(False)
    bm.faces.ensure_lookup_table()
    for f, on in zip(bm.faces, mask.tolist()):
        f.select_set(on)
    bm.select_history.clear()
    bm.select_flush_mode()
    bmesh.update_edit_mesh(obj.data)
    return int(mask.sum())
