"""The live-wire tool's main-thread work per event on big meshes, as the tool does it
(draw_tool.py, live_drawing.py):
- tool start: what the invoke handler does (reading the positions, convert.mesh_vertices), then
  the face reads the timer ticks do one per tick (convert.face_reads: the longest tick and all of
  them), beside the one-call read of the same arrays (convert.mesh_triangles); the worker then
  makes the triangles, checks them and builds the LiveWire and the RayCaster (draw_tool.prepare),
  timed apart;
- tool start in Edit Mode: the invoke (the edit mesh's face count), then the edit mesh read in
  slices (convert.edit_mesh_reads), as many per timer tick as fit in the tool's budget
  (constants.EDIT_READ_BUDGET), beside the edit mesh's sync into the mesh in one call
  (Object.update_from_editmode, what the reads replace);
- a mouse move: the native ray cast (core.RayCaster), the hit triangle's nearest corner,
  path_to() from the seed and the polyline's line-list array;
- a click: Drawing.add() on the main thread, then seed() in the worker thread (the GIL
  released): its wall time, the process's CPU time meanwhile (every thread: the work without the
  waits of a busy machine), and the time until the live path to a vertex 10 edge rings away is
  drawable (Drawing.live_piece, asked every millisecond while the seed runs).

    blender -b --factory-startup --python bench/live_wire_tool.py -- [--faces 10000 100000 1000000]

Meshes: a bumpy torus (a grid of n x m quads split in two), so there are ridges to follow.
"""

import argparse
import os
import sys
import time

import bpy
import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "addon"))

from livewire_remesh import constants as C  # noqa: E402
from livewire_remesh import convert, draw_tool, jobs, live_drawing  # noqa: E402


def bumpy_torus(faces):
    n = max(int(round(np.sqrt(faces / 2.0 * 3.0))), 8)      # around the big circle
    m = max(int(round(faces / 2.0 / n)), 8)
    u = np.linspace(0, 2 * np.pi, n, endpoint=False)[:, None]
    v = np.linspace(0, 2 * np.pi, m, endpoint=False)[None, :]
    r = 0.35 * (1 + 0.15 * np.sin(7 * u) * np.sin(3 * v))
    x, y, z = (1 + r * np.cos(v)) * np.cos(u), (1 + r * np.cos(v)) * np.sin(u), r * np.sin(v)
    V = np.stack([x, y, z], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    a, b = i * m + j, ((i + 1) % n) * m + j
    c, d = ((i + 1) % n) * m + (j + 1) % m, i * m + (j + 1) % m
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                        np.stack([a, c, d], -1).reshape(-1, 3)]).astype(np.int32)
    return V, F


def ring_vertex(F, v, rings):
    """A vertex `rings` edge rings from v (the last one reached, breadth first)."""
    seen, front = {v}, [v]
    for _ in range(rings):
        ring = set(np.unique(F[np.isin(F, front).any(axis=1)]).tolist()) - seen
        if not ring:
            break
        seen |= ring
        front = sorted(ring)
    return front[-1]


def ms(seconds):
    return 1000.0 * seconds


def run(faces, moves, clicks, starts):
    V0, F0 = bumpy_torus(faces)
    obj = convert.new_object_from_arrays("bench torus", V0, F0)

    # Tool start on the main thread as the tool does it: the invoke, then one face read per tick;
    # the worker makes the triangles and prepares them (the medians of --starts starts).
    # Wall-clock and this thread's CPU time (time.thread_time: the work itself, without the
    # waits a busy machine adds).
    invoke, tick_max, ticks_all, ticks, one_call, prepare_worker = [], [], [], [], [], []
    invoke_cpu, tick_max_cpu = [], []
    for _ in range(starts):
        t, c = time.perf_counter(), time.thread_time()
        V = convert.mesh_vertices(obj)
        invoke.append(time.perf_counter() - t)
        invoke_cpu.append(time.thread_time() - c)
        reads, times, cpu = convert.face_reads(obj.data), [], []
        while True:
            t, c = time.perf_counter(), time.thread_time()
            try:
                next(reads)
            except StopIteration as done:
                parts = done.value
                break
            finally:
                times.append(time.perf_counter() - t)
                cpu.append(time.thread_time() - c)
        tick_max.append(max(times))
        tick_max_cpu.append(max(cpu))
        ticks_all.append(sum(times))
        ticks.append(len(times))
        t = time.perf_counter()
        job = jobs.BackgroundJob(
            lambda progress: draw_tool.prepare(V, convert.triangles_from_reads(parts), obj.name,
                                               progress), name="bench prepare").start()
        job.wait()
        prepare_worker.append(time.perf_counter() - t)
        if job.error is not None:
            raise job.error
        t = time.perf_counter()
        V1, F1 = convert.mesh_triangles(obj)
        one_call.append(time.perf_counter() - t)
        if not (np.array_equal(V1, V) and np.array_equal(F1, job.result.F)):
            raise RuntimeError("the tool's reads differ from mesh_triangles")
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode='EDIT')
    edit = [edit_start(obj, V, job.result.F) for _ in range(starts)]
    t, c = time.perf_counter(), time.thread_time()
    obj.update_from_editmode()
    edit_sync = (time.perf_counter() - t, time.thread_time() - c)
    bpy.ops.object.mode_set(mode='OBJECT')
    prepared = job.result
    V, F = prepared.V, prepared.F
    t = time.perf_counter()
    type(prepared.caster)(V, F)      # the RayCaster's share of the preparation, alone
    build_caster = time.perf_counter() - t
    lw, caster = prepared.lw, prepared.caster

    rng = np.random.default_rng(1)
    s = live_drawing.Drawing(lw, V)
    click_main, click_seed, click_cpu, click_first = [], [], [], []
    for v in rng.choice(len(V), clicks, replace=False):
        near = ring_vertex(F, int(v), 10)
        t, c = time.perf_counter(), time.process_time()
        s.add(int(v))
        click_main.append(time.perf_counter() - t)
        # The live path to a vertex 10 rings out, asked every millisecond as mouse moves ask.
        while s.live_piece(near) is None and not s.worker.idle:
            time.sleep(0.001)
        first = time.perf_counter() - t
        s.worker.wait_idle(600)
        click_seed.append(time.perf_counter() - t)
        click_cpu.append(time.process_time() - c)
        click_first.append(first if s.live_piece(near) is not None else np.nan)
        s.poll()

    # Rays from outside the torus toward points on it, as the cursor's rays hit the surface.
    targets = rng.choice(len(V), moves)
    move, drawn = [], 0
    down = np.array([0.0, 0.0, -1.0])
    for w in targets:
        p = V[w]
        origin = p + np.array([0.0, 0.0, 3.0])
        t = time.perf_counter()
        hit = caster.cast(origin, down)
        if hit is not None:
            corners = F[hit[0]]
            hover = int(corners[np.argmin(np.linalg.norm(V[corners] - p, axis=1))])
            piece = s.live_piece(hover)
            if piece is not None:
                draw_tool._segments([piece.points])
                drawn += 1
        move.append(time.perf_counter() - t)
    s.stop()
    mesh = obj.data
    bpy.data.objects.remove(obj)
    bpy.data.meshes.remove(mesh)
    move = np.array(move)
    if drawn < len(targets) // 2:
        raise RuntimeError("only %d of %d moves had a live path" % (drawn, len(targets)))
    return {"faces": len(F), "invoke": np.median(invoke), "tick_max": np.median(tick_max),
            "invoke_cpu": np.median(invoke_cpu), "tick_max_cpu": np.median(tick_max_cpu),
            "ticks_all": np.median(ticks_all), "ticks": ticks[0],
            "one_call": np.median(one_call), "edit_sync": edit_sync,
            "edit": {k: np.median([e[k] for e in edit]) for k in edit[0]},
            "prepare": np.median(prepare_worker),
            "build_caster": build_caster,
            "move_median": float(np.median(move)), "move_p95": float(np.percentile(move, 95)),
            "move_max": float(move.max()), "click_main": float(np.median(click_main)),
            "click_seed": float(np.median(click_seed)), "seed_max": float(max(click_seed)),
            "click_cpu": float(np.median(click_cpu)), "click_first": float(np.median(click_first))}


def edit_start(obj, V, F):
    """An Edit Mode start as the tool does it: the invoke, then the slices grouped into timer
    ticks by the budget (draw_tool._read); checks that the reads are Object Mode's arrays."""
    t, c = time.perf_counter(), time.thread_time()
    convert.face_count(obj)
    reads = convert.edit_mesh_reads(obj.data)
    out = {"invoke": time.perf_counter() - t, "invoke_cpu": time.thread_time() - c}
    ticks, done = [], None
    while done is None:
        t, c = time.perf_counter(), time.thread_time()
        while True:
            try:
                next(reads)
            except StopIteration as stop:
                done = stop.value
                break
            if time.perf_counter() - t >= C.EDIT_READ_BUDGET:
                break
        ticks.append((time.perf_counter() - t, time.thread_time() - c))
    if not (np.array_equal(done["V"], V) and np.array_equal(convert.triangles_from_reads(done), F)):
        raise RuntimeError("the Edit Mode reads differ from the Object Mode ones")
    wall, cpu = zip(*ticks)
    out.update(ticks=len(ticks), tick_max=max(wall), tick_max_cpu=max(cpu), ticks_all=sum(wall))
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--faces", type=int, nargs="+", default=[10000, 100000, 1000000])
    parser.add_argument("--moves", type=int, default=200)
    parser.add_argument("--clicks", type=int, default=5)
    parser.add_argument("--starts", type=int, default=5)
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    a = parser.parse_args(argv)
    print("| faces | invoke ms (CPU) | face reads: ticks | longest tick ms (CPU) | all ticks ms "
          "| one-call read ms | Edit Mode: invoke ms (CPU) | Edit Mode: ticks "
          "| Edit Mode: longest tick ms (CPU) | Edit Mode: all ticks ms "
          "| edit mesh sync in one call ms (CPU) | prepare, worker s | RayCaster build s "
          "| move median ms | move p95 ms | move max ms | click, main thread ms "
          "| seed, worker median ms | seed max ms | seed CPU ms | first live path ms |")
    print("|---:" * 21 + "|")
    for faces in a.faces:
        r = run(faces, a.moves, a.clicks, a.starts)
        e = r["edit"]
        print("| %d | %.2f (%.2f) | %d | %.2f (%.2f) | %.2f | %.1f | %.2f (%.2f) | %d "
              "| %.2f (%.2f) | %.1f | %.1f (%.1f) | %.2f | %.2f "
              "| %.3f | %.3f | %.3f | %.3f | %.1f | %.1f | %.1f | %.1f |" % (
            r["faces"], ms(r["invoke"]), ms(r["invoke_cpu"]), r["ticks"], ms(r["tick_max"]),
            ms(r["tick_max_cpu"]), ms(r["ticks_all"]), ms(r["one_call"]),
            ms(e["invoke"]), ms(e["invoke_cpu"]), e["ticks"], ms(e["tick_max"]),
            ms(e["tick_max_cpu"]), ms(e["ticks_all"]),
            ms(r["edit_sync"][0]), ms(r["edit_sync"][1]), r["prepare"], r["build_caster"],
            ms(r["move_median"]), ms(r["move_p95"]), ms(r["move_max"]), ms(r["click_main"]),
            ms(r["click_seed"]), ms(r["seed_max"]), ms(r["click_cpu"]), ms(r["click_first"])),
              flush=True)


main()
