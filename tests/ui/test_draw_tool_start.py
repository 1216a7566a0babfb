"""The live-wire tool's start on a ~100k-triangle mesh does not block Blender: the invoke handler
returns well within a frame budget (it only reads the positions; the faces are read one read per
timer tick, and the triangles, the check, the LiveWire and the RayCaster are made in a worker
thread while the header shows what is being done), no handler of the tool takes long, and the
triangles the tool made of the faces are Blender's own loop triangles. In Edit Mode the tool reads
the edit mesh itself over many ticks, each one stopping once it has spent its budget, and gets the
arrays Object Mode reads (so it reuses what the Object Mode start prepared).

    xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup --enable-event-simulate \
        --python tests/ui/test_draw_tool_start.py -- --out build/ui
"""

import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "addon"))

import bmesh  # noqa: E402
import bpy  # noqa: E402
import numpy as np  # noqa: E402

import ui_harness as H  # noqa: E402  (puts the add-on on sys.path)
import tool_reads  # noqa: E402
from livewire_remesh import constants as C, convert, draw_tool  # noqa: E402

OUT = H.args().out
# Generous bounds, so a busy machine does not fail the test; the figures are printed (and kept in
# bench/README.md).
INVOKE_BOUND = 0.100
HANDLER_BOUND = 0.100


def uv_sphere(name, u, v):
    """A UV sphere of u x v segments (quads and two fans: 2u(v - 1) triangles), alone, active."""
    size = {"radius": 1.0} if "radius" in bmesh.ops.create_uvsphere.__doc__ else {"diameter": 1.0}
    return H.bmesh_object(name, lambda bm: bmesh.ops.create_uvsphere(bm, u_segments=u, v_segments=v, **size))


def timed_start(view):
    """(seconds the invoke took, the tool) for the operator as the panel's Draw button starts it."""
    with view.override():
        start = time.perf_counter()
        result = bpy.ops.livewire_remesh.draw_curve('INVOKE_DEFAULT')
        seconds = time.perf_counter() - start
    assert result == {'RUNNING_MODAL'}, result
    return seconds, draw_tool._active[0]


def loop_triangles(mesh):
    mesh.calc_loop_triangles()
    F = np.empty(3 * len(mesh.loop_triangles), dtype=np.int32)
    mesh.loop_triangles.foreach_get("vertices", F)
    return F.reshape(-1, 3)


def check_reads(view):
    """The tool's reads give Blender's loop triangles on tris and quads (from the loops) and on
    n-gons (Blender's own fill), in Object and Edit Mode."""
    meshes = {
        "grid": lambda bm: bmesh.ops.create_grid(bm, x_segments=5, y_segments=4, size=1.0),
        "cylinder": lambda bm: bmesh.ops.create_cone(bm, cap_ends=True, segments=12,
                                                     radius1=1.0, radius2=1.0, depth=2.0)}
    for name, fill in meshes.items():
        obj = H.bmesh_object(name, fill)
        for mode in ('OBJECT', 'EDIT'):
            with view.override():
                bpy.ops.object.mode_set(mode=mode)
            V, F = tool_reads.object_mode(obj)
            assert F.dtype == np.int32 and np.array_equal(F, loop_triangles(obj.data)), name
            V1, F1 = convert.mesh_triangles(obj)
            assert np.array_equal(V, V1) and np.array_equal(F, F1), name
        with view.override():
            bpy.ops.object.mode_set(mode='OBJECT')
        mesh = obj.data
        bpy.data.objects.remove(obj)
        bpy.data.meshes.remove(mesh)


def test():
    view = H.View()
    check_reads(view)
    obj = uv_sphere("Sphere", 320, 157)
    view.front(distance=3.0)
    yield from view.key('ESC', (5, 5))       # the splash screen
    yield from H.frames(4)
    triangles = 2 * 320 * 156
    assert sum(len(p.vertices) - 2 for p in obj.data.polygons) == triangles

    # Three starts (the first prepares the mesh, the others reuse it); the bounds apply to the
    # best of them, as a busy machine may stall any one.
    invokes, worst_handlers = [], []
    for run in ("first start", "second start (prepared mesh kept)", "third start"):
        seconds, handlers = yield from start_and_use(view, obj, triangles, run)
        invokes.append(seconds)
        worst_handlers.append(max(handlers.values()) / 1000)
    assert min(invokes) < INVOKE_BOUND, "invokes took %s ms" % [round(1000 * t) for t in invokes]
    assert min(worst_handlers) < HANDLER_BOUND, "longest handlers: %s ms" % [
        round(1000 * t) for t in worst_handlers]

    # Edit Mode: the same mesh read from the edit mesh, slice by slice.
    with view.override():
        bpy.ops.object.mode_set(mode='EDIT')
    yield from H.frames(3)
    kept = draw_tool._built["last"][1]
    sync = time.perf_counter()
    obj.update_from_editmode()          # the one call the tool's reads replace
    sync = time.perf_counter() - sync
    _, handlers = yield from start_and_use(view, obj, triangles, "Edit Mode start", kept)
    check_spread(draw_tool.last_reads, obj, handlers, sync)
    with view.override():
        bpy.ops.object.mode_set(mode='OBJECT')


def start_and_use(view, obj, triangles, run, kept=None):
    """Start the tool, check what it read, pick, click, move, Esc; (invoke seconds, the longest
    handler per event type in ms). ``kept``: the preparation the start must reuse."""
    seconds, tool = timed_start(view)
    # The invoke returned before the mesh was prepared: the worker builds meanwhile.
    prepared_at_return = tool.drawing is not None
    yield from H.until(lambda: tool.drawing is not None, 120, "the tool to be ready")
    assert tool.caster.face_count == triangles and len(tool.F) == triangles
    # The tool's triangles of quads and tris (from the polygons' loops) are Blender's.
    V, F = convert.mesh_triangles(obj)       # syncs the edit mesh in Edit Mode
    assert np.array_equal(tool.F, loop_triangles(obj.data)) and np.array_equal(tool.F, F)
    assert np.array_equal(tool.V, V)
    if kept is not None:
        assert tool.caster is kept.caster, "the same arrays, so the kept preparation is reused"
    # Once ready, it picks: the vertex under the middle of the view is on the sphere.
    mid = (view.region.width // 2, view.region.height // 2)
    view.move(mid)
    yield from H.frames(3)
    assert tool.hover is not None
    yield from view.click(mid)
    yield from H.until(lambda: tool.drawing.worker.idle, 120, "the first seed")
    view.move((mid[0] + 40, mid[1] + 30))
    yield from H.frames(3)
    yield from view.key('ESC', mid)
    yield from H.until(lambda: not draw_tool._active, 30, "the tool to end")
    stats = draw_tool.last_stats
    read = time.perf_counter()
    convert.mesh_triangles(obj)         # the one-call read the tool spreads over ticks
    read = time.perf_counter() - read
    handlers = {k: 1000 * max(v) for k, v in stats.items()}
    print("live-wire tool %s on %d triangles: invoke %.1f ms (mesh_triangles in one call: "
          "%.1f ms; prepared at return: %s); longest handler per event type, ms: %s" % (
              run, triangles, 1000 * seconds, 1000 * read, prepared_at_return,
              ", ".join("%s %.1f" % kv for kv in sorted(handlers.items()))), flush=True)
    assert not prepared_at_return
    assert 'MOUSEMOVE' in stats and 'TIMER' in stats, sorted(stats)
    return seconds, handlers


def check_spread(ticks, obj, handlers, sync):
    """The Edit Mode reads ran over many timer ticks, a slice of at most EDIT_READ_SLICE
    elements at a time, each tick starting no slice once it had spent EDIT_READ_BUDGET; every
    vertex and face was read once."""
    slices = [s for tick in ticks for s in tick]
    counts = {}
    for what, count, _, _ in slices:
        assert count is not None and 0 < count <= C.EDIT_READ_SLICE, (what, count)
        counts[what] = counts.get(what, 0) + count
    assert counts == {"reading the vertices": len(obj.data.vertices),
                      "reading the faces": len(obj.data.polygons)}, counts
    assert len(ticks) > 2, [len(t) for t in ticks]
    for tick in ticks:
        before_last = sum(seconds for _, _, seconds, _ in tick[:-1])
        assert before_last < C.EDIT_READ_BUDGET, "a tick went on past its budget: %s" % tick
    wall = [1000 * sum(s[2] for s in tick) for tick in ticks]
    cpu = [1000 * sum(s[3] for s in tick) for tick in ticks]
    print("live-wire tool Edit Mode start: the reads took %d ticks (%d slices, at most %d per "
          "tick), %.1f ms in all (CPU %.1f); longest tick's reads %.1f ms (CPU: longest %.1f), "
          "longest slice %.2f ms (CPU %.2f); invoke %.1f ms, longest timer tick %.1f ms; "
          "Object.update_from_editmode in one call: %.1f ms" % (
              len(ticks), len(slices), max(len(t) for t in ticks), sum(wall), sum(cpu),
              max(wall), max(cpu), 1000 * max(s[2] for s in slices),
              1000 * max(s[3] for s in slices), handlers["invoke"],
              max(v for k, v in handlers.items() if k.startswith('TIMER')), 1000 * sync),
          flush=True)


H.run("test_draw_tool_start", test)
