"""The packaged add-on installs from its zip and registers its operators in a clean Blender:
as a legacy add-on (Preferences > Add-ons > Install) on every Blender, and as an extension where
Blender has them (4.2+). LWR_ZIP names another zip to test (CI: the one with every module)."""
import os
import subprocess
import zipfile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ZIP = os.environ.get("LWR_ZIP") or os.path.join(ROOT, "build", "dist", "livewire_remesh.zip")

CHECK = """
import bpy, importlib, sys
addon = importlib.import_module(sys.argv[-1])
core = importlib.import_module(sys.argv[-1] + ".core")
ops = [name for name in ("add_curve", "trace", "segment", "remesh") if hasattr(bpy.ops.livewire_remesh, name)]
print("INSTALLED", addon.__file__, core._native.__file__, len(ops), core.quality(*core.icosphere(1))["faces"])
"""


def blender():
    import bpy
    return bpy.app.binary_path or "blender"


def run_blender(args, env):
    """Blender with ``args`` (a script run, or ``--command ...``); asserts that it succeeded."""
    if args[0] != "--command":
        args = ["-b", "--python-exit-code", "1", *args]
    out = subprocess.run([blender(), *args], env=env, capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    return out


def check_installed(out, tmp_path):
    line = next(l for l in out.stdout.splitlines() if l.startswith("INSTALLED"))
    _, path, module, n_ops, faces = line.split()
    assert path.startswith(str(tmp_path)) and module.startswith(str(tmp_path))  # not the source tree
    assert n_ops == "4" and faces == "80"


@pytest.fixture
def zip_path():
    if not os.path.exists(ZIP):
        pytest.skip("build/dist/livewire_remesh.zip not built (cmake --build build)")
    return ZIP


def test_zip_carries_this_pythons_module(zip_path):
    import sys
    tag = "cpython-%d%d-" % sys.version_info[:2]
    names = zipfile.ZipFile(zip_path).namelist()
    assert any(n.startswith("livewire_remesh/_native.") and tag in n for n in names), names
    assert not any("__pycache__" in n for n in names)


def test_zip_installs_and_registers(zip_path, tmp_path):
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(tmp_path))
    install = ("import bpy, sys; bpy.ops.preferences.addon_install(filepath=sys.argv[-2]); "
               "bpy.ops.preferences.addon_enable(module='livewire_remesh')\n" + CHECK)
    out = run_blender(["--factory-startup", "--python-expr", install, "--", zip_path,
                       "livewire_remesh"], env)
    check_installed(out, tmp_path)


def has_extensions():
    import bpy
    return hasattr(bpy.types, "UserExtensionRepo")


@pytest.mark.skipif(not has_extensions(), reason="this Blender has no extensions (before 4.2)")
def test_zip_validates_and_installs_as_extension(zip_path, tmp_path):
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(tmp_path))
    out = run_blender(["--command", "extension", "validate", zip_path], env)
    assert "error" not in (out.stdout + out.stderr).lower(), out.stdout + out.stderr
    run_blender(["--command", "extension", "install-file", "--repo", "user_default", "--enable",
                 zip_path], env)
    out = run_blender(["--python-expr", CHECK, "--", "bl_ext.user_default.livewire_remesh"], env)
    check_installed(out, tmp_path)
