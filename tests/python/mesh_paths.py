"""Paths of the shared test meshes (imported by the tests: ``from mesh_paths import shared_mesh``)."""

import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MESH_DIR = os.path.join(ROOT, "..", "shared", "data", "meshes")


def shared_mesh(name):
    """Path of a shared test mesh; skips the test with a reason when the folder is absent."""
    path = os.path.join(MESH_DIR, name)
    if not os.path.exists(path):
        pytest.skip(f"shared test mesh {path} not present")
    return path
