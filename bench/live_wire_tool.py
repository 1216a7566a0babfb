"""The live-wire tool's main-thread work per event on big meshes, as the tool does it
(draw_tool.py, live_drawing.py):
- tool start: what the invoke handler does, reading the mesh object's triangles
  (convert.mesh_triangles) and starting the worker; the worker then checks the arrays and builds
  the LiveWire and the RayCaster (draw_tool.prepare), timed apart;
- a mouse move: the native ray cast (core.RayCaster), the hit triangle's nearest corner,
  path_to() from the seed and the polyline's line-list array;
- a click: Drawing.add() on the main thread, then seed() in the worker thread (the GIL
  released).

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


def ms(seconds):
    return 1000.0 * seconds


def run(faces, moves, clicks):
    V0, F0 = bumpy_torus(faces)
    obj = convert.new_object_from_arrays("bench torus", V0, F0)

    # Tool start on the main thread: read the object's triangles, start the worker (three
    # starts; the medians).
    start_main, prepare_worker = [], []
    for _ in range(3):
        t = time.perf_counter()
        V, F = convert.mesh_triangles(obj)
        job = jobs.BackgroundJob(lambda progress: draw_tool.prepare(V, F, obj.name, progress),
                                 name="bench prepare").start()
        start_main.append(time.perf_counter() - t)
        job.wait()
        prepare_worker.append(time.perf_counter() - t)
        if job.error is not None:
            raise job.error
    start_main, prepare_worker = np.median(start_main), np.median(prepare_worker)
    prepared = job.result
    t = time.perf_counter()
    type(prepared.caster)(V, F)      # the RayCaster's share of the preparation, alone
    build_caster = time.perf_counter() - t
    lw, caster = prepared.lw, prepared.caster

    rng = np.random.default_rng(1)
    s = live_drawing.Drawing(lw, V)
    click_main, click_seed = [], []
    for v in rng.choice(len(V), clicks, replace=False):
        t = time.perf_counter()
        s.add(int(v))
        click_main.append(time.perf_counter() - t)
        s.worker.wait_idle(600)
        click_seed.append(time.perf_counter() - t)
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
    return {"faces": len(F), "start_main": start_main, "prepare": prepare_worker,
            "build_caster": build_caster,
            "move_median": float(np.median(move)), "move_p95": float(np.percentile(move, 95)),
            "move_max": float(move.max()), "click_main": float(np.median(click_main)),
            "click_seed": float(np.median(click_seed)), "seed_max": float(max(click_seed))}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--faces", type=int, nargs="+", default=[10000, 100000, 1000000])
    parser.add_argument("--moves", type=int, default=200)
    parser.add_argument("--clicks", type=int, default=5)
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    a = parser.parse_args(argv)
    print("| faces | start, main thread ms | prepare, worker s | RayCaster build s "
          "| move median ms | move p95 ms | move max ms | click, main thread ms "
          "| seed, worker median ms | seed max ms |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for faces in a.faces:
        r = run(faces, a.moves, a.clicks)
        print("| %d | %.1f | %.2f | %.2f | %.3f | %.3f | %.3f | %.3f | %.1f | %.1f |" % (
            r["faces"], ms(r["start_main"]), r["prepare"], r["build_caster"],
            ms(r["move_median"]), ms(r["move_p95"]), ms(r["move_max"]), ms(r["click_main"]),
            ms(r["click_seed"]), ms(r["seed_max"])), flush=True)


main()
