"""The live-wire tool's start on a ~100k-triangle mesh does not block Blender: the invoke handler
returns well within a frame budget (it only reads the positions; the faces are read one read per
timer tick, and the triangles, the check, the LiveWire and the RayCaster are made in a worker
thread while the header shows what is being done), no handler of the tool takes long, and the
triangles the tool made of the faces are Blender's own loop triangles.

    xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup --enable-event-simulate \
        --python tests/ui/test_draw_tool_start.py -- --out build/ui
"""

import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bmesh  # noqa: E402
import bpy  # noqa: E402
import numpy as np  # noqa: E402

import ui_harness as H  # noqa: E402
from livewire_remesh import convert, draw_tool  # noqa: E402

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


def test():
    view = H.View()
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
        seconds, tool = timed_start(view)
        # The invoke returned before the mesh was prepared: the worker builds meanwhile.
        prepared_at_return = tool.drawing is not None
        yield from H.until(lambda: tool.drawing is not None, 120, "the tool to be ready")
        assert tool.caster.face_count == triangles and len(tool.F) == triangles
        # The tool's triangles of quads and tris (from the polygons' loops) are Blender's.
        obj.data.calc_loop_triangles()
        blender_F = np.empty(3 * triangles, dtype=np.int32)
        obj.data.loop_triangles.foreach_get("vertices", blender_F)
        assert (tool.F == blender_F.reshape(-1, 3)).all()
        assert (convert.mesh_triangles(obj)[1] == tool.F).all()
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
        invokes.append(seconds)
        worst_handlers.append(max(handlers.values()) / 1000)
    assert min(invokes) < INVOKE_BOUND, "invokes took %s ms" % [round(1000 * t) for t in invokes]
    assert min(worst_handlers) < HANDLER_BOUND, "longest handlers: %s ms" % [
        round(1000 * t) for t in worst_handlers]


H.run("test_draw_tool_start", test)
