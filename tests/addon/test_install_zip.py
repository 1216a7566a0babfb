"""The packaged add-on installs from its zip and registers its operators in a clean Blender."""
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ZIP = os.path.join(ROOT, "build", "dist", "livewire_remesh.zip")

SCRIPT = """
import bpy, sys
bpy.ops.preferences.addon_install(filepath=sys.argv[-1])
bpy.ops.preferences.addon_enable(module="livewire_remesh")
import livewire_remesh
from livewire_remesh import core
ops = [name for name in ("add_curve", "trace", "segment", "remesh") if hasattr(bpy.ops.livewire_remesh, name)]
print("INSTALLED", livewire_remesh.__file__, len(ops), core.quality(*core.icosphere(1))["faces"])
"""


def test_zip_installs_and_registers(tmp_path):
    if not os.path.exists(ZIP):
        pytest.skip("build/dist/livewire_remesh.zip not built (cmake --build build)")
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(tmp_path))
    out = subprocess.run([bpy_binary(), "-b", "--factory-startup", "--python-exit-code", "1",
                          "--python-expr", SCRIPT, "--", ZIP],
                         env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    line = next(l for l in out.stdout.splitlines() if l.startswith("INSTALLED"))
    _, path, n_ops, faces = line.split()
    assert path.startswith(str(tmp_path))  # the installed copy, not the source tree
    assert n_ops == "4" and faces == "80"


def bpy_binary():
    import bpy
    return bpy.app.binary_path or "blender"
