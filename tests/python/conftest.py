import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# LWR_ADDON_DIR lets the sanitizer run load its own build of the module.
sys.path.insert(0, os.environ.get("LWR_ADDON_DIR", os.path.join(ROOT, "addon")))
MESH_DIR = os.path.join(ROOT, "..", "shared", "data", "meshes")


def shared_mesh(name):
    """Path of a shared test mesh; skips the test with a reason when the folder is absent."""
    path = os.path.join(MESH_DIR, name)
    if not os.path.exists(path):
        pytest.skip(f"shared test mesh {path} not present")
    return path
