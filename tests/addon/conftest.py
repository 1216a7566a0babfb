"""Fixtures for the add-on tests (run inside Blender, see tests/blender_pytest.py)."""

import os
import sys

import pytest

bpy = pytest.importorskip("bpy", reason="these tests run inside Blender")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import addon_helpers  # noqa: E402,F401  (puts addon/ on sys.path)
import livewire_remesh  # noqa: E402


@pytest.fixture(scope="session", autouse=True)
def addon_registered():
    livewire_remesh.register()
    yield
    livewire_remesh.unregister()


@pytest.fixture(autouse=True)
def fresh_scene():
    bpy.ops.wm.read_homefile(use_empty=True)
    yield

