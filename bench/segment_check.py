"""Issue #5's rule for refine on a family of section curves.

    /usr/bin/python3 bench/segment_check.py [-v] [--all] [MESH ...]

For each mesh (default: every shared mesh) and curve (default: the bench curve of
pipeline_table.py, the plane across the longest bounding-box axis at 75 %; with --all the planes
at 25, 50 and 75 % across each of the three axes), traced closed through 6 control vertices and
segmented with method="refine": the triangles of the result that touch the new boundary (an edge
whose two faces carry different labels), have an angle below 20 degrees and are not input
triangles (same three unmoved input vertices), with the Table 1 differences to the input.
-v lists each such triangle: per corner B/o (on the boundary or not), i/n (an unmoved input vertex
or not), its angle and, for an input vertex, the smallest input angle around it.
"""
import argparse
import os
import sys
from collections import defaultdict

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from livewire_remesh import core  # noqa: E402
from pipeline_table import MESH_DIR, section_controls  # noqa: E402

MIN_ANGLE = 20.0


def new_small_boundary_triangles(V, F, Vs, Fs, Ls):
    """Indices of the faces of (Vs, Fs) that break the rule, and per input vertex its smallest angle."""
    faces_of_edge = defaultdict(list)
    for fi, f in enumerate(Fs):
        for i in range(3):
            faces_of_edge[tuple(sorted((f[i], f[(i + 1) % 3])))].append(fi)
    on_boundary = set()
    for edge, faces in faces_of_edge.items():
        if len(faces) == 2 and Ls[faces[0]] != Ls[faces[1]]:
            on_boundary.update(edge)
    angles = core.face_min_angles(Vs, Fs).ravel()
    input_angles = core.face_min_angles(V, F).ravel()
    input_vertex = {tuple(p): i for i, p in enumerate(V)}
    input_faces = set(frozenset(f.tolist()) for f in F)
    ring = defaultdict(lambda: 180.0)
    for fi, f in enumerate(F):
        for v in f:
            ring[v] = min(ring[v], input_angles[fi])
    bad = []
    for fi, f in enumerate(Fs):
        if angles[fi] >= MIN_ANGLE or not any(v in on_boundary for v in f):
            continue
        ids = [input_vertex.get(tuple(Vs[v]), -1) for v in f]
        if min(ids) >= 0 and frozenset(ids) in input_faces:
            continue
        bad.append((fi, ids))
    return bad, on_boundary, ring


def describe(Vs, f, ids, on_boundary, ring):
    corners = []
    for i in range(3):
        u, w = Vs[f[(i + 1) % 3]] - Vs[f[i]], Vs[f[(i + 2) % 3]] - Vs[f[i]]
        angle = np.degrees(np.arccos(np.clip(u @ w / np.linalg.norm(u) / np.linalg.norm(w), -1, 1)))
        corners.append("%s%s %.1f%s" % ("B" if f[i] in on_boundary else "o", "i" if ids[i] >= 0 else "n", angle,
                                        " (input ring %.1f)" % ring[ids[i]] if ids[i] >= 0 else ""))
    return ", ".join(corners)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("meshes", nargs="*")
    parser.add_argument("-v", action="store_true", help="list each triangle")
    parser.add_argument("--all", action="store_true", help="9 planes per mesh instead of the bench curve")
    args = parser.parse_args()
    names = args.meshes or sorted(os.path.splitext(n)[0] for n in os.listdir(MESH_DIR) if n.endswith(".off"))
    planes = [(f, a) for a in (0, 1, 2) for f in (0.25, 0.5, 0.75)] if args.all else [(0.75, None)]
    print("| Model | plane | new <20° at boundary | added vertices | ΔQ_avg | Δθ<30° | Δregular | segments (cut) |")
    print("|---|---|---|---|---|---|---|---|")
    for name in names:
        V, F = core.read_mesh(os.path.join(MESH_DIR, name + ".off"))
        lw = core.LiveWire(V, F)
        q0 = core.quality(V, F)
        for fraction, axis in planes:
            curve = lw.trace(section_controls(V, F, fraction=fraction, axis=axis), closed=True)
            Vs, Fs, Ls = core.segment(V, F, [curve])
            cut_segments = len(set(core.segment(V, F, [curve], method="cut")[2]))
            q = core.quality(Vs, Fs)
            bad, on_boundary, ring = new_small_boundary_triangles(V, F, Vs, Fs, Ls)
            plane = "%d %% of %s" % (100 * fraction, "longest" if axis is None else "xyz"[axis])
            print("| %s | %s | %d | %+d (%.2f %%) | %+.4f | %+.2f | %+.2f | %d (%d) |" % (
                name, plane, len(bad), len(Vs) - len(V), 100 * (len(Vs) - len(V)) / len(V),
                q["q_avg"] - q0["q_avg"], q["small_angle_percent"] - q0["small_angle_percent"],
                q["regular_percent"] - q0["regular_percent"], len(set(Ls)), cut_segments))
            if args.v:
                for fi, ids in bad:
                    print("    face %d: %s" % (fi, describe(Vs, Fs[fi], ids, on_boundary, ring)))


if __name__ == "__main__":
    main()
