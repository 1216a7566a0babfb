import bpy
import pytest

from addon_helpers import link_active, make_mesh_object, select_in_order


def curves_of(obj):
    return obj.livewire_remesh.curves


def test_add_curve_from_select_history_in_click_order():
    obj = make_mesh_object()
    order = [7, 2, 11, 5]
    select_in_order(obj, order)
    assert bpy.ops.livewire_remesh.add_curve() == {'FINISHED'}
    crv = curves_of(obj)[0]
    assert crv.indices() == order
    assert not crv.closed
    bpy.ops.object.mode_set(mode='OBJECT')
    for cv in crv.control_vertices:
        assert tuple(cv.co) == pytest.approx(tuple(obj.data.vertices[cv.index].co))
    assert crv.name == "Curve 1"


def test_closed_when_last_equals_first():
    # Blender's select_history holds each vertex once (re-clicking moves it to the end), so the
    # rule is checked on the ordering helper the operator uses.
    from livewire_remesh.pipeline import ordered_control_vertices
    assert ordered_control_vertices([1, 4, 9, 1], False) == ([1, 4, 9], True)
    assert ordered_control_vertices([1, 4, 9], False) == ([1, 4, 9], False)
    assert ordered_control_vertices([1, 4, 9], True) == ([1, 4, 9], True)


def test_closed_toggle():
    obj = make_mesh_object()
    select_in_order(obj, [1, 4, 9])
    bpy.context.scene.livewire_remesh.closed = True
    assert bpy.ops.livewire_remesh.add_curve() == {'FINISHED'}
    assert curves_of(obj)[0].closed
    assert bpy.ops.livewire_remesh.add_curve(closed=False) == {'FINISHED'}
    assert not curves_of(obj)[1].closed


def test_error_not_a_mesh():
    obj = bpy.data.objects.new("Empty", None)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    with pytest.raises(RuntimeError, match="not a mesh"):
        bpy.ops.livewire_remesh.add_curve()


def test_error_fewer_than_two_vertices():
    obj = make_mesh_object()
    select_in_order(obj, [3])
    with pytest.raises(RuntimeError, match="Fewer than two"):
        bpy.ops.livewire_remesh.add_curve()
    assert len(curves_of(obj)) == 0


def test_error_same_vertex_twice_is_not_a_curve():
    obj = make_mesh_object()
    select_in_order(obj, [3, 3])
    with pytest.raises(RuntimeError, match="Fewer than two"):
        bpy.ops.livewire_remesh.add_curve()
    assert len(curves_of(obj)) == 0


def test_error_closed_needs_three():
    obj = make_mesh_object()
    select_in_order(obj, [3, 4])
    with pytest.raises(RuntimeError, match="at least three"):
        bpy.ops.livewire_remesh.add_curve(closed=True)
    assert len(curves_of(obj)) == 0


def test_error_not_in_edit_mode():
    obj = make_mesh_object()
    with pytest.raises(RuntimeError, match="Edit Mode"):
        bpy.ops.livewire_remesh.add_curve()
    assert len(curves_of(obj)) == 0


def test_remove_rename_toggle():
    obj = make_mesh_object()
    for order in ([0, 1], [2, 3], [4, 5]):
        select_in_order(obj, order)
        bpy.ops.livewire_remesh.add_curve()
    curves = curves_of(obj)
    assert [c.name for c in curves] == ["Curve 1", "Curve 2", "Curve 3"]
    curves[1].name = "Ear"
    curves[1].closed = True
    obj.livewire_remesh.active_curve_index = 0
    assert bpy.ops.livewire_remesh.remove_curve() == {'FINISHED'}
    assert [c.name for c in curves] == ["Ear", "Curve 3"]
    assert curves[0].closed
    assert bpy.ops.livewire_remesh.remove_curve(index=1) == {'FINISHED'}
    assert [c.name for c in curves] == ["Ear"]
    with pytest.raises(RuntimeError, match="No curve 5"):
        bpy.ops.livewire_remesh.remove_curve(index=5)


def test_select_curve_restores_history():
    import bmesh
    obj = make_mesh_object()
    select_in_order(obj, [6, 2, 8])
    bpy.ops.livewire_remesh.add_curve()
    bpy.ops.mesh.select_all(action='DESELECT')
    assert bpy.ops.livewire_remesh.select_curve() == {'FINISHED'}
    bm = bmesh.from_edit_mesh(obj.data)
    history = bm.select_history
    assert [history[i].index for i in range(len(history))] == [6, 2, 8]


def test_add_curve_traces_when_available():
    """The traced path is stored on the curve (the overlay draws it); no object is added."""
    obj = make_mesh_object("Traced", subdivisions=3)
    select_in_order(obj, [0, 7, 30])
    assert bpy.ops.livewire_remesh.add_curve(closed=True) == {'FINISHED'}
    crv = obj.livewire_remesh.curves[0]
    assert len(crv.path) >= 3
    assert list(bpy.data.objects.keys()) == ["Traced"]
    assert obj.mode == 'EDIT'


def test_add_curve_untraceable_mesh_still_adds_with_warning():
    """A mesh the core refuses (here: a non-manifold edge) still gets the curve; tracing is
    skipped."""
    mesh = bpy.data.meshes.new("Fin")
    mesh.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1)], [],
                     [(0, 1, 2), (1, 0, 3), (0, 1, 4)])
    obj = link_active(bpy.data.objects.new("Fin", mesh))
    select_in_order(obj, [0, 1])
    assert bpy.ops.livewire_remesh.add_curve() == {'FINISHED'}
    assert len(obj.livewire_remesh.curves) == 1 and len(obj.livewire_remesh.curves[0].path) == 0


def test_live_wire_reused_for_same_mesh_only():
    from livewire_remesh import core, pipeline
    import numpy as np
    V, F = core.icosphere(2)
    V, F = pipeline.as_arrays(V, F)
    lw = pipeline.live_wire(V, F)
    assert pipeline.live_wire(V.copy(), F.copy()) is lw
    V2 = V.copy()
    V2[0] *= 1.01
    assert pipeline.live_wire(V2, F) is not lw
    assert np.asarray(pipeline.trace(V2, F, [([0, 5], False)])[0]).shape[1] == 3


def test_remesh_releases_the_live_wire():
    """The remesh stage does not hold the cached live-wire through its peak memory."""
    import weakref
    from livewire_remesh import core, pipeline
    V, F = pipeline.as_arrays(*core.icosphere(2))
    lw = weakref.ref(pipeline.live_wire(V, F))
    pipeline.remesh(V, F, params=pipeline.RemeshParams(iterations=1))
    assert lw() is None
    assert pipeline.live_wire(V, F) is not None
