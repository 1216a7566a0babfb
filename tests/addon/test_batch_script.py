"""blender_scripts/remesh.py run as a subprocess (a separate Blender)."""

import json
import os
import subprocess

import bpy
import pytest

from addon_helpers import REPO, make_mesh_object, select_in_order
from livewire_remesh import native

SCRIPT = os.path.join(REPO, "blender_scripts", "remesh.py")
TET = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n"
REPORT_KEYS = {"input", "segmented", "remeshed", "hausdorff_percent", "segments", "seconds"}


def run_script(*args, timeout=300):
    cmd = [bpy.app.binary_path, "-b", "--factory-startup", "--python", SCRIPT, "--"] + [str(a) for a in args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=REPO)


def stderr_lines(proc):
    return [l for l in proc.stderr.splitlines() if l.strip()]


def files_under(path):
    return sorted(p for _, _, fs in os.walk(path) for p in fs) if os.path.exists(path) else []


def expected_code(curves=True):
    stages = ("trace", "segment", "remesh", "hausdorff", "quality") if curves else \
        ("remesh", "hausdorff", "quality")
    return 0 if all(native.available(s) for s in stages) else 3


def check_report(report, proc, curves=True):
    assert REPORT_KEYS <= set(report)
    assert set(report["seconds"]) == {"trace", "segment", "remesh", "total"}
    if native.available("quality"):
        assert report["input"]["faces"] > 0
    for stage in ("segment", "remesh") if curves else ("remesh",):
        if not native.available(stage):
            assert stage in report["unavailable"]
            assert report["seconds"][stage] is None      # no fake numbers
            assert "NOT AVAILABLE: %s" % stage in proc.stdout
    if not native.available("remesh"):
        assert report["remeshed"] is None and report["hausdorff_percent"] is None


def test_default_demo(tmp_path):
    out = tmp_path / "out"
    proc = run_script("--output-dir", out)
    assert proc.returncode == expected_code(), proc.stdout + proc.stderr
    report = json.loads((out / "suzanne_report.json").read_text())
    check_report(report, proc)
    assert len(report["curves"]) == 1 and report["curves"][0]["closed"]
    assert len(report["curves"][0]["vertices"]) >= 3
    if proc.returncode == 0:
        assert (out / "suzanne_remeshed.blend").exists()
        assert report["remeshed"]["angle_min"] >= 30.0 - 1e-6
    else:
        assert files_under(out) == ["suzanne_report.json"]   # no mesh output, no temp leftovers


def test_obj_input_with_curves_json(tmp_path):
    (tmp_path / "tet.obj").write_text(TET)
    (tmp_path / "c.json").write_text(json.dumps({"curves": [{"vertices": [0, 1, 2], "closed": True}]}))
    report_path = tmp_path / "r.json"
    proc = run_script(tmp_path / "tet.obj", "--curves", tmp_path / "c.json", "--report",
                      report_path, "--output-dir", tmp_path / "out")
    assert proc.returncode in (0, 3, 1), proc.stderr
    if proc.returncode == 1:    # a remesher may refuse a 4-triangle input: it must say so clearly
        assert len(stderr_lines(proc)) == 1
        return
    report = json.loads(report_path.read_text())
    check_report(report, proc)
    assert [(c["vertices"], c["closed"]) for c in report["curves"]] == [([0, 1, 2], True)]
    if native.available("quality"):
        assert report["input"]["vertices"] == 4 and report["input"]["faces"] == 4


def test_blend_input_uses_stored_curves(tmp_path):
    obj = make_mesh_object("Ball", subdivisions=3)
    select_in_order(obj, [0, 7, 30])
    bpy.ops.livewire_remesh.add_curve(closed=True)
    bpy.ops.object.mode_set(mode='OBJECT')
    blend = str(tmp_path / "ball.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend, copy=True)
    proc = run_script(blend, "--output-dir", tmp_path / "out")
    assert proc.returncode == expected_code(), proc.stdout + proc.stderr
    report = json.loads((tmp_path / "out" / "ball_report.json").read_text())
    assert [(c["vertices"], c["closed"]) for c in report["curves"]] == [([0, 7, 30], True)]
    if native.available("trace"):
        assert report["curves"][0]["traced_points"] >= 3
        assert report["seconds"]["trace"] > 0


@pytest.mark.parametrize("case", ["missing", "bad_index", "bad_json", "non_manifold", "suffix",
                                  "output_suffix"])
def test_bad_input_one_line_no_output(tmp_path, case):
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
        if native.unavailable_reason("check"):
            pytest.skip(native.unavailable_reason("check"))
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
    proc = run_script(*args, "--output-dir", out)
    assert proc.returncode == 1
    lines = stderr_lines(proc)
    assert len(lines) == 1 and lines[0].startswith("remesh.py: error:") and message in lines[0], \
        proc.stderr
    assert "Traceback" not in proc.stderr
    assert files_under(out) == []
    assert not (tmp_path / "res.xyz").exists()


def test_bad_arguments_exit_2(tmp_path):
    proc = run_script("--target-vertices", "10", "--edge-length", "0.1")
    assert proc.returncode == 2
    assert "not allowed with argument" in proc.stderr


def test_off_input_from_shared_meshes(tmp_path):
    path = os.path.join(REPO, "..", "shared", "data", "meshes", "elephant.off")
    if not os.path.exists(path):
        pytest.skip("shared test mesh %s not present" % path)
    out = tmp_path / "out"
    proc = run_script(path, "--output-dir", out, timeout=600)
    if native.available("read"):
        assert proc.returncode == expected_code(curves=False), proc.stdout + proc.stderr
    if not native.available("read"):
        assert proc.returncode == 1
        lines = stderr_lines(proc)
        assert len(lines) == 1 and "core.read_mesh" in lines[0]
        assert files_under(out) == []
        return
    assert proc.returncode == expected_code(), proc.stdout + proc.stderr
    report = json.loads((out / "elephant_report.json").read_text())
    check_report(report, proc, curves=False)
    assert report["input"]["vertices"] == 2775 and report["input"]["faces"] == 5558


def test_obj_output_only_when_remeshed(tmp_path):
    (tmp_path / "tet.obj").write_text(TET)
    target = tmp_path / "res" / "tet_out.obj"
    proc = run_script(tmp_path / "tet.obj", "--output", target, "--output-dir", tmp_path / "out")
    if not native.available("write"):
        assert proc.returncode == 1 and "core.write_mesh" in proc.stderr
        assert not target.exists()
    elif not native.available("remesh"):
        assert proc.returncode == 3
        assert not target.exists() and files_under(tmp_path / "res") == []
        assert "no mesh output written" in proc.stdout
    else:
        assert proc.returncode in (0, 1, 3)   # a remesher may refuse a 4-triangle input
        if proc.returncode != 1:
            assert target.exists()
