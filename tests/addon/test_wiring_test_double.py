"""Data flow of the segment / remesh operators, checked before the native stages exist.

TEST DOUBLES ONLY (nothing here is in the add-on): ``segment`` returns the input mesh with labels
split by the sign of z, ``remesh`` returns its input unchanged, ``closest_faces`` the identity.
They check what the operators write into Blender (objects, attributes, face maps, materials,
quality box, undo, redo cache), not any geometry. Every other core function is the real one.
"""

import types

import bpy
import numpy as np
import pytest

from addon_helpers import make_mesh_object, mesh_snapshot, select_in_order
from livewire_remesh import constants as C, convert, native, operators


@pytest.fixture
def double_core(monkeypatch):
    real = native.get_core()
    if real is None or not (native.available("check") and native.available("quality")):
        pytest.skip("needs the real core.check_mesh and core.quality")
    calls = {"segment": 0, "remesh": 0}

    def segment(V, F, curves, method="refine"):
        calls["segment"] += 1
        z = V[F].mean(axis=1)[:, 2]
        return V.copy(), F.copy(), (z > 0).astype(np.int32)

    def remesh(V, F, labels=None, progress=None, **params):
        calls["remesh"] += 1
        if progress is not None:
            progress(1.0)
        return V.copy(), F.copy(), None if labels is None else labels.copy()

    def closest_faces(V, F, points):
        return np.arange(len(points), dtype=np.int32)

    ns = {n: getattr(real, n) for n in dir(real) if not n.startswith("_")}
    for name in ("segment", "remesh"):      # count the real ones too, once they exist
        if name in ns:
            def counted(*a, _fn=ns[name], _name=name, **k):
                calls[_name] += 1
                return _fn(*a, **k)
            ns[name] = counted
    # the doubles replace only what the real core does not have yet
    for name, fn in (("segment", segment), ("remesh", remesh), ("closest_faces", closest_faces)):
        ns.setdefault(name, fn)
    monkeypatch.setattr(native, "_core", types.SimpleNamespace(**ns))
    operators._result_cache.update(key=None, result=None)
    yield calls
    operators._result_cache.update(key=None, result=None)


def _ball_with_curve(name="Ball"):
    obj = make_mesh_object(name, subdivisions=3)
    V, _, _ = convert.mesh_to_arrays(obj)
    ring = np.where(np.abs(V[:, 2]) < 0.2)[0]
    ring = ring[np.argsort(np.arctan2(V[ring, 1], V[ring, 0]))][::4]
    select_in_order(obj, [int(i) for i in ring])
    bpy.ops.livewire_remesh.add_curve(closed=True)
    bpy.ops.object.mode_set(mode='OBJECT')
    return obj


def _same(a, b):
    return all(np.array_equal(x, y) for x, y in zip(a, b))


def test_segment_writes_new_object(double_core):
    obj = _ball_with_curve()
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    assert _same(before, mesh_snapshot(obj))
    seg = bpy.data.objects["Ball" + C.SEGMENTED_SUFFIX]
    assert seg.matrix_world == obj.matrix_world
    labels = convert.read_int_face_attribute(seg.data, C.SEGMENT_ATTRIBUTE)
    z = np.array([p.center.z for p in seg.data.polygons])
    assert np.array_equal(labels, (z > 0).astype(np.int32))
    if convert.has_face_maps():
        assert [fm.name for fm in seg.face_maps] == ["Segment 1", "Segment 2"]
    settings = bpy.context.scene.livewire_remesh
    assert settings.quality_input.valid and settings.quality_segmented.valid
    assert settings.quality_segmented.source == seg.name


def test_segment_in_place_and_undo(double_core):
    obj = _ball_with_curve()
    before = mesh_snapshot(obj)
    bpy.ops.ed.undo_push(message="before")
    assert bpy.ops.livewire_remesh.segment(in_place=True) == {'FINISHED'}
    bpy.ops.ed.undo_push(message="after")
    obj = bpy.data.objects["Ball"]
    assert convert.read_int_face_attribute(obj.data, C.SEGMENT_ATTRIBUTE) is not None
    assert len(obj.livewire_remesh.curves) == 0
    bpy.ops.ed.undo()
    obj = bpy.data.objects["Ball"]
    assert convert.read_int_face_attribute(obj.data, C.SEGMENT_ATTRIBUTE) is None
    assert len(obj.livewire_remesh.curves) == 1
    assert _same(before, mesh_snapshot(obj))


def test_remesh_writes_result_materials_small_angle(double_core):
    obj = _ball_with_curve()
    for n in ("red", "blue"):
        obj.data.materials.append(bpy.data.materials.new(n))
    z = np.array([p.center.z for p in obj.data.polygons])
    convert.write_material_indices(obj.data, (z > 0.5).astype(np.int32))
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.remesh(min_angle=55.0) == {'FINISHED'}
    assert double_core == {"segment": 1, "remesh": 1}     # curves, no segment attribute yet
    assert _same(before, mesh_snapshot(obj))
    rem = bpy.data.objects["Ball" + C.REMESHED_SUFFIX]
    assert [m.name for m in rem.data.materials] == ["red", "blue"]
    zr = np.array([p.center.z for p in rem.data.polygons])
    assert np.array_equal(convert.material_indices(rem.data), (zr > 0.5).astype(np.int32))
    assert np.array_equal(convert.read_int_face_attribute(rem.data, C.SEGMENT_ATTRIBUTE),
                          (zr > 0).astype(np.int32))
    V, F, _ = convert.mesh_to_arrays(rem)
    angles = native.get_core().face_min_angles(V, F)
    small = convert.read_int_face_attribute(rem.data, C.SMALL_ANGLE_ATTRIBUTE)
    assert np.array_equal(small, (np.asarray(angles).ravel() < 55.0).astype(np.int32))
    assert 0 < small.sum() < len(small)
    settings = bpy.context.scene.livewire_remesh
    assert settings.quality_remeshed.valid and settings.quality_remeshed.faces == len(F)


def test_remesh_uses_segment_attribute_and_redo_cache(double_core):
    obj = make_mesh_object("Seg", subdivisions=3)
    convert.write_segments(obj, np.arange(len(obj.data.polygons)) % 3)
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    assert double_core == {"segment": 0, "remesh": 1}
    bpy.context.view_layer.objects.active = bpy.data.objects["Seg"]
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}        # as the redo panel would
    assert double_core["remesh"] == 1
    assert bpy.ops.livewire_remesh.remesh(iterations=3) == {'FINISHED'}
    assert double_core["remesh"] == 2
    rem = bpy.data.objects["Seg" + C.REMESHED_SUFFIX]
    assert len(np.unique(convert.read_int_face_attribute(rem.data, C.SEGMENT_ATTRIBUTE))) == 3


def test_remesh_undo_removes_result(double_core):
    obj = make_mesh_object("Plain", subdivisions=3)
    before = mesh_snapshot(obj)
    bpy.ops.ed.undo_push(message="before")
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    bpy.ops.ed.undo_push(message="after")
    assert "Plain" + C.REMESHED_SUFFIX in bpy.data.objects
    bpy.ops.ed.undo()
    assert "Plain" + C.REMESHED_SUFFIX not in bpy.data.objects
    assert _same(before, mesh_snapshot(bpy.data.objects["Plain"]))


def test_remesh_rejects_non_manifold_nothing_changed(double_core):
    obj = make_mesh_object("Fin", kind="grid")
    import bmesh
    bpy.ops.object.mode_set(mode='EDIT')
    bm = bmesh.from_edit_mesh(obj.data)
    e = [e for e in bm.edges if len(e.link_faces) == 2][0]
    bm.faces.new((e.verts[0], e.verts[1], bm.verts.new((0, 0, 3))))
    bmesh.update_edit_mesh(obj.data)
    bpy.ops.object.mode_set(mode='OBJECT')
    with pytest.raises(RuntimeError, match="cannot be processed"):
        bpy.ops.livewire_remesh.remesh()
    assert double_core["remesh"] == 0
    assert list(bpy.data.objects.keys()) == ["Fin"]


def test_trace_stores_paths_and_curve_object(double_core, monkeypatch):
    class LiveWire:       # test double: the "path" is just the control vertices
        def __init__(self, V, F):
            self.V = V

        def trace(self, control_vertices, closed=False):
            return types.SimpleNamespace(points=self.V[list(control_vertices)])
    if not native.available("trace"):
        monkeypatch.setattr(native._core, "LiveWire", LiveWire, raising=False)
    obj = _ball_with_curve()
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.trace() == {'FINISHED'}
    crv = obj.livewire_remesh.curves[0]
    assert len(crv.path) >= len(crv.control_vertices)
    shown = bpy.data.objects["Ball" + C.TRACE_SUFFIX]
    assert shown.type == 'CURVE' and shown.data.splines[0].use_cyclic_u
    assert _same(before, mesh_snapshot(obj))


def test_batch_script_pipeline_in_process(double_core, tmp_path):
    """blender_scripts/remesh.py's full path (demo input, .blend output, report) in this Blender,
    with the doubles above standing in for the missing stages."""
    import json
    import runpy
    from addon_helpers import REPO
    class LiveWire:       # test double: the "path" is just the control vertices
        def __init__(self, V, F):
            self.V = V

        def trace(self, control_vertices, closed=False):
            return types.SimpleNamespace(points=self.V[list(control_vertices)])
    if not native.available("trace"):
        native._core.LiveWire = LiveWire
    script = runpy.run_path(REPO + "/blender_scripts/remesh.py", run_name="remesh_lib")
    out = tmp_path / "out"
    code = script["main"](["--output-dir", str(out), "--min-angle", "50"])
    report = json.loads((out / "suzanne_report.json").read_text())
    assert code == (0 if not report["unavailable"] else 3)
    assert set(report["unavailable"]) <= {"hausdorff"}
    assert report["curves"][0]["traced_points"] >= 3
    assert report["segments"] == 2     # a closed curve around the ear: ear and the rest
    from livewire_remesh import core as real_core
    if not hasattr(real_core, "remesh"):
        # the remesh double returns its input: the segmented mesh
        assert report["remeshed"]["faces"] == report["segmented"]["faces"]
    assert report["seconds"]["segment"] is not None and report["seconds"]["remesh"] is not None
    blend = out / "suzanne_remeshed.blend"
    assert sorted(p.name for p in out.iterdir()) == ["suzanne_remeshed.blend", "suzanne_report.json"]
    bpy.ops.wm.open_mainfile(filepath=str(blend))
    rem = bpy.data.objects["Suzanne" + C.REMESHED_SUFFIX]
    assert convert.read_int_face_attribute(rem.data, C.SEGMENT_ATTRIBUTE) is not None
    assert convert.read_int_face_attribute(rem.data, C.SMALL_ANGLE_ATTRIBUTE).sum() > 0
    assert "Suzanne" + C.SEGMENTED_SUFFIX in bpy.data.objects
    assert bpy.data.objects["Suzanne" + C.TRACE_SUFFIX].type == 'CURVE'
    assert bpy.context.scene.livewire_remesh.quality_remeshed.valid


def test_malformed_native_result_changes_nothing(double_core, monkeypatch):
    """A result whose labels do not match its faces is refused before anything is written."""
    obj = _ball_with_curve()
    before = mesh_snapshot(obj)
    monkeypatch.setattr(native._core, "segment",
                        lambda V, F, curves, method="refine": (V, F, np.zeros(3, np.int32)))
    with pytest.raises(RuntimeError, match="3 labels"):
        bpy.ops.livewire_remesh.segment(in_place=True)
    assert _same(before, mesh_snapshot(bpy.data.objects["Ball"]))
    assert len(bpy.data.objects["Ball"].livewire_remesh.curves) == 1
    assert sorted(bpy.data.objects.keys()) == sorted(["Ball", "Ball" + C.TRACE_SUFFIX]) or \
        list(bpy.data.objects.keys()) == ["Ball"]
