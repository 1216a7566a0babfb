"""Progress of Segment and Remesh on a big mesh: every progress report with its time, and the
longest time each stage sat at one number.

    blender -b --factory-startup --python bench/progress_timeline.py -- [--mesh camel]
        [--levels 1] [--limit 2.0] [--timeline]

The shared mesh is subdivided (Subdivision Surface, ``--levels``: camel at 1 level is 58,608
quads, 117,216 triangles) and gets one closed curve through 6 control vertices (the plane across
its longest axis at 75 %, as in pipeline_table.py). Segment, then Live-wire Remesh of the
segmented result, run through the operators with the progress the UI's worker gives them; each
report is recorded as (seconds, fraction, stage). A stage's gap is the time from one of its
reports to the next report: the longest one per stage is printed as a Markdown table.
"preparing" is the operator reading the mesh on the main thread before the first report;
"writing the result" ends when the operator returns (the result written into Blender, on the
main thread). Exit status 1 when a gap exceeds ``--limit`` seconds.
"""
import argparse
import os
import sys
import time

import bpy
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import livewire_remesh  # noqa: E402
from livewire_remesh import convert, core, jobs  # noqa: E402
from pipeline_table import MESH_DIR, section_controls  # noqa: E402


def args_after_dashes():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mesh", default="camel")
    p.add_argument("--levels", type=int, default=1)
    p.add_argument("--limit", type=float, default=2.0)
    p.add_argument("--timeline", action="store_true", help="print every report")
    return p.parse_args(argv)


def big_object(name, levels):
    V, F = core.read_mesh(os.path.join(MESH_DIR, name + ".off"))
    obj = convert.new_object_from_arrays(name, V, F)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    if levels:
        mod = obj.modifiers.new("Subdivision", 'SUBSURF')
        mod.levels = levels
        bpy.ops.object.modifier_apply(modifier=mod.name)
    V, F, _ = convert.mesh_to_arrays(obj)
    convert.store_curves(obj, [(section_controls(V, F), True)], V)
    return obj


class Recorder:
    """jobs.Stages with a progress that records (seconds, fraction, stage) of each report."""

    def __init__(self):
        self.events = []
        self.t0 = None
        recorder = self

        class Recording(jobs.Stages):
            def __init__(self, _progress, cancelled):
                super().__init__(recorder.progress, cancelled)
        self.stages = Recording

    def progress(self, fraction, text=None):
        self.events.append((time.perf_counter() - self.t0, float(fraction), text))
        return True

    def run(self, call):
        self.events, self.t0 = [], time.perf_counter()
        self.events.append((0.0, 0.0, "preparing"))
        result = call()
        self.events.append((time.perf_counter() - self.t0, 1.0, "done"))
        return result


def shown(fraction, stage):
    """What the status bar shows of a report: the stage and a whole percentage."""
    return stage, int(100 * fraction)


def longest_gaps(events):
    """{stage: (longest time in seconds, at fraction)} in the order the stages first report: the
    time from a report to the next one that shows something else (another percentage or
    stage), so that reports repeating one number do not count as moving; it belongs to the
    stage of the first of them."""
    gaps = {}
    start = 0
    for i in range(1, len(events)):
        if shown(*events[i][1:]) == shown(*events[start][1:]) and i < len(events) - 1:
            continue
        t0, f0, s0 = events[start]
        if s0 not in gaps or events[i][0] - t0 > gaps[s0][0]:
            gaps[s0] = (events[i][0] - t0, f0)
        start = i
    return gaps


def main():
    args = args_after_dashes()
    bpy.ops.wm.read_homefile(use_empty=True)
    livewire_remesh.register()
    obj = big_object(args.mesh, args.levels)
    rec = Recorder()
    jobs.Stages = rec.stages
    print("%s, %d subdivision level(s): %d faces (%d triangles), %d vertices"
          % (args.mesh, args.levels, len(obj.data.polygons),
             len(convert.mesh_to_arrays(obj)[1]), len(obj.data.vertices)))
    worst = 0.0
    rows = []
    for op, call in (("Segment", lambda: bpy.ops.livewire_remesh.segment()),
                     ("Remesh", lambda: bpy.ops.livewire_remesh.remesh())):
        assert rec.run(call) == {'FINISHED'}, op
        if args.timeline:
            for t, f, s in rec.events:
                print("%s %8.3f s %5.1f %% %s" % (op, t, 100 * f, s))
        fractions = [f for _, f, _ in rec.events]
        if fractions != sorted(fractions):
            print("%s: progress went backwards" % op)
            worst = float("inf")
        for stage, (gap, at) in longest_gaps(rec.events).items():
            rows.append((op, stage, gap, at))
            worst = max(worst, gap)
        rows.append((op, "total", rec.events[-1][0], 1.0))
    print("\n| Operator | Stage | longest gap (s) | at |")
    print("|---|---|---|---|")
    for op, stage, gap, at in rows:
        print("| %s | %s | %.2f | %s |" % (op, stage, gap, "" if stage == "total"
                                           else "%.0f %%" % (100 * at)))
    livewire_remesh.unregister()
    if worst > args.limit:
        print("a stage sat still for %.2f s (limit %.2f s)" % (worst, args.limit))
        sys.exit(1)


if __name__ == "__main__":
    try:
        main()
    except SystemExit:
        raise
    except BaseException:
        import traceback
        traceback.print_exc()
        sys.exit(2)
