import os
import subprocess
import tomllib

from addon_helpers import ADDON_DIR, REPO

import livewire_remesh


def test_package_imports_without_bpy():
    code = ("import sys; sys.path.insert(0, 'addon'); import livewire_remesh, "
            "livewire_remesh.native, livewire_remesh.pipeline, livewire_remesh.constants; "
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


def test_operators_registered():
    import bpy
    for name in ("add_curve", "remove_curve", "select_curve", "trace", "segment", "remesh",
                 "measure"):
        assert hasattr(bpy.types, "LIVEWIRE_REMESH_OT_" + name)
    assert hasattr(bpy.types.Scene, "livewire_remesh")
    assert hasattr(bpy.types.Object, "livewire_remesh")


def test_unavailable_stage_cannot_run():
    """An operator whose native stage is missing refuses to run (poll) and says why."""
    import bpy
    from livewire_remesh import native
    from addon_helpers import make_mesh_object
    make_mesh_object()
    for stage, op in (("trace", bpy.ops.livewire_remesh.trace),
                      ("segment", bpy.ops.livewire_remesh.segment),
                      ("remesh", bpy.ops.livewire_remesh.remesh)):
        reason = native.unavailable_reason(stage)
        if reason is None:
            continue
        assert "unavailable" in reason
        assert not op.poll()
