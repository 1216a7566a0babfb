"""Scale run: lion-head subdivided three times (about 1.07M faces) through the whole pipeline.

Run from anywhere with /usr/bin/python3 bench/scale_run.py [--times N]. Prints a markdown table with
the wall time of each stage and the process's peak resident memory after it (ru_maxrss).
"""

import argparse
import os
import resource
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.environ.get("LWR_ADDON_DIR", os.path.join(ROOT, "addon")))
from livewire_remesh import core  # noqa: E402

MESH = os.path.join(ROOT, "..", "shared", "data", "meshes", "lion-head.off")


def peak_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux


def ear_controls(V):
    """Five control vertices on a ring around the base of the left ear (plane y = 0.40)."""
    centre, r = np.array([-0.308, 0.40, 0.114]), 0.05
    ring = [centre + r * np.array([np.cos(a), 0, np.sin(a)]) for a in np.linspace(0, 2 * np.pi, 5, endpoint=False)]
    return [int(np.argmin(np.einsum("ij,ij->i", V - p, V - p))) for p in ring]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--times", type=int, default=3, help="midpoint subdivisions of lion-head")
    args = parser.parse_args()
    rows = []

    def stage(name, fn, detail=lambda r: ""):
        t0 = time.perf_counter()
        result = fn()
        rows.append((name, time.perf_counter() - t0, peak_mb(), detail(result)))
        print(f"{name}: {rows[-1][1]:.2f} s, peak {rows[-1][2]:.0f} MB {rows[-1][3]}", file=sys.stderr, flush=True)
        return result

    V, F = stage("read_mesh", lambda: core.read_mesh(MESH), lambda r: f"{len(r[1])} faces")
    V, F = stage(f"subdivide x{args.times}", lambda: core.subdivide(V, F, args.times),
                 lambda r: f"{len(r[0])} vertices, {len(r[1])} faces")
    lw = stage("LiveWire build", lambda: core.LiveWire(V, F))
    controls = ear_controls(V)
    curve = stage("trace (closed, 5 controls)", lambda: lw.trace(controls, closed=True),
                  lambda c: f"{len(c)} points, length {c.length:.3f}")
    del lw
    V2, F2, labels, rep = stage("segment (refine)", lambda: core.segment(V, F, [curve], return_report=True),
                                lambda r: f"{r[3]['segments']} segments, {r[3]['added_vertices']} added vertices, "
                                          f"{r[3]['gaps']} gaps")
    V3, F3, L3 = stage("remesh (uniform, target = input vertex count, 10 iterations)",
                       lambda: core.remesh(V2, F2, labels, target_vertices=len(V)),
                       lambda r: f"{len(r[0])} vertices, {len(np.unique(r[2]))} labels")
    V4, F4, L4, angles = stage("remove_small_angles (30 deg, against the subdivided input)",
                               lambda: core.remove_small_angles(V3, F3, L3, reference=(V, F)),
                               lambda r: f"bad {r[3]['bad_before']} -> {r[3]['bad_after']}, "
                                         f"min angle {r[3]['min_angle_after']:.2f}")
    q = stage("quality + hausdorff_percent", lambda: (core.quality(V4, F4), core.hausdorff_percent(V, F, V4, F4)),
              lambda r: f"q_avg {r[0]['q_avg']:.3f}, angle_min {r[0]['angle_min']:.2f}, Hausdorff {r[1]:.3f}%")
    del q

    print(f"| stage | seconds | peak memory after (MB) | result |")
    print(f"|---|---:|---:|---|")
    for name, seconds, mb, detail in rows:
        print(f"| {name} | {seconds:.2f} | {mb:.0f} | {detail} |")
    print(f"| **total** | **{sum(r[1] for r in rows):.2f}** | **{peak_mb():.0f}** | |")


if __name__ == "__main__":
    main()
