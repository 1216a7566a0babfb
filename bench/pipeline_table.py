"""The whole pipeline on every shared mesh, as the paper's Tables 1-3.

    /usr/bin/python3 bench/pipeline_table.py [--segment-only] [--dense] [MESH ...]

For each mesh a closed curve is drawn by one rule, the same for every mesh (no tuning per mesh):
the plane across the longest bounding-box axis at 75% of its length, the section loop nearest
that axis point, six control vertices spread along it, traced with the live-wire. Then:
- Table 1: Input / cut / refine segmentation rows;
- Tables 2 and 3: plain RAR versus ours (segment + both phases) at the input's vertex count,
  uniform and adaptive, with the Hausdorff distance to the input and the time;
- ours at min_angle = 35.
With --segment-only, only the Table 1 rows (and the live-wire line). With --dense, the Hausdorff
column samples at most DENSE_SPACING of the diagonal apart (edges a quarter of that), where the
default reads vertices, edge midpoints and about 10 points per face.
"""
import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from livewire_remesh import core  # noqa: E402
from quality_table import COLUMNS, header, row  # noqa: E402

MESH_DIR = os.path.join(ROOT, "..", "shared", "data", "meshes")
DENSE_SPACING = 0.002


def section_controls(V, F, count=6, fraction=0.75, axis=None):
    """Control vertices of a closed loop: see the module docstring (axis None: the longest)."""
    lo, hi = V.min(axis=0), V.max(axis=0)
    if axis is None:
        axis = int(np.argmax(hi - lo))
    level = lo[axis] + fraction * (hi[axis] - lo[axis])
    side = V[:, axis] > level
    # Edges crossing the plane, keyed by vertex pair; faces join the two crossings they hold.
    crossings, links = {}, []
    for f in F:
        keys = []
        for i in range(3):
            a, b = int(f[i]), int(f[(i + 1) % 3])
            if side[a] != side[b]:
                keys.append((min(a, b), max(a, b)))
        if len(keys) == 2:
            for k in keys:
                crossings.setdefault(k, len(crossings))
            links.append((crossings[keys[0]], crossings[keys[1]]))
    if not crossings:
        raise ValueError("the plane misses the mesh")
    keys = list(crossings)
    point = np.array([(V[a] + V[b]) / 2 for a, b in keys])
    adjacency = [[] for _ in keys]
    for i, j in links:
        adjacency[i].append(j)
        adjacency[j].append(i)
    centre = (lo + hi) / 2
    centre[axis] = level
    start = int(np.argmin(((point - centre) ** 2).sum(axis=1)))
    loop, previous, current = [start], -1, start
    while True:  # walk the loop through the faces it crosses
        nxt = [j for j in adjacency[current] if j != previous]
        if not nxt or nxt[0] == start or len(loop) > len(keys):
            break
        previous, current = current, nxt[0]
        loop.append(current)
    picks = [loop[int(i * len(loop) / count)] for i in range(count)]
    controls = []
    for p in picks:
        a, b = keys[p]
        v = a if abs(V[a, axis] - level) < abs(V[b, axis] - level) else b
        if v not in controls:
            controls.append(v)
    return controls


def timed(fn, *args, **kwargs):
    t = time.perf_counter()
    result = fn(*args, **kwargs)
    return result, time.perf_counter() - t


def main():
    args = sys.argv[1:]
    segment_only, dense = "--segment-only" in args, "--dense" in args
    names = [a for a in args if a not in ("--segment-only", "--dense")] or sorted(
        n for n in os.listdir(MESH_DIR) if n.endswith(".off"))
    print(header(extra=("Hausdorff %" + (" (dense)" if dense else ""), "seconds")))
    for name in names:
        V, F = core.read_mesh(os.path.join(MESH_DIR, name))
        model = os.path.splitext(name)[0]
        n = len(V)

        def hausdorff(V2, F2):
            return core.hausdorff_percent(V, F, V2, F2, spacing=DENSE_SPACING if dense else 0.0)

        def line(method, q, hausdorff=None, seconds=None):
            h = "" if hausdorff is None else "%.3f" % hausdorff
            s = "" if seconds is None else "%.2f" % seconds
            print(row((model, method), q) + " %s | %s |" % (h, s))

        line("Input", core.quality(V, F))
        lw, t_build = timed(core.LiveWire, V, F)
        curve, t_trace = timed(lw.trace, section_controls(V, F), closed=True)
        segmented = {}
        for method in ("cut", "refine"):
            (Vs, Fs, Ls), t = timed(core.segment, V, F, [curve], method=method)
            segmented[method] = (Vs, Fs, Ls)
            line("segment %s (%d segments)" % (method, len(set(Ls))), core.quality(Vs, Fs),
                 hausdorff(Vs, Fs), t)
        Vs, Fs, Ls = segmented["refine"]
        for mode in () if segment_only else ("uniform", "adaptive"):
            target = dict(target_vertices=n) if mode == "uniform" else {}
            (Vr, Fr, _), t = timed(core.remesh, V, F, mode=mode, **target)
            line("RAR %s" % mode, core.quality(Vr, Fr), hausdorff(Vr, Fr), t)
            for min_angle in (30.0, 35.0):
                (Vo, Fo, Lo, report), t = timed(core.segment_remesh, Vs, Fs, Ls, mode=mode,
                                                min_angle=min_angle, reference=(V, F),
                                                return_report=True, **target)
                left = report["small_angles"]["bad_after"]
                wide = report["small_angles"]["wide_after"]
                label = "ours %s %g°%s%s" % (mode, min_angle, " (%d bad left)" % left if left else "",
                                             " (%d wide left)" % wide if wide else "")
                line(label, core.quality(Vo, Fo), hausdorff(Vo, Fo), t)
        print("| %s | live-wire build %.2f s, trace %.3f s, %d curve points |%s" % (
            model, t_build, t_trace, len(curve), " |" * (len(COLUMNS) + 2)))


if __name__ == "__main__":
    main()
