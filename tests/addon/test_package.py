import os
import shutil
import subprocess
import tomllib

from addon_helpers import ADDON_DIR, REPO

import livewire_remesh


def test_package_imports_without_bpy():
    code = ("import sys; sys.path.insert(0, 'addon'); import livewire_remesh, "
            "livewire_remesh.pipeline, livewire_remesh.constants; "
            "from livewire_remesh import core; core.quality; "
            "assert 'bpy' not in sys.modules; print('ok')")
    out = subprocess.run(["/usr/bin/python3", "-c", code], cwd=REPO, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_bl_info_and_manifest_agree():
    assert livewire_remesh.bl_info["blender"] >= (3, 0, 0)
    with open(os.path.join(ADDON_DIR, "livewire_remesh", "blender_manifest.toml"), "rb") as f:
        manifest = tomllib.load(f)
    assert manifest["id"] == "livewire_remesh"
    assert manifest["type"] == "add-on"
    assert tuple(int(x) for x in manifest["version"].split(".")) == livewire_remesh.bl_info["version"]


def test_defaults_are_the_cores():
    """constants.py spells the core's defaults out (it must import without a build): equal."""
    from livewire_remesh import constants as C, core
    assert C.DEFAULT_MIN_ANGLE == core.DEFAULT_MIN_ANGLE
    assert C.DEFAULT_MAX_ANGLE == core.DEFAULT_MAX_ANGLE
    assert C.DEFAULT_CREASE_ANGLE == core.DEFAULT_CREASE_ANGLE
    assert C.DEFAULT_MAX_ERROR_PERCENT == 100 * core.DEFAULT_MAX_ERROR_FRACTION


def test_operators_registered():
    import bpy
    for name in ("add_curve", "remove_curve", "select_curve", "trace", "segment", "remesh",
                 "measure"):
        assert hasattr(bpy.types, "LIVEWIRE_REMESH_OT_" + name)
    assert hasattr(bpy.types.Scene, "livewire_remesh")
    assert hasattr(bpy.types.Object, "livewire_remesh")


def _package_without_build(tmp_path):
    """A copy of the repository's add-on package and batch script without the compiled module."""
    def skip_build(folder, names):
        return [n for n in names if n.startswith("_native") or n == "__pycache__"]
    shutil.copytree(os.path.join(ADDON_DIR, "livewire_remesh"),
                    tmp_path / "addon" / "livewire_remesh", ignore=skip_build)
    shutil.copytree(os.path.join(REPO, "blender_scripts"), tmp_path / "blender_scripts")
    return tmp_path


def test_missing_build_plain_python(tmp_path):
    root = _package_without_build(tmp_path)
    code = ("import sys; sys.path.insert(0, 'addon'); import livewire_remesh\n"
            "from livewire_remesh import pipeline; print(pipeline.core_error())\n"
            "from livewire_remesh import core")
    out = subprocess.run(["/usr/bin/python3", "-c", code], cwd=root, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode != 0
    assert "compiled module '_native' is missing" in out.stdout
    assert "ImportError: livewire_remesh: the compiled module '_native'" in out.stderr


def test_module_for_another_python_names_the_supported_versions(tmp_path):
    """A package whose only module is for another Python says which Pythons it supports."""
    import glob
    import sys
    root = _package_without_build(tmp_path)
    package = root / "addon" / "livewire_remesh"
    module = glob.glob(os.path.join(ADDON_DIR, "livewire_remesh", "_native.cpython-%d%d-*.so"
                                    % sys.version_info[:2]))[0]
    shutil.copy(module, package / "_native.cpython-39-x86_64-linux-gnu.so")
    shutil.copy(module, package / "_native.cpython-310-x86_64-linux-gnu.so")
    code = ("import sys; sys.path.insert(0, 'addon')\n"
            "from livewire_remesh import pipeline; print(pipeline.core_error())")
    out = subprocess.run(["/usr/bin/python3", "-c", code], cwd=root, capture_output=True,
                         text=True, timeout=60)
    running = "%d.%d" % sys.version_info[:2]
    assert out.stdout.strip() == (
        "livewire_remesh: the compiled module '_native' was not built for this Blender's Python "
        "%s; this package supports Python 3.9, 3.10" % running), out.stdout + out.stderr


def test_missing_build_registers_panel_shows_error_operators_disabled(tmp_path):
    """Without the build the add-on still registers; the panel shows the one import error and
    every native operator's poll fails with it."""
    import bpy
    root = _package_without_build(tmp_path)
    code = "\n".join([
        "import sys, types; sys.path.insert(0, 'addon')",
        "import bpy, livewire_remesh; livewire_remesh.register()",
        "from livewire_remesh import pipeline, ui",
        "error = pipeline.core_error(); assert 'missing' in error, error",
        "bpy.ops.mesh.primitive_ico_sphere_add()",
        "for op in ('measure', 'trace', 'segment', 'remesh'):",
        "    assert not getattr(bpy.ops.livewire_remesh, op).poll(), op",
        "assert bpy.ops.livewire_remesh.add_curve.poll()",
        "labels = []",
        "class L:",
        "    enabled = True",
        "    def __getattr__(self, name): return lambda *a, **k: L()",
        "    def label(self, text='', icon='NONE', **k): labels.append((text, icon))",
        "P = ui.LIVEWIRE_REMESH_PT_main",
        "P.draw(type('P', (), {'layout': L(), 'draw_panel': P.draw_panel})(), bpy.context)",
        "assert labels[0] == (error, 'ERROR'), labels",
        "print('checked')",
    ])
    out = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "--python-exit-code",
                          "1", "--python-expr", code], cwd=root, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0 and "checked" in out.stdout, out.stdout + out.stderr


def test_missing_build_batch_script_one_line_error(tmp_path):
    import bpy
    root = _package_without_build(tmp_path)
    out = subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", "--python",
                          str(root / "blender_scripts" / "remesh.py"), "--", "--output-dir",
                          str(root / "out")], cwd=root, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 1
    lines = [l for l in out.stderr.splitlines() if l.strip()]
    assert len(lines) == 1 and lines[0].startswith("remesh.py: error: livewire_remesh: the "
                                                   "compiled module '_native' is missing"), lines
    assert not (root / "out").exists()
