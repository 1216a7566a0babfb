"""The live-wire tool's work per event on big meshes, as the tool does it (draw_tool.py,
live_drawing.py): a mouse move is a ray cast on the BVH of the mesh's triangles, the hit
triangle's nearest corner, path_to() from the seed and the polyline's line-list array; a click is
Drawing.add() on the main thread, then seed() in the worker thread (the GIL released).

    blender -b --factory-startup --python bench/live_wire_tool.py -- [--faces 10000 100000 1000000]

Meshes: a bumpy torus (a grid of n x m quads split in two), so there are ridges to follow.
"""

import argparse
import os
import sys
import time

import numpy as np
from mathutils import Vector
from mathutils.bvhtree import BVHTree

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(REPO, "addon"))

from livewire_remesh import core, draw_tool, live_drawing  # noqa: E402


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
    V, F = bumpy_torus(faces)
    t = time.perf_counter()
    lw = core.LiveWire(V, F)
    build_lw = time.perf_counter() - t
    t = time.perf_counter()
    bvh = BVHTree.FromPolygons(V.tolist(), F.tolist(), all_triangles=True)
    build_bvh = time.perf_counter() - t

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
    for w in targets:
        p = Vector(V[w])
        origin = p + Vector((0.0, 0.0, 3.0))
        t = time.perf_counter()
        _, _, face, _ = bvh.ray_cast(origin, Vector((0.0, 0.0, -1.0)))
        if face is not None:
            corners = F[face]
            hover = int(corners[np.argmin(np.linalg.norm(V[corners] - np.array(p), axis=1))])
            piece = s.live_piece(hover)
            if piece is not None:
                draw_tool._segments([piece.points])
                drawn += 1
        move.append(time.perf_counter() - t)
    s.stop()
    move = np.array(move)
    if drawn < len(targets) // 2:
        raise RuntimeError("only %d of %d moves had a live path" % (drawn, len(targets)))
    return {"faces": len(F), "vertices": len(V), "build_lw": build_lw, "build_bvh": build_bvh,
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
    print("| faces | LiveWire build s | BVH build s | move median ms | move p95 ms | move max ms "
          "| click (main thread) ms | seed (worker) median ms | seed max ms |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for faces in a.faces:
        r = run(faces, a.moves, a.clicks)
        print("| %d | %.2f | %.2f | %.3f | %.3f | %.3f | %.3f | %.1f | %.1f |" % (
            r["faces"], r["build_lw"], r["build_bvh"], ms(r["move_median"]), ms(r["move_p95"]),
            ms(r["move_max"]), ms(r["click_main"]), ms(r["click_seed"]), ms(r["seed_max"])),
            flush=True)


main()
