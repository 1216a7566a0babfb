"""What the user sees (headless part): no redo panel that reruns a long job, Add Curve's redo,
results beside their source, segment colours and red bad faces, the segment list, the quality
box's titles, stage progress, and the property conventions."""

import math

import bpy
import numpy as np
import pytest

from addon_helpers import ball_with_curve, make_mesh_object, mesh_snapshot, select_in_order
from livewire_remesh import constants as C, convert, core, jobs, operators, properties, ui


@pytest.fixture(autouse=True)
def empty_result_cache():
    operators._result_cache.update(key=None, result=None)
    yield
    operators._result_cache.update(key=None, result=None)


def _corner_colors(mesh):
    attr = mesh.color_attributes[C.COLOR_ATTRIBUTE]
    rgba = np.empty(len(mesh.loops) * 4, dtype=np.float32)
    attr.data.foreach_get("color", rgba)
    return rgba.reshape(-1, 4)


def _face_colors(mesh):
    """One colour per polygon, checking that all its corners agree."""
    rgba = _corner_colors(mesh)
    starts = np.empty(len(mesh.polygons), dtype=np.int32)
    mesh.polygons.foreach_get("loop_start", starts)
    first = rgba[starts]
    corner_poly = np.repeat(np.arange(len(starts)), np.diff(np.append(starts, len(rgba))))
    assert np.allclose(rgba, first[corner_poly], atol=1 / 255)
    return first[:, :3]


def _active_color_name(mesh):
    colors = mesh.color_attributes
    if hasattr(colors, "active_color_name"):
        return colors.active_color_name
    return colors.active_color.name


# --- 1. The redo panel never reruns a long job ---------------------------------------------

@pytest.mark.parametrize("idname", ["trace", "segment", "remesh"])
def test_long_operators_have_no_redo_panel(idname):
    """Without 'REGISTER' Blender shows no redo panel (and Repeat Last skips them), so nothing
    reruns their job synchronously; 'UNDO' keeps them one undo step."""
    cls = getattr(operators, "LIVEWIRE_REMESH_OT_" + idname)
    assert 'REGISTER' not in cls.bl_options and 'UNDO' in cls.bl_options


def test_own_labels():
    assert operators.LIVEWIRE_REMESH_OT_remesh.bl_label == "Live-wire Remesh"
    assert operators.LIVEWIRE_REMESH_OT_segment.bl_label == "Segment Along Curves"


def test_add_curve_redo_keeps_closed_and_edits_the_same_curve():
    """What the redo panel does: the same operator properties run again after an undo that (in
    Edit Mode) does not take the curve back. The curve is edited, not duplicated; its closed
    state is the one fixed on the first run, whatever the scene says now; the scene is not
    changed; a name given applies to that curve only."""
    obj = make_mesh_object("Redo", subdivisions=2)
    settings = bpy.context.scene.livewire_remesh
    settings.closed = True
    select_in_order(obj, [0, 5, 9])
    assert bpy.ops.livewire_remesh.add_curve() == {'FINISHED'}
    crv = obj.livewire_remesh.curves[0]
    assert crv.closed and crv.uid
    uid = crv.uid
    settings.closed = False          # e.g. an undo that crossed the toggle
    assert bpy.ops.livewire_remesh.add_curve(uid=uid, closed=True, name="Ear") == {'FINISHED'}
    assert [(c.name, c.closed, c.uid) for c in obj.livewire_remesh.curves] == [("Ear", True, uid)]
    assert settings.closed is False
    # SKIP_SAVE: the next Add Curve (another object) does not inherit the name nor closed
    rna = bpy.ops.livewire_remesh.add_curve.get_rna_type().properties
    for name in ("name", "closed", "uid"):
        assert rna[name].is_skip_save, name
    other = make_mesh_object("Other", subdivisions=2)
    select_in_order(other, [1, 2])
    assert bpy.ops.livewire_remesh.add_curve() == {'FINISHED'}
    assert [(c.name, c.closed) for c in other.livewire_remesh.curves] == [("Curve 1", False)]


# --- 2. The result beside the source -------------------------------------------------------

def test_segment_hides_source_and_activates_result():
    obj = ball_with_curve()
    before = mesh_snapshot(obj)
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    seg = bpy.data.objects["Ball" + C.SEGMENTED_SUFFIX]
    assert obj.hide_get() and not seg.hide_get()
    assert bpy.context.view_layer.objects.active == seg and seg.select_get()
    assert not obj.select_get()
    assert seg.livewire_remesh.source == obj and seg.livewire_remesh.result == 'SEGMENTED'
    assert all(np.array_equal(a, b) for a, b in zip(before, mesh_snapshot(obj)))


def test_keep_source_visible():
    obj = ball_with_curve()
    assert bpy.ops.livewire_remesh.remesh(keep_source_visible=True) == {'FINISHED'}
    assert not obj.hide_get()
    assert bpy.context.view_layer.objects.active.name == "Ball" + C.REMESHED_SUFFIX


def test_segment_from_edit_mode_leaves_it_for_the_result():
    obj = ball_with_curve()
    bpy.ops.object.mode_set(mode='EDIT')
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    assert obj.mode == 'OBJECT' and obj.hide_get()
    assert bpy.context.view_layer.objects.active.name == "Ball" + C.SEGMENTED_SUFFIX


def test_remesh_again_replaces_the_earlier_result_in_one_undo_step():
    obj = make_mesh_object("Plain", subdivisions=3)
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    first = mesh_snapshot(bpy.data.objects["Plain" + C.REMESHED_SUFFIX])
    bpy.ops.ed.undo_push(message="first remesh")
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.livewire_remesh.remesh(iterations=2) == {'FINISHED'}
    bpy.ops.ed.undo_push(message="second remesh")
    results = [o for o in bpy.data.objects if o.name.startswith("Plain" + C.REMESHED_SUFFIX)]
    assert [o.name for o in results] == ["Plain" + C.REMESHED_SUFFIX]
    assert results[0].data.name == "Plain" + C.REMESHED_SUFFIX
    assert [m.name for m in bpy.data.meshes] == ["Plain", "Plain" + C.REMESHED_SUFFIX]
    second = mesh_snapshot(results[0])
    assert not all(np.array_equal(a, b) for a, b in zip(first, second))
    bpy.ops.ed.undo()                # one step back: the first result again, alone
    results = [o for o in bpy.data.objects if o.name.startswith("Plain" + C.REMESHED_SUFFIX)]
    assert len(results) == 1
    assert all(np.array_equal(a, b) for a, b in zip(first, mesh_snapshot(results[0])))


def test_remesh_again_keeps_both_when_asked():
    obj = make_mesh_object("Twice", subdivisions=3)
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    bpy.context.view_layer.objects.active = obj
    assert bpy.ops.livewire_remesh.remesh(iterations=3, keep_earlier=True) == {'FINISHED'}
    names = sorted(o.name for o in bpy.data.objects if o.name.startswith("Twice_"))
    assert names == ["Twice" + C.REMESHED_SUFFIX, "Twice" + C.REMESHED_SUFFIX + ".001"]


def test_remesh_of_another_object_does_not_replace():
    a = make_mesh_object("A", subdivisions=2)
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    make_mesh_object("B", subdivisions=2)
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    assert {"A" + C.REMESHED_SUFFIX, "B" + C.REMESHED_SUFFIX} <= set(bpy.data.objects.keys())
    assert bpy.data.objects["A" + C.REMESHED_SUFFIX].livewire_remesh.source == a


# --- 3. Segments and bad faces you can see -------------------------------------------------

def test_segment_colors_one_per_segment_and_active():
    ball_with_curve()
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    seg = bpy.data.objects["Ball" + C.SEGMENTED_SUFFIX]
    mesh = seg.data
    attr = mesh.color_attributes[C.COLOR_ATTRIBUTE]
    assert attr.domain == 'CORNER' and attr.data_type == 'BYTE_COLOR'
    assert _active_color_name(mesh) == C.COLOR_ATTRIBUTE
    labels = convert.read_int_face_attribute(mesh, C.SEGMENT_ATTRIBUTE)
    colors = _face_colors(mesh)
    items = seg.livewire_remesh.segments
    assert [i.label for i in items] == sorted(np.unique(labels).tolist())
    assert [i.faces for i in items] == [int((labels == i.label).sum()) for i in items]
    per_label = []
    for item in items:
        c = np.unique(np.round(colors[labels == item.label], 2), axis=0)
        assert len(c) == 1                                  # one colour per segment
        assert np.allclose(c[0], item.color, atol=2 / 255)  # the panel's swatch is that colour
        per_label.append(tuple(c[0]))
    assert len(set(per_label)) == len(items)                # distinct
    assert all(not (r > 0.9 and g < 0.1 and b < 0.1) for r, g, b in per_label)   # none red


def test_palette_distinct_and_never_red():
    colors = np.array(convert.segment_palette(40))
    assert len(np.unique(np.round(colors, 3), axis=0)) == 40
    assert not any(r > 0.8 and g < 0.3 and b < 0.3 for r, g, b in colors)


def test_remesh_bad_faces_are_red_and_selectable():
    """A cube at min angle 50 degrees keeps right triangles the core cannot repair: exactly
    those are red, flagged, counted, and selected by Select Bad Faces."""
    bpy.ops.mesh.primitive_cube_add()
    bpy.context.active_object.name = "Hard"
    bpy.context.scene.livewire_remesh.min_angle = math.radians(50.0)   # for Select Bad Faces
    assert bpy.ops.livewire_remesh.remesh(min_angle=math.radians(50.0)) == {'FINISHED'}
    rem = bpy.data.objects["Hard" + C.REMESHED_SUFFIX]
    V, F, _ = convert.mesh_to_arrays(rem)
    small = convert.read_int_face_attribute(rem.data, C.SMALL_ANGLE_ATTRIBUTE)
    wide = convert.read_int_face_attribute(rem.data, C.WIDE_ANGLE_ATTRIBUTE)
    assert np.array_equal(small, (core.face_min_angles(V, F) < 50.0).astype(np.int32))
    assert np.array_equal(wide, (core.face_max_angles(V, F) > C.DEFAULT_MAX_ANGLE)
                          .astype(np.int32))
    bad = (small != 0) | (wide != 0)
    assert bad.any() and rem.livewire_remesh.bad_faces == int(bad.sum())
    colors = _face_colors(rem.data)
    red = np.all(np.isclose(colors, C.BAD_FACE_COLOR, atol=1 / 255), axis=1)
    assert np.array_equal(red, bad)
    assert bpy.ops.livewire_remesh.select_bad_faces() == {'FINISHED'}
    assert rem.mode == 'EDIT'
    rem.update_from_editmode()
    selected = np.empty(len(rem.data.polygons), dtype=bool)
    rem.data.polygons.foreach_get("select", selected)
    assert np.array_equal(selected, bad)


def test_select_segment_selects_its_faces_in_edit_mode():
    ball_with_curve()
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    seg = bpy.data.objects["Ball" + C.SEGMENTED_SUFFIX]
    labels = convert.read_int_face_attribute(seg.data, C.SEGMENT_ATTRIBUTE)
    for k in range(len(seg.livewire_remesh.segments)):
        assert bpy.ops.livewire_remesh.select_segment(index=k) == {'FINISHED'}
        assert seg.mode == 'EDIT' and seg.livewire_remesh.active_segment_index == k
        seg.update_from_editmode()
        selected = np.empty(len(seg.data.polygons), dtype=bool)
        seg.data.polygons.foreach_get("select", selected)
        assert np.array_equal(selected, labels == seg.livewire_remesh.segments[k].label)
    with pytest.raises(RuntimeError, match="no segment 9"):
        bpy.ops.livewire_remesh.select_segment(index=8)


def test_changing_a_swatch_repaints_its_segment():
    ball_with_curve()
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    seg = bpy.data.objects["Ball" + C.SEGMENTED_SUFFIX]
    item = seg.livewire_remesh.segments[1]
    other = seg.livewire_remesh.segments[0]
    item.color = (0.0, 0.0, 1.0)
    labels = convert.read_int_face_attribute(seg.data, C.SEGMENT_ATTRIBUTE)
    colors = _face_colors(seg.data)
    assert np.allclose(colors[labels == item.label], (0, 0, 1), atol=1 / 255)
    assert np.allclose(colors[labels == other.label], other.color, atol=2 / 255)


def test_show_segments_needs_colours():
    make_mesh_object("Bare")
    with pytest.raises(RuntimeError, match="no segment colours"):
        bpy.ops.livewire_remesh.show_segments()


# --- 5. Quality box and conventions --------------------------------------------------------

def test_quality_titles_name_each_object_truthfully():
    ball_with_curve()
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    seg = bpy.context.view_layer.objects.active
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    settings = bpy.context.scene.livewire_remesh
    titles = [ui.quality_title(t, q) for t, q in (("Input", settings.quality_input),
                                                   ("Segmented", settings.quality_segmented),
                                                   ("Remeshed", settings.quality_remeshed))]
    assert titles == [("Input", "Ball"), ("Segmented", seg.name),
                      ("Remeshed", seg.name + C.REMESHED_SUFFIX)]
    assert settings.quality_input.polygons == len(bpy.data.objects["Ball"].data.polygons)
    assert settings.hausdorff_from == seg.name
    # curves segmented inside the remesh: that mesh was not kept, and the title says so
    bpy.context.view_layer.objects.active = bpy.data.objects["Ball"]
    assert bpy.ops.livewire_remesh.remesh() == {'FINISHED'}
    assert ui.quality_title("Segmented", settings.quality_segmented) == \
        ("Segmented (not kept)", None)
    assert ui.quality_title("Input", settings.quality_input) == ("Input", "Ball")


def test_quality_faces_as_blender_counts_them():
    bpy.ops.mesh.primitive_cube_add()
    bpy.ops.livewire_remesh.measure()
    q = bpy.context.scene.livewire_remesh.quality_input
    assert q.polygons == 6 and q.faces == 12


def _rna(cls):
    if issubclass(cls, bpy.types.Operator):
        module, name = cls.bl_idname.split(".")
        return getattr(getattr(bpy.ops, module), name).get_rna_type()
    return cls.bl_rna


def _all_properties():
    from livewire_remesh import properties as P
    for cls in (P.LWR_SceneSettings, P.LWR_Curve, P.LWR_Segment, P.LWR_ObjectSettings) + \
            tuple(c for c in operators.classes):
        for prop in _rna(cls).properties:
            if prop.identifier in {"rna_type", "name"} or prop.is_hidden:
                continue
            if prop.identifier.startswith("quality_") or prop.identifier in {
                    "control_vertices", "path", "curves", "segments", "active_curve_index",
                    "active_segment_index"}:
                continue
            yield cls.__name__, prop


def test_every_property_has_a_tooltip():
    missing = ["%s.%s" % (c, p.identifier) for c, p in _all_properties() if not p.description]
    assert missing == []
    chosen = ["%s.%s" % (c, p.identifier) for c, p in _all_properties()
              if "chosen by the core" in p.description]
    assert chosen == []


def test_angle_and_length_units():
    for cls in (properties.LWR_SceneSettings, operators.LIVEWIRE_REMESH_OT_remesh):
        rna = _rna(cls).properties
        for name in ("min_angle", "max_angle", "crease_angle"):
            assert rna[name].subtype == 'ANGLE', name
        for name in ("target_edge_length", "max_error", "tolerance"):
            assert rna[name].subtype == 'DISTANCE', name
    s = bpy.context.scene.livewire_remesh
    assert math.degrees(s.min_angle) == pytest.approx(C.DEFAULT_MIN_ANGLE, abs=1e-4)


def test_operators_in_the_object_and_edit_mesh_menus():
    for menu in ui.MENUS:
        assert ui._menu_entry in getattr(bpy.types, menu)._dyn_ui_initialize()
    ops = set()

    class Layout:
        def operator(self, idname, **k):
            ops.add(idname)

        def separator(self):
            pass
    ui.LIVEWIRE_REMESH_MT_menu.draw(type("M", (), {"layout": Layout()})(), bpy.context)
    assert {"livewire_remesh.segment", "livewire_remesh.remesh", "livewire_remesh.trace",
            "livewire_remesh.select_bad_faces", "livewire_remesh.show_segments"} <= ops


# --- 6. Progress ---------------------------------------------------------------------------

def test_stages_report_every_step_in_order_and_cancel_between_steps():
    seen = []
    stages = jobs.Stages(lambda f, text=None: seen.append((round(f, 3), text)) or True,
                         lambda: core.Cancelled("x"))
    stages.step("a", 0.5)
    inner = stages.step("b", 0.9)
    inner(0.5)
    stages.step("c", 1.0)
    assert seen == [(0.0, "a"), (0.5, "b"), (0.7, "b"), (0.9, "c")]
    stopping = jobs.Stages(lambda f, text=None: False, lambda: core.Cancelled("stop"))
    with pytest.raises(core.Cancelled):
        stopping.step("a", 1.0)
    assert jobs.Stages(None, None).step("a", 1.0) is None


def _recorded_stages(monkeypatch):
    """The progress reports (fraction, stage) the operators' jobs make, given a progress as the
    UI's worker gives them."""
    seen = []

    def progress(fraction, text=None):
        seen.append((fraction, text))
        return True

    class Recording(jobs.Stages):
        def __init__(self, _progress, cancelled):
            super().__init__(progress, cancelled)
    monkeypatch.setattr(jobs, "Stages", Recording)
    return seen


def _reports_per_stage(seen):
    fractions = [f for f, _ in seen]
    assert fractions == sorted(fractions) and fractions[0] == 0.0 and fractions[-1] >= 0.95
    counts = {}
    for _, text in seen:
        counts[text] = counts.get(text, 0) + 1
    return counts


def test_remesh_job_reports_each_stage(monkeypatch):
    """The operator's own job: every step reports with its name, in order, and each native call
    (segmenting, remeshing, the Hausdorff distance) reports inside its share, not only at its
    start: a stage that never reports fails here."""
    obj = ball_with_curve("Steps")
    seen = _recorded_stages(monkeypatch)
    assert bpy.context.view_layer.objects.active == obj
    assert bpy.ops.livewire_remesh.remesh(iterations=2) == {'FINISHED'}
    counts = _reports_per_stage(seen)
    assert seen[0][1] == "segmenting" and seen[-1][1] == "writing the result"
    assert {"measuring angles", "carrying UVs and colours"} <= set(counts)
    for stage in ("segmenting", "remeshing", "measuring the Hausdorff distance"):
        assert counts.get(stage, 0) > 3, (stage, counts)


def test_segment_job_reports_each_stage(monkeypatch):
    ball_with_curve("Steps")
    seen = _recorded_stages(monkeypatch)
    assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
    counts = _reports_per_stage(seen)
    assert seen[0][1] == "segmenting" and seen[-1][1] == "writing the result"
    assert {"keeping the faces the curves do not touch", "carrying UVs and colours",
            "measuring"} <= set(counts)
    assert counts["segmenting"] > 3, counts


# --- 7. Data kept: UV maps and colours -------------------------------------------------------

def _corner_table(mesh, layer):
    """{positions of a face's corners (float32, in order): that face's corner UVs} for a mesh of
    triangles (the result), and the UVs per corner."""
    uv = np.empty(len(mesh.loops) * 2, dtype=np.float32)
    mesh.uv_layers[layer].data.foreach_get("uv", uv)
    co = np.empty(len(mesh.vertices) * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    corner_vertex = np.empty(len(mesh.loops), dtype=np.int32)
    mesh.loops.foreach_get("vertex_index", corner_vertex)
    return uv.reshape(-1, 2), co.reshape(-1, 3), corner_vertex


def _random_uvs(mesh, seed=5):
    """A UV map with a value of its own on every face corner: every edge is a seam."""
    layer = mesh.uv_layers.new(name="Rand")
    uv = np.random.default_rng(seed).random((len(mesh.loops), 2)).astype(np.float32)
    layer.data.foreach_set("uv", uv.ravel())
    return uv


def test_segment_keeps_the_uvs_of_untouched_faces_and_interpolates_split_ones():
    obj = ball_with_curve("Uv")
    uv_src = _random_uvs(obj.data)
    V, F, _ = convert.mesh_to_arrays(obj)
    loops = np.empty(len(F) * 3, dtype=np.int32)
    obj.data.loop_triangles.foreach_get("loops", loops)
    src = {tuple(V[F[t]].astype(np.float32).ravel()): uv_src[loops[3 * t:3 * t + 3]]
           for t in range(len(F))}
    # cut: the curve's points become vertices, so the faces it crosses are split
    assert bpy.ops.livewire_remesh.segment(segmentation='cut') == {'FINISHED'}
    seg = bpy.data.objects["Uv" + C.SEGMENTED_SUFFIX]
    uv, co, corner_vertex = _corner_table(seg.data, "Rand")
    kept = 0
    for f in range(len(seg.data.polygons)):
        corners = slice(3 * f, 3 * f + 3)
        key = tuple(co[corner_vertex[corners]].ravel())
        if key in src:
            assert np.array_equal(uv[corners], src[key]), f     # untouched: identical
            kept += 1
    assert 0.5 * len(F) < kept < len(seg.data.polygons)     # most untouched, some changed
    # split faces take values interpolated from their source face: inside the range of values
    assert uv.min() >= uv_src.min() and uv.max() <= uv_src.max()


def test_remesh_carries_uvs_and_colours_by_projection():
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=12, y_subdivisions=12, size=2.0)
    grid = bpy.context.active_object
    grid.name = "Sheet"
    col = grid.data.color_attributes.new("Col", 'FLOAT_COLOR', 'POINT')
    co = np.empty(len(grid.data.vertices) * 3, dtype=np.float32)
    grid.data.vertices.foreach_get("co", co)
    co = co.reshape(-1, 3)
    rgba = np.column_stack([(co[:, 0] + 1) / 2, (co[:, 1] + 1) / 2, np.zeros(len(co)),
                            np.ones(len(co))]).astype(np.float32)
    col.data.foreach_set("color", rgba.ravel())
    assert bpy.ops.livewire_remesh.remesh(target_edge_length=0.13) == {'FINISHED'}
    rem = bpy.data.objects["Sheet" + C.REMESHED_SUFFIX]
    assert [u.name for u in rem.data.uv_layers] == ["UVMap"]
    assert rem.data.uv_layers.active.name == "UVMap"
    uv, co2, corner_vertex = _corner_table(rem.data, "UVMap")
    p = co2[corner_vertex]
    # the grid's UVs are linear in position, (x + 1) / 2, (y + 1) / 2: so are the carried ones
    assert np.allclose(uv, (p[:, :2] + 1) / 2, atol=1e-4)
    attr = rem.data.color_attributes["Col"]
    assert attr.domain == 'CORNER' and attr.data_type == 'FLOAT_COLOR'
    got = np.empty(len(rem.data.loops) * 4, dtype=np.float32)
    attr.data.foreach_get("color", got)
    assert np.allclose(got.reshape(-1, 4)[:, :2], (p[:, :2] + 1) / 2, atol=1e-4)
    assert _active_color_name(rem.data) == C.COLOR_ATTRIBUTE     # the segments still shown
    assert len(rem.data.polygons) != len(grid.data.polygons)


def test_carry_data_off_writes_no_uvs():
    bpy.ops.mesh.primitive_grid_add(x_subdivisions=6, y_subdivisions=6, size=2.0)
    bpy.context.active_object.name = "Bare"
    assert bpy.ops.livewire_remesh.remesh(carry_data=False) == {'FINISHED'}
    rem = bpy.data.objects["Bare" + C.REMESHED_SUFFIX]
    assert len(rem.data.uv_layers) == 0
    assert [a.name for a in rem.data.color_attributes] == [C.COLOR_ATTRIBUTE]
