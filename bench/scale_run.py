"""Scale run: lion-head subdivided 0-3 times (17k to 1.07M faces) through the whole pipeline.

    /usr/bin/python3 bench/scale_run.py [--times N ...] [--threads T]

Each size runs in its own process, so one size's memory does not count for the next. For each
stage: wall and CPU seconds, and the stage's own peak resident memory (the kernel's high-water
mark, reset before the stage through /proc/self/clear_refs). Prints one markdown table per size
and a table of how time and memory grow per face (ratios between consecutive sizes).
"""

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.environ.get("LWR_ADDON_DIR", os.path.join(ROOT, "addon")))
from livewire_remesh import core  # noqa: E402

MESH = os.path.join(ROOT, "..", "shared", "data", "meshes", "lion-head.off")
REMESH = "remesh (uniform, target = input vertex count, 10 iterations)"
SMALL_ANGLES = "remove_small_angles (30 deg + quality pass, against the subdivided input)"
PIPELINE = ("segment (refine)", REMESH, SMALL_ANGLES)  # the pipeline's stages (the 40 s target)


def status_mb(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1]) / 1024.0  # kB
    raise RuntimeError(f"no {key} in /proc/self/status")


def reset_peak():
    """Resets the high-water mark of the resident set (VmHWM) to the current size (Linux >= 4.0)."""
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")


def ear_controls(V):
    """Five control vertices on a ring around the base of the left ear (plane y = 0.40)."""
    centre, r = np.array([-0.308, 0.40, 0.114]), 0.05
    ring = [centre + r * np.array([np.cos(a), 0, np.sin(a)]) for a in np.linspace(0, 2 * np.pi, 5, endpoint=False)]
    return [int(np.argmin(np.einsum("ij,ij->i", V - p, V - p))) for p in ring]


def run_one(times):
    """The stages of one size; returns their rows (name, wall s, CPU s, peak MB, detail)."""
    rows = []
    base = status_mb("VmRSS")  # the interpreter, numpy and the module

    def stage(name, fn, detail=lambda r: ""):
        reset_peak()
        t0, c0 = time.perf_counter(), time.process_time()
        result = fn()
        rows.append((name, time.perf_counter() - t0, time.process_time() - c0, status_mb("VmHWM"), detail(result)))
        print(f"x{times} {name}: {rows[-1][1]:.2f} s, CPU {rows[-1][2]:.2f} s, peak {rows[-1][3]:.0f} MB "
              f"{rows[-1][4]}", file=sys.stderr, flush=True)
        return result

    V, F = core.read_mesh(MESH)
    V, F = stage(f"subdivide x{times}", lambda: core.subdivide(V, F, times) if times else (V, F),
                 lambda r: f"{len(r[0])} vertices, {len(r[1])} faces")
    lw = stage("LiveWire build", lambda: core.LiveWire(V, F))
    controls = ear_controls(V)
    curve = stage("trace (closed, 5 controls)", lambda: lw.trace(controls, closed=True),
                  lambda c: f"{len(c)} points, length {c.length:.3f}")
    del lw
    V2, F2, labels, rep = stage(PIPELINE[0], lambda: core.segment(V, F, [curve], return_report=True),
                                lambda r: f"{r[3]['segments']} segments, {r[3]['added_vertices']} added vertices")
    V3, F3, L3 = stage(REMESH, lambda: core.remesh(V2, F2, labels, target_vertices=len(V)),
                       lambda r: f"{len(r[0])} vertices")
    del V2, F2, labels
    V4, F4, L4, angles = stage(SMALL_ANGLES, lambda: core.remove_small_angles(V3, F3, L3, reference=(V, F)),
                               lambda r: f"bad {r[3]['bad_before']} -> {r[3]['bad_after']}")
    del V3, F3, L3
    stage("quality + hausdorff_percent", lambda: (core.quality(V4, F4), core.hausdorff_percent(V, F, V4, F4)),
          lambda r: f"angle_min {r[0]['angle_min']:.2f}, Hausdorff {r[1]:.3f}%")
    return {"faces": len(F), "rows": rows, "base": base}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--times", type=int, nargs="+", default=[0, 1, 2, 3],
                        help="midpoint subdivisions of lion-head, one size each")
    parser.add_argument("--threads", type=int, default=0, help="core threads (0: every core)")
    parser.add_argument("--one", type=int, help=argparse.SUPPRESS)  # a child: one size, JSON out
    args = parser.parse_args()
    core.set_threads(args.threads)
    if args.one is not None:
        json.dump(run_one(args.one), sys.stdout)
        return

    results = []
    for times in args.times:
        out = subprocess.run([sys.executable, os.path.abspath(__file__), "--one", str(times),
                              "--threads", str(args.threads)], check=True, stdout=subprocess.PIPE, text=True)
        results.append(json.loads(out.stdout))

    names = [r[0] for r in results[0]["rows"]][1:]  # the subdivision is the input, not a stage
    print("| stage | " + " | ".join(f"{r['faces']} faces: s (CPU s), MB" for r in results) + " |")
    print("|---|" + "---:|" * len(results))
    for i, name in enumerate(names, 1):
        cells = [f"{r['rows'][i][1]:.2f} ({r['rows'][i][2]:.2f}), {r['rows'][i][3]:.0f}" for r in results]
        print(f"| {name} | " + " | ".join(cells) + " |")
    for label, pick in (("pipeline (segment + both phases)", lambda n: n in PIPELINE), ("every stage", lambda n: True)):
        cells = []
        for r in results:
            rows = [row for row in r["rows"][1:] if pick(row[0])]
            cells.append(f"**{sum(x[1] for x in rows):.2f} ({sum(x[2] for x in rows):.2f}), "
                         f"{max(x[3] for x in rows):.0f}**")
        print(f"| **{label}** | " + " | ".join(cells) + " |")
    print()
    print("Per million faces: CPU seconds, and the peak above the interpreter's own resident set (MB)")
    print()
    print("| stage | " + " | ".join(f"{r['faces']}" for r in results) + " |")
    print("|---|" + "---:|" * len(results))
    for i, name in enumerate(names, 1):
        cells = [f"{r['rows'][i][2] / r['faces'] * 1e6:.1f} s, {(r['rows'][i][3] - r['base']) / r['faces'] * 1e6:.0f} MB"
                 for r in results]
        print(f"| {name} | " + " | ".join(cells) + " |")
    print()
    print(", ".join(f"{r['faces']} faces: interpreter {r['base']:.0f} MB" for r in results))
    for r in results:
        print(f"{r['faces']} faces: " + "; ".join(f"{row[0]}: {row[4]}" for row in r["rows"] if row[4]))


if __name__ == "__main__":
    main()
