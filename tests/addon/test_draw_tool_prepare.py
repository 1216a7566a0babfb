"""What the live-wire tool's worker does at tool start (draw_tool.prepare, no bpy): check and
repair the arrays, build the LiveWire and the RayCaster, in named stages that a cancel stops."""

import numpy as np
import pytest

from livewire_remesh import core, draw_tool


def test_prepare_builds_in_named_stages():
    V, F = core.icosphere(3)
    stages = []
    prepared = draw_tool.prepare(V, F, "ball", lambda fraction, text: stages.append(text))
    assert stages == ["checking the mesh", "building the live-wire graph",
                      "building the ray-cast tree"]
    assert prepared.notes == [] and np.array_equal(prepared.F, F)
    assert prepared.caster.face_count == len(F)
    face, t = prepared.caster.cast((0, 0, 3), (0, 0, -1))
    prepared.lw.seed(int(F[face][0]))
    assert len(prepared.lw.path_to(int(F[0][0]))) > 1


def test_prepare_repairs_what_the_operators_repair():
    """Faces turned the wrong way are turned back, and the tool is told so."""
    V, F = core.icosphere(2)
    F = F.copy()
    F[:5] = F[:5, ::-1]
    prepared = draw_tool.prepare(V, F, "ball")
    assert len(prepared.notes) == 1 and "5 faces" in prepared.notes[0]
    assert not np.array_equal(prepared.F, F)
    assert prepared.caster.face_count == len(F)


def test_prepare_refuses_a_bad_mesh_with_its_name():
    # three triangles sharing one edge: non-manifold
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], float)
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]], np.int32)
    with pytest.raises(ValueError, match="'fin' cannot be processed"):
        draw_tool.prepare(V, F, "fin")


def test_prepare_takes_a_mesh_with_a_loose_vertex():
    V, F = core.icosphere(1)
    V = np.vstack([V, [[5.0, 5.0, 5.0]]])
    prepared = draw_tool.prepare(V, F, "ball")
    assert len(prepared.notes) == 1 and "loose" in prepared.notes[0]
    assert len(prepared.V) == len(V)            # picked indices are the mesh's own


def test_a_cancel_stops_at_the_next_stage():
    V, F = core.icosphere(2)
    seen = []

    def progress(fraction, text):
        seen.append(text)
        return text != "building the live-wire graph"    # cancelled there
    with pytest.raises(core.Cancelled):
        draw_tool.prepare(V, F, "ball", progress)
    assert seen == ["checking the mesh", "building the live-wire graph"]
