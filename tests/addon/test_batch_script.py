"""blender_scripts/remesh.py: the default demo in a separate Blender (exit code through Blender
itself), every other case through the script's main() in this Blender (fast; output captured at
the file-descriptor level, so Blender's own messages count too)."""

import json
import os
import runpy
import stat
import subprocess
import types

import bpy
import numpy as np
import pytest

from addon_helpers import REPO, make_mesh_object, select_in_order

SCRIPT = os.path.join(REPO, "blender_scripts", "remesh.py")
TET = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n"
REPORT_KEYS = {"repairs", "input", "segmented", "remeshed", "hausdorff_percent", "segments", "seconds",
               "remesh_report", "remeshed_bad_angles", "remeshed_degenerate_faces"}


def run_script(*args, timeout=300):
    cmd = [bpy.app.binary_path, "-b", "--factory-startup", "--python", SCRIPT, "--"] + [str(a) for a in args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=REPO)


@pytest.fixture
def run_main(capfd):
    """run_main(*args): the script's main(args) here; (returncode, stdout, stderr) like a run."""
    main = runpy.run_path(SCRIPT, run_name="remesh_script")["main"]

    def run(*args):
        capfd.readouterr()
        try:
            code = main([str(a) for a in args])
        except SystemExit as exc:      # argparse
            code = exc.code
        out = capfd.readouterr()
        return types.SimpleNamespace(returncode=code, stdout=out.out, stderr=out.err)
    return run


def stderr_lines(proc):
    return [l for l in proc.stderr.splitlines() if l.strip()]


def files_under(path):
    return sorted(p for _, _, fs in os.walk(path) for p in fs) if os.path.exists(path) else []


def check_report(report, proc, curves=True):
    assert REPORT_KEYS <= set(report)
    assert set(report["seconds"]) == {"trace", "segment", "remesh", "total"}
    assert report["input"]["faces"] > 0 and report["remeshed"]["faces"] > 0
    assert report["hausdorff_percent"] >= 0
    assert report["seconds"]["remesh"] > 0
    for stage in ("trace", "segment"):    # a stage that did not run has no time, not 0
        assert (report["seconds"][stage] is not None) == curves
    assert (report["segmented"] is not None) == curves
    bad = report["remeshed_bad_angles"]
    assert bad == report["remesh_report"]["small_angles"]["bad_after"]
    assert ("WARNING: %d remeshed triangles still" % bad in proc.stdout) == (bad > 0)
    assert ("the smallest %.2f" % report["remeshed"]["angle_min"] in proc.stdout) == (bad > 0)
    degenerate = report["remeshed_degenerate_faces"]
    assert degenerate == report["remesh_report"]["degenerate_left"]
    assert ("triangles are degenerate" in proc.stdout) == (degenerate > 0)
    bound = report["bound"]
    assert report["bound_met"] is bound["met"]
    assert bound["hausdorff_percent"] == report["hausdorff_percent"]
    if bound["max_error"] is None:
        assert bound["met"] is None
    else:
        assert bound["met"] == (bound["hausdorff"] <= bound["max_error"])
    warnings = [l for l in proc.stdout.splitlines()
                if l.startswith("WARNING") and "Hausdorff" in l]
    assert len(warnings) == (bound["met"] is False)
    if warnings:
        assert "%.4g" % bound["hausdorff"] in warnings[0] and "%.4g" % bound["max_error"] in warnings[0]


def test_default_demo(tmp_path):
    out = tmp_path / "out"
    proc = run_script("--output-dir", out)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads((out / "suzanne_report.json").read_text())
    check_report(report, proc)
    assert len(report["curves"]) == 1 and report["curves"][0]["closed"]
    assert len(report["curves"][0]["vertices"]) >= 3
    assert report["curves"][0]["traced_points"] >= 3
    assert report["segments"] == 2     # a closed curve around the ear: the ear and the rest
    assert files_under(out) == ["suzanne_remeshed.blend", "suzanne_report.json"]  # no temp files
    assert report["remeshed"]["angle_min"] >= 30.0 - 1e-6
    assert report["remeshed_bad_angles"] == 0 and report["remeshed_degenerate_faces"] == 0
    # Both outputs get the mode of any new file (the temporary file behind each is private).
    umask = os.umask(0)
    os.umask(umask)
    for name in ("suzanne_remeshed.blend", "suzanne_report.json"):
        assert stat.S_IMODE(os.stat(out / name).st_mode) == 0o666 & ~umask, name


def test_default_demo_blend_contents(tmp_path, run_main):
    """The .blend output: input, segmented and remeshed objects with their attributes, the traced
    curve and the quality box."""
    from livewire_remesh import constants as C, convert, core
    out = tmp_path / "out"
    proc = run_main("--output-dir", out, "--min-angle", "35")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads((out / "suzanne_report.json").read_text())
    bpy.ops.wm.open_mainfile(filepath=str(out / "suzanne_remeshed.blend"))
    rem = bpy.data.objects["Suzanne" + C.REMESHED_SUFFIX]
    labels = convert.read_int_face_attribute(rem.data, C.SEGMENT_ATTRIBUTE)
    assert len(np.unique(labels)) == report["segments"] == 2
    V, F, _ = convert.mesh_to_arrays(rem)
    small = convert.read_int_face_attribute(rem.data, C.SMALL_ANGLE_ATTRIBUTE)
    assert np.array_equal(small, (np.asarray(core.face_min_angles(V, F)) < 35.0).astype(np.int32))
    assert small.sum() == report["remeshed_bad_angles"]
    assert "Suzanne" + C.SEGMENTED_SUFFIX in bpy.data.objects
    src = bpy.data.objects["Suzanne"]       # the curve and its path, for the overlay
    assert [c.indices() for c in src.livewire_remesh.curves] == [report["curves"][0]["vertices"]]
    assert len(src.livewire_remesh.curves[0].path) == report["curves"][0]["traced_points"]
    assert rem.data.color_attributes.get(C.COLOR_ATTRIBUTE) is not None
    settings = bpy.context.scene.livewire_remesh
    assert settings.quality_remeshed.valid and settings.quality_remeshed.faces == len(F)
    assert settings.hausdorff_percent == pytest.approx(report["hausdorff_percent"])


def _ball_with_curve_run(tmp_path, run_main, edit=lambda obj: None):
    """Runs the script on a saved .blend of a ball with one stored closed curve (``edit`` may
    change the mesh before saving); (proc, report), checked."""
    obj = make_mesh_object("Ball", subdivisions=3)
    select_in_order(obj, [0, 7, 30])
    bpy.ops.livewire_remesh.add_curve(closed=True)
    bpy.ops.object.mode_set(mode='OBJECT')
    edit(obj)
    blend = str(tmp_path / "ball.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend, copy=True)
    proc = run_main(blend, "--output-dir", tmp_path / "out")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads((tmp_path / "out" / "ball_report.json").read_text())
    check_report(report, proc)
    return proc, report


def test_loose_vertex_is_left_out_and_reported(tmp_path, run_main):
    surface = []

    def add_loose_vertex(obj):
        surface.extend(v.co[:] for v in obj.data.vertices)
        obj.data.vertices.add(1)
        obj.data.vertices[-1].co = (5, 5, 5)
    proc, report = _ball_with_curve_run(tmp_path, run_main, add_loose_vertex)
    assert len(report["repairs"]) == 1 and "1 loose vertices" in report["repairs"][0]
    assert "warning:" in proc.stdout and "1 loose vertices" in proc.stdout
    assert report["segments"] == 2
    # The bound is taken of the surface's box, not of one stretched to the loose vertex.
    surface = np.array(surface)
    diag = np.linalg.norm(surface.max(axis=0) - surface.min(axis=0))
    assert report["bound"]["max_error"] == pytest.approx(0.002 * diag, rel=1e-6)


def test_obj_input_with_curves_json(tmp_path, run_main):
    (tmp_path / "tet.obj").write_text(TET)
    (tmp_path / "c.json").write_text(json.dumps({"curves": [{"vertices": [0, 1, 2], "closed": True}]}))
    report_path = tmp_path / "r.json"
    proc = run_main(tmp_path / "tet.obj", "--curves", tmp_path / "c.json", "--report",
                      report_path, "--output-dir", tmp_path / "out")
    assert proc.returncode in (0, 1), proc.stderr
    if proc.returncode == 1:    # a remesher may refuse a 4-triangle input: it must say so clearly
        assert len(stderr_lines(proc)) == 1
        return
    report = json.loads(report_path.read_text())
    check_report(report, proc)
    assert [(c["vertices"], c["closed"]) for c in report["curves"]] == [([0, 1, 2], True)]
    assert report["input"]["vertices"] == 4 and report["input"]["faces"] == 4


def test_blend_input_uses_stored_curves(tmp_path, run_main):
    proc, report = _ball_with_curve_run(tmp_path, run_main)
    assert [(c["vertices"], c["closed"]) for c in report["curves"]] == [([0, 7, 30], True)]
    assert report["curves"][0]["traced_points"] >= 3
    assert report["segments"] == 2


@pytest.mark.parametrize("case", ["missing", "bad_index", "bad_json", "non_manifold", "suffix",
                                  "output_suffix"])
def test_bad_input_one_line_no_output(tmp_path, case, run_main):
    out = tmp_path / "out"
    (tmp_path / "tet.obj").write_text(TET)
    args = [tmp_path / "tet.obj"]
    if case == "missing":
        args = [tmp_path / "nope.off"]
        message = "input file not found"
    elif case == "bad_index":
        (tmp_path / "c.json").write_text(json.dumps({"curves": [{"vertices": [0, 9]}]}))
        args += ["--curves", tmp_path / "c.json"]
        message = "refers to vertex 9"
    elif case == "bad_json":
        (tmp_path / "c.json").write_text("{not json")
        args += ["--curves", tmp_path / "c.json"]
        message = "not valid JSON"
    elif case == "non_manifold":
        (tmp_path / "fin.obj").write_text(
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n")
        args = [tmp_path / "fin.obj"]
        message = "cannot be processed"
    elif case == "suffix":
        (tmp_path / "x.txt").write_text("hello")
        args = [tmp_path / "x.txt"]
        message = "unsupported input type"
    else:
        args += ["--output", tmp_path / "res.xyz"]
        message = "unsupported output type"
    proc = run_main(*args, "--output-dir", out)
    assert proc.returncode == 1
    lines = stderr_lines(proc)
    assert len(lines) == 1 and lines[0].startswith("remesh.py: error:") and message in lines[0], \
        proc.stderr
    assert "Traceback" not in proc.stderr
    assert files_under(out) == []
    assert not (tmp_path / "res.xyz").exists()


def test_bad_arguments_exit_2(tmp_path, run_main):
    proc = run_main("--target-vertices", "10", "--edge-length", "0.1")
    assert proc.returncode == 2
    assert "not allowed with argument" in proc.stderr


# The core's checks (validate(), set_threads), named by the command-line option.
@pytest.mark.parametrize("args, message", [
    (("--min-angle", "70"), "--min-angle must be in (0, 60) degrees, got 70"),
    (("--max-angle", "50"), "--max-angle must be in (60, 180] degrees, got 50"),
    (("--crease-angle", "180"), "--crease-angle must be in [0, 180) degrees, got 180"),
    (("--max-error", "-1"), "--max-error must be positive, 0 for the default or inf for none, got -1"),
    (("--max-error", "nan"), "--max-error must be positive, 0 for the default or inf for none, got nan"),
    (("--target-vertices", "-5"), "--target-vertices must be in [1, 2e7] (or 0 for the default), got -5"),
    (("--edge-length", "-0.5"), "--edge-length must be positive (or 0 for the default), got -0.5"),
    (("--threads", "-1"), "--threads must be >= 0 (0: every core), got -1"),
])
def test_bad_option_values_get_the_cores_error_and_exit_2(tmp_path, run_main, args, message):
    proc = run_main(*args, "--output-dir", tmp_path / "out")
    assert proc.returncode == 2
    assert stderr_lines(proc) == ["remesh.py: error: " + message], proc.stderr
    assert not (tmp_path / "out").exists()


def test_angle_and_error_arguments_reach_the_core(tmp_path, run_main):
    out = tmp_path / "out"
    proc = run_main("--output-dir", out, "--max-error", "inf", "--crease-angle", "0",
                    "--max-angle", "180")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads((out / "suzanne_report.json").read_text())
    check_report(report, proc)
    assert report["parameters"]["max_angle"] == 180 and report["parameters"]["crease_angle"] == 0
    assert report["remesh_report"]["max_error"] == float("inf")
    assert report["remesh_report"]["small_angles"]["wide_before"] == 0   # 180: none is wide
    assert report["parameters"]["threads"] == (os.cpu_count() or 1)     # default: every core


def test_threads_argument_reaches_the_core(tmp_path, run_main):
    from livewire_remesh import core
    try:
        proc = run_main("--output-dir", tmp_path / "out", "--threads", "1")
        assert proc.returncode == 0, proc.stdout + proc.stderr
        report = json.loads((tmp_path / "out" / "suzanne_report.json").read_text())
        assert report["parameters"]["threads"] == 1
    finally:
        core.set_threads(0)


def test_missed_error_bound_is_reported(tmp_path, run_main):
    """A sphere remeshed at twice its edge length under a bound no chord can keep (1e-6 of the
    radius), with no creases kept (at that bound every edge of it would be one): the report and
    one WARNING line naming both figures say that it was missed."""
    from livewire_remesh import core
    V, F = core.icosphere(2)
    core.write_mesh(str(tmp_path / "sphere.off"), V, F)
    out = tmp_path / "out"
    proc = run_main(tmp_path / "sphere.off", "--output-dir", out, "--edge-length", "0.6",
                    "--max-error", "1e-6", "--crease-angle", "0")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads((out / "sphere_report.json").read_text())
    check_report(report, proc, curves=False)
    bound = report["bound"]
    assert bound["max_error"] == pytest.approx(1e-6)
    assert bound["max_error_percent"] == pytest.approx(1e-4 / np.sqrt(12), rel=1e-3)
    assert report["bound_met"] is False and bound["hausdorff"] > 1e-6


def test_no_bound_nothing_to_miss(tmp_path, run_main):
    (tmp_path / "triangle.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    out = tmp_path / "out"
    proc = run_main(tmp_path / "triangle.off", "--output-dir", out, "--max-error", "inf")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads((out / "triangle_report.json").read_text())
    check_report(report, proc, curves=False)
    assert report["bound"]["max_error"] is None and report["bound_met"] is None


def test_off_input_from_shared_meshes(tmp_path, run_main):
    path = os.path.join(REPO, "..", "shared", "data", "meshes", "elephant.off")
    if not os.path.exists(path):
        pytest.skip("shared test mesh %s not present" % path)
    out = tmp_path / "out"
    proc = run_main(path, "--output-dir", out)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads((out / "elephant_report.json").read_text())
    check_report(report, proc, curves=False)
    assert report["input"]["vertices"] == 2775 and report["input"]["faces"] == 5558


def test_obj_output_only_when_remeshed(tmp_path, run_main):
    (tmp_path / "tet.obj").write_text(TET)
    target = tmp_path / "res" / "tet_out.obj"
    proc = run_main(tmp_path / "tet.obj", "--output", target, "--output-dir", tmp_path / "out")
    assert proc.returncode in (0, 1)   # a remesher may refuse a 4-triangle input
    if proc.returncode == 0:
        assert files_under(tmp_path / "res") == ["tet_out.obj"]
    else:
        assert len(stderr_lines(proc)) == 1 and files_under(tmp_path / "res") == []
