"""trace / segment / remesh operators with the real core on a small ico sphere whose equator
curve comes from the Edit Mode selection history."""

import math

import bmesh
import bpy
import numpy as np
import pytest

from addon_helpers import ball_with_curve, make_mesh_object, mesh_snapshot
from livewire_remesh import constants as C, convert, core, operators


@pytest.fixture(autouse=True)
def empty_result_cache():
    operators._result_cache.update(key=None, result=None)
    yield
    operators._result_cache.update(key=None, result=None)


def _same(a, b):
    return all(np.array_equal(x, y) for x, y in zip(a, b))


def _face_centres_z(obj):
    return np.array([p.center.z for p in obj.data.polygons])


def _check_segments(obj, count):
    """`segment` attribute with ``count`` segments, split at the equator; face maps
    "Segment 1..N" where this Blender has face maps, else Sculpt Face Sets 1..N."""
    labels = convert.read_int_face_attribute(obj.data, C.SEGMENT_ATTRIBUTE)
    assert labels is not None and len(np.unique(labels)) == count
    z = _face_centres_z(obj)
    far = np.abs(z) > 0.3      # away from the curve: one label per hemisphere
    assert len(np.unique(labels[far & (z > 0)])) == 1 and len(np.unique(labels[far & (z < 0)])) == 1
    assert labels[far & (z > 0)][0] != labels[far & (z < 0)][0]
    if convert.has_face_maps():
        assert [fm.name for fm in obj.face_maps] == ["Segment %d" % (k + 1) for k in range(count)]
    else:
        face_sets = convert.read_int_face_attribute(obj.data, C.FACE_SET_ATTRIBUTE)
        assert np.array_equal(face_sets, np.searchsorted(np.unique(labels), labels) + 1)
    return labels


def test_trace_stores_paths_and_curve_object():
    obj = ball_with_curve()
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.trace() == {'FINISHED'}
    crv = obj.livewire_remesh.curves[0]
    assert len(crv.path) >= len(crv.control_vertices)
    path = np.array([tuple(p.co) for p in crv.path])
    assert np.allclose(np.linalg.norm(path, axis=1), 1.0, atol=0.05)   # on the sphere
    assert np.abs(path[:, 2]).max() < 0.3                                # near the equator
    assert list(bpy.data.objects.keys()) == ["Ball"]       # drawn by the overlay, no object
    assert _same(before, mesh_snapshot(obj))


def test_segment_new_object_source_untouched():
    obj = ball_with_curve()
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    assert _same(before, mesh_snapshot(obj))
    seg = bpy.data.objects["Ball" + C.SEGMENTED_SUFFIX]
    assert seg.matrix_world == obj.matrix_world
    _check_segments(seg, 2)
    settings = bpy.context.scene.livewire_remesh
    assert settings.quality_input.valid and settings.quality_input.source == "Ball"
    assert settings.quality_segmented.valid and settings.quality_segmented.source == seg.name
    assert settings.quality_segmented.faces == len(seg.data.polygons)


def test_segment_in_place_and_undo():
    obj = ball_with_curve()
    before = mesh_snapshot(obj)
    bpy.ops.ed.undo_push(message="before")
    assert bpy.ops.livewire_remesh.segment(in_place=True) == {'FINISHED'}
    bpy.ops.ed.undo_push(message="after")
    obj = bpy.data.objects["Ball"]
    assert "Ball" + C.SEGMENTED_SUFFIX not in bpy.data.objects
    _check_segments(obj, 2)
    assert len(obj.livewire_remesh.curves) == 0    # their vertex indices no longer apply
    bpy.ops.ed.undo()
    obj = bpy.data.objects["Ball"]
    assert convert.read_int_face_attribute(obj.data, C.SEGMENT_ATTRIBUTE) is None
    assert len(obj.livewire_remesh.curves) == 1
    assert _same(before, mesh_snapshot(obj))


def test_segment_without_curves_errors():
    make_mesh_object()
    with pytest.raises(RuntimeError, match="no live-wire curves"):
        bpy.ops.livewire_remesh.segment()
    assert len(bpy.data.objects) == 1


def test_segment_renumbered_curve_errors():
    ball_with_curve()
    bpy.ops.object.mode_set(mode='EDIT')
    bpy.ops.mesh.select_all(action='SELECT')
    bpy.ops.mesh.sort_elements(type='REVERSE', elements={'VERT'})
    bpy.ops.object.mode_set(mode='OBJECT')
    names = sorted(bpy.data.objects.keys())
    with pytest.raises(RuntimeError, match="redraw the curve"):
        bpy.ops.livewire_remesh.segment()
    assert sorted(bpy.data.objects.keys()) == names


def test_remesh_result_attributes_materials_quality_source_untouched():
    obj = ball_with_curve()
    for n in ("red", "blue"):
        obj.data.materials.append(bpy.data.materials.new(n))
    convert.write_material_indices(obj.data, (_face_centres_z(obj) > 0.5).astype(np.int32))
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.remesh(min_angle=math.radians(30.0)) == {'FINISHED'}
    assert _same(before, mesh_snapshot(obj))
    rem = bpy.data.objects["Ball" + C.REMESHED_SUFFIX]
    assert bpy.context.active_object == rem
    _check_segments(rem, 2)      # segmented from the curve first, segments kept by the remesh
    # materials carried from the closest source face (core.closest_faces)
    assert [m.name for m in rem.data.materials] == ["red", "blue"]
    mats, zr = convert.material_indices(rem.data), _face_centres_z(rem)
    far = np.abs(zr - 0.5) > 0.15
    assert np.array_equal(mats[far], (zr[far] > 0.5).astype(np.int32))
    # small_angle: the core's per-face minimum angle below min_angle; none left at 30 degrees
    V, F, _ = convert.mesh_to_arrays(rem)
    small = convert.read_int_face_attribute(rem.data, C.SMALL_ANGLE_ATTRIBUTE)
    assert np.array_equal(small, (np.asarray(core.face_min_angles(V, F)) < 30.0).astype(np.int32))
    assert small.sum() == 0
    settings = bpy.context.scene.livewire_remesh
    assert settings.quality_input.valid and settings.quality_input.source == "Ball"
    assert settings.quality_segmented.valid
    assert settings.quality_remeshed.valid and settings.quality_remeshed.source == rem.name
    assert settings.quality_remeshed.faces == len(F)
    assert settings.quality_remeshed.angle_min >= 30.0 - 1e-6
    assert 0 <= settings.hausdorff_percent < 5


def test_remesh_uses_segment_attribute_and_redo_cache():
    """A segmented object (no curves of its own) is remeshed by its `segment` attribute; the redo
    panel's execute() with unchanged input and parameters reuses the result."""
    ball_with_curve()
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    seg = bpy.data.objects["Ball" + C.SEGMENTED_SUFFIX]
    assert len(seg.livewire_remesh.curves) == 0
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    rem = bpy.data.objects[seg.name + C.REMESHED_SUFFIX]
    _check_segments(rem, 2)
    first = operators._result_cache["result"]
    bpy.context.view_layer.objects.active = seg
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}          # as the redo panel would
    assert operators._result_cache["result"] is first                 # not recomputed
    bpy.context.view_layer.objects.active = seg
    assert bpy.ops.livewire_remesh.remesh(iterations=3) == {'FINISHED'}
    assert operators._result_cache["result"] is not first             # new parameters: rerun


def test_remesh_reports_bad_angles_as_warning(capfd):
    """A minimum angle the core cannot reach everywhere (a cube: right triangles between sharp
    edges it keeps) is reported as a WARNING and marked, not hidden."""
    bpy.ops.mesh.primitive_cube_add()
    bpy.context.active_object.name = "Hard"
    assert bpy.ops.livewire_remesh.remesh(min_angle=math.radians(50.0)) == {'FINISHED'}
    bad = operators._result_cache["result"]["report"]["small_angles"]["bad_after"]
    rem = bpy.data.objects["Hard" + C.REMESHED_SUFFIX]
    small = convert.read_int_face_attribute(rem.data, C.SMALL_ANGLE_ATTRIBUTE)
    assert bad > 0 and small.sum() == bad
    assert ("Warning: %s: %d triangles still have an angle below 50 degrees" % (rem.name, bad)
            in capfd.readouterr().out)


def test_remesh_passes_angle_and_error_options():
    """The panel's crease angle, error bound and max angle reach the core: its report shows
    them, and the result has no angle above max_angle exactly when none is reported left."""
    bpy.ops.mesh.primitive_cube_add()
    box = bpy.context.active_object
    box.name = "Box"
    assert bpy.ops.livewire_remesh.remesh(crease_angle=0.0, error_bound=False,
                                          max_angle=math.pi) == {'FINISHED'}
    report = operators._result_cache["result"]["report"]
    assert report["constrained_edges"] == 0 and np.isinf(report["max_error"])
    bpy.context.view_layer.objects.active = box
    assert bpy.ops.livewire_remesh.remesh(max_error=0.01,
                                          max_angle=math.radians(100.0)) == {'FINISHED'}
    result = operators._result_cache["result"]
    report = result["report"]
    assert report["constrained_edges"] > 0          # the cube's 90 degree edges, kept
    assert report["max_error"] == pytest.approx(0.01)
    wide = report["small_angles"]["wide_after"]
    assert (core.quality(result["V"], result["F"])["angle_max"] <= 100.0 + 1e-9) == (wide == 0)


def test_remesh_undo_removes_result_keeps_source():
    obj = make_mesh_object("Plain", subdivisions=3)
    before = mesh_snapshot(obj)
    bpy.ops.ed.undo_push(message="before remesh")
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    bpy.ops.ed.undo_push(message="remeshed")
    assert "Plain" + C.REMESHED_SUFFIX in bpy.data.objects
    bpy.ops.ed.undo()
    assert "Plain" + C.REMESHED_SUFFIX not in bpy.data.objects
    assert _same(before, mesh_snapshot(bpy.data.objects["Plain"]))


def test_remesh_bad_input_nothing_changed():
    make_mesh_object("Empty", kind="empty")
    with pytest.raises(RuntimeError, match="empty"):
        bpy.ops.livewire_remesh.remesh()
    assert list(bpy.data.objects.keys()) == ["Empty"]


def test_remesh_rejects_non_manifold_nothing_changed():
    obj = make_mesh_object("Fin", kind="grid")
    bpy.ops.object.mode_set(mode='EDIT')
    bm = bmesh.from_edit_mesh(obj.data)
    e = [e for e in bm.edges if len(e.link_faces) == 2][0]
    bm.faces.new((e.verts[0], e.verts[1], bm.verts.new((0, 0, 3))))
    bmesh.update_edit_mesh(obj.data)
    bpy.ops.object.mode_set(mode='OBJECT')
    with pytest.raises(RuntimeError, match="cannot be processed"):
        bpy.ops.livewire_remesh.remesh()
    assert list(bpy.data.objects.keys()) == ["Fin"]
    assert operators._result_cache["key"] is None      # the core was never asked


def test_remesh_turns_mixed_normals_and_warns(capfd):
    """An object whose faces disagree about outside (a third of them flipped) is remeshed
    instead of refused: the result is consistently oriented, the user is warned with the count,
    and the source keeps its flipped faces."""
    obj = make_mesh_object("Mixed", subdivisions=3)
    bpy.ops.object.mode_set(mode='EDIT')
    bm = bmesh.from_edit_mesh(obj.data)
    bm.faces.ensure_lookup_table()
    flipped = [f for f in bm.faces if f.index % 3 == 0]
    bmesh.ops.reverse_faces(bm, faces=flipped)
    bmesh.update_edit_mesh(obj.data)
    bpy.ops.object.mode_set(mode='OBJECT')
    V, F, _ = convert.mesh_to_arrays(obj)
    with pytest.raises(ValueError, match="same direction"):
        core.check_mesh(V, F)
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    assert _same(before, mesh_snapshot(obj))
    out = capfd.readouterr().out
    assert "'Mixed': %d faces pointed the other way" % len(flipped) in out
    rem = bpy.data.objects["Mixed" + C.REMESHED_SUFFIX]
    V2, F2, _ = convert.mesh_to_arrays(rem)
    core.check_mesh(V2, F2)
    # the majority kept its orientation, so the normals of the result point outwards
    n = np.cross(V2[F2[:, 1]] - V2[F2[:, 0]], V2[F2[:, 2]] - V2[F2[:, 0]])
    assert (np.einsum("ij,ij->i", n, V2[F2].mean(axis=1)) > 0).all()


def test_moebius_strip_is_refused_with_its_reason():
    """No orientation exists: the check's own message reaches the user, nothing is written."""
    k = 6
    mesh = bpy.data.meshes.new("Strip")
    verts, faces = [], []
    for i in range(k):
        a = 2 * np.pi * i / k
        w = np.pi * i / k                      # half a turn over the loop
        c = np.array([np.cos(a), np.sin(a), 0.0])
        d = 0.3 * (np.cos(w) * c + np.sin(w) * np.array([0, 0, 1.0]))
        verts += [tuple(c - d), tuple(c + d)]
    for i in range(k):
        a, b = 2 * i, 2 * i + 1
        c, d = (2 * (i + 1), 2 * (i + 1) + 1) if i < k - 1 else (1, 0)
        faces += [(a, b, d), (a, d, c)]
    mesh.from_pydata(verts, [], faces)
    from addon_helpers import link_active
    link_active(bpy.data.objects.new("Strip", mesh))
    with pytest.raises(RuntimeError, match="'Strip' cannot be processed: .*not orientable"):
        bpy.ops.livewire_remesh.remesh()
    assert list(bpy.data.objects.keys()) == ["Strip"]
