"""A result's angles below the minimum away from its input's tips, and what its border allows there.

    /usr/bin/python3 bench/border_tips.py INPUT RESULT [--min-angle DEG]

INPUT is the mesh given to blender_scripts/remesh.py, RESULT the mesh it wrote (e.g. the sweep's
``--work`` files). Lists each face of RESULT with an angle below --min-angle not at one of the
input's tips (the angles the sweep's "θmin but at tips" column takes; tips as in
dataset_sweep.input_corners(): vertices with a sector sharper than the minimum), with
what each of its corners is: at a kept input vertex (a border turn, a corner, another input
vertex) or a vertex of the result's own (on its border or inside).

At a kept border vertex the result's faces fill the wedge between its two border edges, and the
largest smallest angle they can have there is bounded by the input alone:
- one face: the angle in space between the input's two border edges there (``opening``), exact
  where the result's border neighbours lie on those edges;
- two faces: the best split of the wedge by a point of the input's faces around the vertex
  (``split``: the largest smaller angle over directions within those faces);
- three or more: at most a third of the input's angle sum there.
Where their largest (``reach``) is below the minimum, no result that keeps the vertex reaches it: a
sheet's border tip whose faces roll up has an angle sum above the minimum but opens less in space.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import dataset_sweep as ds  # noqa: E402
from dataset_sweep import C, core  # noqa: E402

SPLIT_STEPS = 2001  # directions tried per face of the wedge


def border_neighbours(F, n):
    """Per border vertex of (V, F) with exactly two border edges, its two border neighbours."""
    half = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    key = np.minimum(half[:, 0], half[:, 1]) * n + np.maximum(half[:, 0], half[:, 1])
    unique, count = np.unique(key, return_counts=True)
    nb = {}
    for k in unique[count == 1].tolist():
        a, b = divmod(k, n)
        nb.setdefault(a, []).append(b)
        nb.setdefault(b, []).append(a)
    return {v: w for v, w in nb.items() if len(w) == 2}


def reach(V, F, v, ends, angle_sum):
    """(opening, split, reach) at border vertex v of the input with border neighbours ends."""
    c = V[v]
    d1, d2 = V[ends[0]] - c, V[ends[1]] - c
    opening = float(ds._angle_deg(d1, d2))
    split = 0.0
    t = np.linspace(0, 1, SPLIT_STEPS)[:, None]
    for f in F[(F == v).any(1)]:
        u, w = (x for x in f if x != v)
        d = (1 - t) * (V[u] - c) + t * (V[w] - c)
        a1 = ds._angle_deg(np.broadcast_to(d1, d.shape), d)
        a2 = ds._angle_deg(d, np.broadcast_to(d2, d.shape))
        split = max(split, float(np.minimum(a1, a2).max()))
    return opening, split, max(opening, split, angle_sum / 3)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("input")
    ap.add_argument("result")
    ap.add_argument("--min-angle", type=float, default=C.DEFAULT_MIN_ANGLE)
    args = ap.parse_args()
    V, F = (np.asarray(x) for x in core.read_mesh(args.input))
    V, F, _ = (np.asarray(x) for x in core.split_nonmanifold_vertices(V.astype(np.float64), F.astype(np.int64)))
    V, F = V.astype(np.float64), F.astype(np.int64)
    V2, F2 = (np.asarray(x) for x in core.read_mesh(args.result))
    V2, F2 = V2.astype(np.float64), F2.astype(np.int64)
    turns, corners, tips = ds.input_corners(V, F, C.DEFAULT_CREASE_ANGLE, args.min_angle)
    diagonal = np.linalg.norm(V.max(0) - V.min(0))
    angles_in = ds.corner_angles(V, F)
    sum_in = np.bincount(F.ravel(), weights=angles_in.ravel(), minlength=len(V))
    # each result vertex at an input vertex (within the sweep's SAME_POINT), else -1
    dist, at = ds.nearest_vertex(V2, V)
    at[dist > ds.SAME_POINT * diagonal] = -1
    turn_set, corner_set = set(turns.tolist()), set(corners.tolist())
    border_in = border_neighbours(F, len(V))
    border_out = border_neighbours(F2, len(V2))
    angles = ds.corner_angles(V2, F2)
    sum_out = np.bincount(F2.ravel(), weights=angles.ravel(), minlength=len(V2))
    shown = 0
    at_tip = np.isin(at, tips) & (at >= 0)
    for f in np.nonzero(((angles < args.min_angle) & ~at_tip[F2]).any(1))[0]:
        shown += 1
        print("face %d: angles %s" % (f, " ".join("%.2f" % a for a in angles[f])))
        for v, a in zip(F2[f], angles[f]):
            i = at[v]
            kind = ("kept border turn" if i in turn_set else "corner" if i in corner_set else
                    "input vertex" if i >= 0 else "own border vertex" if v in border_out else "own vertex")
            line = "  %.2f at %s (result angle sum %.1f)" % (a, kind, sum_out[v])
            if i >= 0 and i in border_in:
                opening, split, best = reach(V, F, i, border_in[i], sum_in[i])
                line += ("; input angle sum %.2f, opening %.2f, split %.2f: reach %.2f%s" %
                         (sum_in[i], opening, split, best, " (below the minimum)" if best < args.min_angle else ""))
            print(line)
    print("%d faces below %g degrees away from the input's %d tips" % (shown, args.min_angle, len(tips)))


if __name__ == "__main__":
    main()
