"""Batch live-wire segmentation + remeshing inside Blender.

    blender -b --factory-startup --python blender_scripts/remesh.py -- [INPUT] [--curves C.json]
        [--mode uniform|adaptive] [--target-vertices N | --edge-length L] [--min-angle DEG]
        [--segmentation refine|cut] [--output OUT.obj|.ply|.blend] [--report R.json]
        [--output-dir DIR]

INPUT: .off (core.read_mesh), .obj/.ply/.stl (Blender's importers, axes kept as in the file) or a
.blend whose mesh object carries live-wire curves. Without INPUT: Blender's Suzanne, subdivided and
triangulated, with a closed curve around the base of her left ear.

Writes the remeshed result (default ``<output-dir>/<stem>_remeshed.blend``: input, segmented and
remeshed objects with their ``segment``/``small_angle`` attributes) and a JSON report (default
``<output-dir>/<stem>_report.json``), each through a temporary file renamed at the end.
The report holds the quality of the input, segmented and remeshed meshes (core.quality), the
Hausdorff distance, ``bound`` (pipeline.bound_check: the error bound, the measured distance and
whether it was met; ``bound_met`` repeats the last, and a WARNING line naming both figures says
when it was missed), the segment count, the seconds per stage, core.remesh's own report and
``remeshed_bad_angles``: the triangles still below --min-angle, and ``remeshed_degenerate_faces``:
the triangles without area (core.check_mesh; each a WARNING line when non-zero).
Exit codes: 0 = done; 1 = bad input, a failed stage or a missing native build (one line on
stderr); 2 = bad arguments (argparse's, or the core's check of an option, named as on the
command line).
"""

import argparse
import json
import os
import sys
import tempfile
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "addon"))

import bpy  # noqa: E402
import bmesh  # noqa: E402
import numpy as np  # noqa: E402

import livewire_remesh  # noqa: E402
from livewire_remesh import constants as C  # noqa: E402
from livewire_remesh import jobs, pipeline  # noqa: E402

EXIT_OK, EXIT_ERROR, EXIT_USAGE = 0, 1, 2
MESH_SUFFIXES = (".off", ".obj", ".ply", ".stl")


class UserError(Exception):
    """Bad input or a failed stage: reported on one line, exit 1."""


def parse_args(argv):
    p = argparse.ArgumentParser(prog="remesh.py", description=__doc__.split("\n\n")[0])
    p.add_argument("input", nargs="?", help=".off/.obj/.ply/.stl/.blend (default: Suzanne demo)")
    p.add_argument("--curves", help='JSON {"curves": [{"vertices": [i, j, ...], "closed": true}]}')
    p.add_argument("--mode", choices=C.REMESH_MODES, default=C.REMESH_MODES[0])
    size = p.add_mutually_exclusive_group()
    size.add_argument("--target-vertices", type=int)
    size.add_argument("--edge-length", type=float)
    p.add_argument("--min-angle", type=float, default=C.DEFAULT_MIN_ANGLE)
    p.add_argument("--max-angle", type=float, default=C.DEFAULT_MAX_ANGLE,
                   help="wider angles are repaired too (180 = off)")
    p.add_argument("--crease-angle", type=float, default=C.DEFAULT_CREASE_ANGLE,
                   help="edges bending more are kept by the segment remeshing (0 = none)")
    p.add_argument("--max-error", type=float,
                   help="largest distance from the input (default %s%%%% of the bounding-box "
                        "diagonal; inf = no bound)" % format(C.DEFAULT_MAX_ERROR_PERCENT, "g"))
    p.add_argument("--segmentation", choices=C.SEGMENT_METHODS, default=C.SEGMENT_METHODS[0])
    p.add_argument("--output", help="result mesh: .obj, .ply (core.write_mesh) or .blend")
    p.add_argument("--report", help="JSON report path")
    p.add_argument("--output-dir", default="out")
    p.add_argument("--threads", type=int, default=0,
                   help="threads the native core uses (default 0: every core); the result is "
                        "the same for every count")
    return p.parse_args(argv)


class OptionError(Exception):
    """An option the core refuses: reported on one line naming the command-line option, exit 2."""


# The core names an option by its field (core.RemeshOptions, core.SmallAngleOptions,
# core.set_threads); the script's message names the command-line option instead.
OPTION_OF_FIELD = {
    "RemeshOptions.target_edge_length": "--edge-length",
    "RemeshOptions.target_vertices": "--target-vertices",
    "RemeshOptions.feature_angle_deg": "--crease-angle",
    "RemeshOptions.max_error": "--max-error",
    "SmallAngleOptions.min_angle_deg": "--min-angle",
    "SmallAngleOptions.max_angle_deg": "--max-angle",
    "SmallAngleOptions.max_error": "--max-error",
    "threads": "--threads",
}


def checked_options(args):
    """(pipeline.RemeshParams, threads) of ``args``, checked by the core (its validate() and
    set_threads hold the one copy of each rule); OptionError with the core's message."""
    params = pipeline.RemeshParams(
        mode=args.mode, target_edge_length=args.edge_length, target_vertices=args.target_vertices,
        min_angle=args.min_angle, max_angle=args.max_angle, feature_angle=args.crease_angle,
        max_error=args.max_error)
    try:
        params.check()
        threads = pipeline.set_threads(args.threads)
    except ValueError as exc:
        message = str(exc)
        field = message.split(" ", 1)[0]
        if field in OPTION_OF_FIELD:
            message = OPTION_OF_FIELD[field] + message[len(field):]
        raise OptionError(message)
    return params, threads


# ---- input ------------------------------------------------------------------------------------


def _reset_scene():
    bpy.ops.wm.read_homefile(use_empty=True)


def _op_exists(module, name):
    try:
        getattr(getattr(bpy.ops, module), name).get_rna_type()
        return True
    except (AttributeError, KeyError):
        return False


def _import_with_blender(path):
    """Import .obj/.ply/.stl keeping the file's axes; returns the single mesh object."""
    suffix = os.path.splitext(path)[1].lower()
    candidates = {
        ".obj": [("wm", "obj_import", dict(forward_axis='Y', up_axis='Z')),
                 ("import_scene", "obj", dict(axis_forward='Y', axis_up='Z', use_split_objects=False,
                                              use_split_groups=False))],
        ".ply": [("wm", "ply_import", dict(forward_axis='Y', up_axis='Z')),
                 ("import_mesh", "ply", {})],
        ".stl": [("wm", "stl_import", dict(forward_axis='Y', up_axis='Z')),
                 ("import_mesh", "stl", dict(axis_forward='Y', axis_up='Z'))],
    }[suffix]
    before = set(bpy.data.objects)
    for module, name, kwargs in candidates:
        if _op_exists(module, name):
            try:
                getattr(getattr(bpy.ops, module), name)(filepath=path, **kwargs)
            except RuntimeError as exc:
                raise UserError("Blender could not import %s: %s" % (path, str(exc).strip()))
            break
    else:
        raise UserError("this Blender has no %s importer" % suffix)
    meshes = [o for o in bpy.data.objects if o not in before and o.type == 'MESH']
    if len(meshes) != 1:
        raise UserError("%s holds %d mesh objects; expected exactly one" % (path, len(meshes)))
    return meshes[0]


def _object_arrays(obj):
    from livewire_remesh import convert
    return convert.mesh_to_arrays(obj)


def load_input(args):
    """(name, V, F, curves, labels, source_object_or_None)."""
    if args.input is None:
        return demo_suzanne()
    path = args.input
    if not os.path.isfile(path):
        raise UserError("input file not found: %s" % path)
    stem = os.path.splitext(os.path.basename(path))[0]
    suffix = os.path.splitext(path)[1].lower()
    if suffix == ".off":
        from livewire_remesh import core
        try:
            V, F = core.read_mesh(path)
        except (ValueError, OSError, RuntimeError) as exc:
            raise UserError("cannot read %s: %s" % (path, exc))
        V, F = pipeline.as_arrays(V, F)
        _reset_scene()
        from livewire_remesh import convert
        obj = convert.new_object_from_arrays(stem, V, F)
        return stem, V, F, [], None, obj
    if suffix in (".obj", ".ply", ".stl"):
        _reset_scene()
        obj = _import_with_blender(os.path.abspath(path))
        V, F, _ = _object_arrays(obj)
        return stem, V, F, [], None, obj
    if suffix == ".blend":
        try:
            bpy.ops.wm.open_mainfile(filepath=os.path.abspath(path))
        except RuntimeError as exc:
            raise UserError("cannot open %s: %s" % (path, str(exc).strip()))
        from livewire_remesh import convert, validate
        meshes = [o for o in bpy.context.scene.objects if o.type == 'MESH']
        with_curves = [o for o in meshes if len(o.livewire_remesh.curves)]
        pick = with_curves or meshes
        if not pick:
            raise UserError("%s has no mesh object" % path)
        obj = pick[0]
        V, F, tri_to_poly = _object_arrays(obj)
        try:
            curves = validate.curves(obj, V)
        except validate.ValidationError as exc:
            raise UserError(str(exc))
        labels = convert.read_triangle_labels(obj, tri_to_poly)
        return obj.name, V, F, curves, labels, obj
    raise UserError("unsupported input type %r (use %s or .blend)"
                    % (suffix, "/".join(MESH_SUFFIXES)))


def demo_suzanne():
    """Suzanne without her eyes, subdivided twice, triangulated, and a closed curve around the
    base of the ear on the +x side: the vertices nearest a plane x = c cutting the ear only,
    ordered by angle around their centre."""
    _reset_scene()
    bpy.ops.mesh.primitive_monkey_add()
    obj = bpy.context.active_object
    obj.name = "Suzanne"
    bm = bmesh.new()
    bm.from_mesh(obj.data)
    # Keep the head only: the eyes are separate parts (loose parts are rejected).
    bm.verts.ensure_lookup_table()
    start = min(bm.verts, key=lambda v: v.co.z)   # the chin belongs to the head
    head, todo = {start}, [start]
    while todo:   # flood fill over edges from the chin
        for e in todo.pop().link_edges:
            for w in e.verts:
                if w not in head:
                    head.add(w)
                    todo.append(w)
    bmesh.ops.delete(bm, geom=[v for v in bm.verts if v not in head], context='VERTS')
    bm.to_mesh(obj.data)
    bm.free()
    mod = obj.modifiers.new("subdiv", 'SUBSURF')
    mod.levels = 2
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = bpy.data.meshes.new_from_object(obj.evaluated_get(depsgraph))
    obj.modifiers.remove(mod)
    old, obj.data = obj.data, mesh
    bpy.data.meshes.remove(old)
    bm = bmesh.new()
    bm.from_mesh(obj.data)
    bmesh.ops.triangulate(bm, faces=bm.faces[:])
    bm.to_mesh(obj.data)
    bm.free()
    V, F, _ = _object_arrays(obj)
    curves = [(ear_ring(V, F), True)]
    return obj.name, V, F, curves, None, obj


def ear_ring(V, F, fraction=0.8, count=6):
    """Control vertices (ordered, closed loop) of the ring where the plane x = fraction * max x
    crosses the ear: the nearer end of every edge crossing the plane, ordered by angle around
    the ring's centre in the (y, z) plane, thinned to ``count`` vertices."""
    c = fraction * V[:, 0].max()
    edges = F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    da, db = V[edges[:, 0], 0] - c, V[edges[:, 1], 0] - c
    crossing = edges[da * db < 0]
    near = np.where(np.abs(V[crossing[:, 0], 0] - c) <= np.abs(V[crossing[:, 1], 0] - c),
                    crossing[:, 0], crossing[:, 1])
    ring = np.unique(near)
    if len(ring) < 3:
        raise UserError("demo: the plane x = %.3f does not cut the ear" % c)
    # Order by walking to the nearest unvisited ring vertex (the ear's section is thin, so an
    # angular order around the centre zigzags between its two sides).
    P = V[ring]
    order, left = [0], set(range(1, len(ring)))
    while left:
        last = P[order[-1]]
        nxt = min(left, key=lambda j: float(((P[j] - last) ** 2).sum()))
        order.append(nxt)
        left.discard(nxt)
    ring = ring[order]
    step = max(1, len(ring) // count)
    return [int(i) for i in ring[::step]]


def load_curves_json(path, n_vertices):
    try:
        with open(path) as f:
            data = json.load(f)
    except OSError as exc:
        raise UserError("cannot read curves file %s: %s" % (path, exc.strerror))
    except json.JSONDecodeError as exc:
        raise UserError("curves file %s is not valid JSON: %s" % (path, exc))
    if not isinstance(data, dict) or not isinstance(data.get("curves"), list):
        raise UserError('curves file %s: expected {"curves": [...]}' % path)
    curves = []
    for k, c in enumerate(data["curves"]):
        verts = c.get("vertices") if isinstance(c, dict) else None
        if (not isinstance(verts, list) or len(verts) < 2
                or not all(isinstance(i, int) and not isinstance(i, bool) for i in verts)):
            raise UserError("curves file %s: curve %d needs \"vertices\": a list of at least two "
                            "integers" % (path, k))
        bad = [i for i in verts if not 0 <= i < n_vertices]
        if bad:
            raise UserError("curves file %s: curve %d refers to vertex %d but the input has %d "
                            "vertices" % (path, k, bad[0], n_vertices))
        closed = c.get("closed", False)
        if not isinstance(closed, bool):
            raise UserError("curves file %s: curve %d: \"closed\" must be true or false"
                            % (path, k))
        curves.append((verts, closed))
    return curves


# ---- output -----------------------------------------------------------------------------------


def _atomic_target(path):
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    root, ext = os.path.splitext(os.path.basename(path))
    fd, tmp = tempfile.mkstemp(prefix="." + root + ".", suffix=".tmp" + ext, dir=d)
    os.close(fd)
    # mkstemp makes the file private (0600); the result gets the mode any new file would.
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    return tmp


def write_json_atomic(path, data):
    tmp = _atomic_target(path)
    try:
        with open(tmp, "w") as f:
            json.dump(data, f, indent=2)
            f.write("\n")
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_mesh_atomic(path, V, F, build_blend=None):
    tmp = _atomic_target(path)
    try:
        if path.lower().endswith(".blend"):
            os.remove(tmp)  # Blender writes the file itself
            build_blend()
            bpy.ops.wm.save_as_mainfile(filepath=tmp, copy=True, compress=True)
        else:
            from livewire_remesh import core
            core.write_mesh(tmp, V, F)
        os.replace(tmp, path)
    finally:
        for p in (tmp, tmp + "1"):
            if os.path.exists(p):
                os.remove(p)


def check_output_possible(path):
    ext = os.path.splitext(path)[1].lower()
    if ext == ".blend":
        return
    if ext not in (".obj", ".ply", ".off", ".stl"):
        raise UserError("unsupported output type %r (use .obj, .ply or .blend)" % ext)


class ProgressPrinter:
    """progress(fraction, step) for jobs.Stages: one stdout line per further 10 % of the job,
    naming its step; never cancels."""

    def __init__(self):
        self.next = 0.1

    def __call__(self, fraction, step=None):
        if fraction >= self.next:
            print("%3d%% %s" % (int(100 * fraction), step or ""), flush=True)
            while self.next <= fraction:
                self.next += 0.1
        return True


def print_table(report):
    cols = [k for k in ("input", "segmented", "remeshed") if report.get(k)]
    print("%-22s" % "measure" + "".join("%14s" % c for c in cols))
    for key, label in C.QUALITY_KEYS:
        row = "%-22s" % label
        for c in cols:
            v = report[c].get(key)
            row += "%14s" % ("-" if v is None else (v if isinstance(v, int) else "%.4f" % v))
        print(row)
    if report.get("hausdorff_percent") is not None:
        print("%-22s%14.5f" % ("Hausdorff % diag", report["hausdorff_percent"]))
    print("%-22s%14s" % ("segments", report.get("segments")))
    print("seconds: " + ", ".join("%s %s" % (k, "-" if v is None else "%.3f" % v)
                                  for k, v in report["seconds"].items()))
    missed = pipeline.bound_warning(report["bound"])
    if missed:
        print("WARNING: " + missed)
    if report["remeshed_bad_angles"]:
        pinned = report["remesh_report"]["small_angles"].get("pinned_after", 0)
        print("WARNING: %d remeshed triangles still have an angle below %g degrees, the smallest "
              "%.2f%s" % (report["remeshed_bad_angles"], report["parameters"]["min_angle"],
                          report["remeshed"]["angle_min"],
                          " (%d at corners of the input that are sharper, kept as they are)" % pinned
                          if pinned else ""))
    if report["remeshed_degenerate_faces"]:
        print("WARNING: %d remeshed triangles are degenerate (no area: corners collinear or "
              "coincident)" % report["remeshed_degenerate_faces"])


# ---- main -------------------------------------------------------------------------------------


def run(args):
    error = pipeline.core_error()
    if error:
        raise UserError(error)
    if not hasattr(bpy.types.Scene, "livewire_remesh"):
        livewire_remesh.register()
    params, threads = checked_options(args)
    out_dir = args.output_dir
    name, V, F, curves, labels, src = load_input(args)
    stem = name.lower() if args.input is None else os.path.splitext(os.path.basename(args.input))[0]
    if args.curves:
        curves = load_curves_json(args.curves, len(V))
    output = args.output or os.path.join(out_dir, stem + C.REMESHED_SUFFIX + ".blend")
    report_path = args.report or os.path.join(out_dir, stem + "_report.json")
    check_output_possible(output)

    from livewire_remesh import validate
    try:
        V, F, notes = validate.mesh_arrays(V, F, name)
    except validate.ValidationError as exc:
        raise UserError(str(exc))
    for note in notes:
        print("remesh.py: warning: " + note)

    timer = pipeline.Timer()
    report = {"input_file": args.input or "<Suzanne demo>", "repairs": notes, "input": None,
              "segmented": None, "remeshed": None, "hausdorff_percent": None, "segments": None,
              "curves": [{"vertices": v, "closed": c} for v, c in curves],
              "parameters": {"mode": args.mode, "target_vertices": args.target_vertices,
                             "edge_length": args.edge_length, "min_angle": args.min_angle,
                             "max_angle": args.max_angle, "crease_angle": args.crease_angle,
                             "max_error": args.max_error, "segmentation": args.segmentation,
                             "threads": threads}}
    paths = None
    try:
        if curves:
            with timer.stage("trace"):
                paths = pipeline.trace(V, F, curves)
            for entry, pts in zip(report["curves"], paths):
                entry["traced_points"] = int(len(pts))
        printer = ProgressPrinter()
        job = pipeline.remesh_job(V, F, labels, curves, params, method=args.segmentation,
                                  stages=jobs.Stages(printer, None), timer=timer)
    except ValueError as exc:
        raise UserError("%s: %s" % (name, exc))
    report.update(input=job.q_in, segmented=job.q_seg, remeshed=job.q_out,
                  remeshed_bad_angles=job.bad_angles, remeshed_degenerate_faces=job.degenerate_faces,
                  remesh_report=job.report, segments=int(len(np.unique(job.labels))),
                  hausdorff_percent=job.hausdorff, bound=job.bound, bound_met=job.bound["met"])
    # A stage that did not run (no curves: no trace, no segmentation) has no time (null), not 0.
    report["seconds"] = {k: timer.seconds.get(k) for k in ("trace", "segment", "remesh")}
    report["seconds"]["total"] = timer.total()["total"]

    def build_blend():
        store_blend(src, name, job, report, paths, curves, V)
    write_mesh_atomic(output, job.V, job.F, build_blend)
    report["output"] = os.path.abspath(output)
    write_json_atomic(report_path, report)
    print_table(report)
    print("report: %s" % os.path.abspath(report_path))
    print("output: %s" % os.path.abspath(output))
    return EXIT_OK


def store_blend(src, name, job, report, paths=None, curves=(), V=None):
    """Objects of the .blend output: the input as loaded with its curves and traced paths, the
    segmented (when there are ``curves``) and remeshed results of ``job`` (a
    pipeline.RemeshResult) with segment / small_angle / wide_angle attributes and segment
    colours (bad faces red), and the quality box filled."""
    from livewire_remesh import convert, properties
    if paths:
        # On the source, drawn by the curves overlay when the .blend is opened.
        if [(c.indices(), c.closed) for c in src.livewire_remesh.curves] != \
                [(list(map(int, v)), bool(c)) for v, c in curves]:
            convert.store_curves(src, curves, V)
        convert.store_paths(src, paths)
    if curves:
        seg = convert.new_object_from_arrays(name + C.SEGMENTED_SUFFIX, job.Vs, job.Fs, like=src)
        convert.write_segments(seg, job.labels_s)
    rem = convert.new_object_from_arrays(name + C.REMESHED_SUFFIX, job.V, job.F, like=src)
    convert.write_segments(rem, job.labels, bad=(job.small_angle != 0) | (job.wide_angle != 0))
    convert.write_int_face_attribute(rem.data, C.SMALL_ANGLE_ATTRIBUTE, job.small_angle)
    convert.write_int_face_attribute(rem.data, C.WIDE_ANGLE_ATTRIBUTE, job.wide_angle)
    settings = bpy.context.scene.livewire_remesh
    for key, prop in (("input", settings.quality_input), ("segmented", settings.quality_segmented),
                      ("remeshed", settings.quality_remeshed)):
        if report.get(key):
            properties.store_quality(prop, report[key])
    settings.hausdorff_percent = report["hausdorff_percent"]
    bound = report["bound"]["max_error_percent"]
    settings.error_bound_percent = -1.0 if bound is None else bound


def main(argv):
    args = parse_args(argv)
    try:
        return run(args)
    except UserError as exc:
        print("remesh.py: error: %s" % exc, file=sys.stderr)
        return EXIT_ERROR
    except OptionError as exc:
        print("remesh.py: error: %s" % exc, file=sys.stderr)
        return EXIT_USAGE
    except Exception as exc:  # an unexpected failure: one clear line first, details after
        print("remesh.py: internal error: %s: %s" % (type(exc).__name__, exc), file=sys.stderr)
        if os.environ.get("LWR_DEBUG"):
            traceback.print_exc()
        return EXIT_ERROR


if __name__ == "__main__":
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    sys.exit(main(argv))
