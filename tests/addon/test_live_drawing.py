"""The live-wire tool's state without a window (live_drawing: no bpy): pieces, seeds in the
worker thread, closing, Backspace, moving and inserting control vertices, unreachable clicks."""

import numpy as np
import pytest

from livewire_remesh import core, live_drawing


@pytest.fixture(scope="module")
def mesh():
    V, F = core.icosphere(3)
    return V, F, core.LiveWire(V, F)


def far_apart(V, k):
    """k vertices spread over the sphere (deterministic)."""
    dirs = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, 0, 0], [0, -1, 0], [0, 0, -1]], float)
    return [int(np.argmax(V @ d)) for d in dirs[:k]]


def drawing(mesh):
    V, F, lw = mesh
    return live_drawing.Drawing(lw, V)


def test_joined_pieces_are_the_traced_curve(mesh):
    V, F, lw = mesh
    s = drawing(mesh)
    a, b, c, d = far_apart(V, 4)
    for v in (a, b, c):
        assert s.add(v) == 'added'
    assert s.wait()
    assert np.allclose(s.curve_points(s.curve), lw.trace([a, b, c]).points)
    assert s.add(d) == 'added' and s.add(a) == 'closed' and s.curve.closed
    assert s.wait()
    assert s.curve.controls == [a, b, c, d]
    assert np.allclose(s.curve_points(s.curve), lw.trace([a, b, c, d], closed=True).points)
    s.stop()


def test_seed_runs_in_the_worker_and_follows_the_last_click(mesh):
    V, F, lw = mesh
    s = drawing(mesh)
    a, b, c = far_apart(V, 3)
    s.add(a)
    s.add(b)
    s.add(c)
    assert s.wait()
    assert lw.seed_vertex == c
    live = s.live_piece(a)
    assert live is not None and int(live.vertex[0]) == c and int(live.vertex[-1]) == a
    assert s.live_piece(c) is None and s.live_piece(None) is None
    s.backspace()
    assert s.curve.controls == [a, b]
    assert s.wait() and lw.seed_vertex == b
    s.stop()


def test_a_piece_asked_before_its_seed_is_ready_arrives_later(mesh):
    V, F, lw = mesh
    s = drawing(mesh)
    a, b, c = far_apart(V, 3)
    s.add(a)
    # Straight after the click the worker is still seeding a: the piece a-b is not known yet
    # (the tool draws a dashed line for it), and comes from the worker.
    s.add(b)
    s.add(c)
    assert s.wait()
    assert (a, b) in s.pieces and (b, c) in s.pieces
    assert int(s.pieces[(a, b)].vertex[0]) == a and int(s.pieces[(a, b)].vertex[-1]) == b
    s.stop()


def test_close_backspace_toggle(mesh):
    V, F, lw = mesh
    s = drawing(mesh)
    a, b, c = far_apart(V, 3)
    s.add(a)
    s.add(b)
    assert s.add(a) is None and not s.curve.closed      # two vertices cannot close
    assert s.toggle_closed() is False
    assert s.add(b) is None                              # the same vertex twice in a row
    s.add(c)
    assert s.toggle_closed() and s.curve.closed
    assert s.curve.pairs() == [(a, b), (b, c), (c, a)]
    assert s.add(b) is None                              # a closed curve takes no more
    assert s.backspace() and not s.curve.closed and s.curve.controls == [a, b, c]
    assert s.backspace() and s.curve.controls == [a, b]
    assert s.backspace() and s.backspace() and not s.backspace()
    assert not s.curve.complete()
    s.stop()


def test_move_and_insert(mesh):
    V, F, lw = mesh
    s = drawing(mesh)
    a, b, c, d = far_apart(V, 4)
    s.add(a)
    s.add(b)
    s.add(c)
    assert s.wait()
    assert not s.move(1, a) and not s.move(1, c)         # equal to a neighbour
    assert s.move(1, d) and s.curve.controls == [a, d, c]
    assert s.wait()
    assert np.allclose(s.curve_points(s.curve), lw.trace([a, d, c]).points)
    # A vertex on the piece d-c goes between d and c.
    mid = int(s.pieces[(d, c)].vertex[np.nonzero(s.pieces[(d, c)].vertex >= 0)[0][1]])
    assert s.insert(mid) == 2 and s.curve.controls == [a, d, mid, c]
    assert s.insert(a) is None
    assert s.wait()
    assert np.allclose(s.curve_points(s.curve), lw.trace([a, d, mid, c]).points)
    s.stop()


def test_shift_click_finishes_the_curve_and_starts_another(mesh):
    V, F, lw = mesh
    s = drawing(mesh)
    a, b, c, d = far_apart(V, 4)
    s.add(a)
    s.add(b)
    s.new_curve(c)
    s.add(d)
    assert s.wait()
    assert [x.controls for x in s.all_curves()] == [[a, b], [c, d]]
    assert all(s.curve_points(x) is not None for x in s.all_curves())
    s.new_curve(a)          # a one-point curve is not kept when another starts
    s.new_curve(b)
    assert [x.controls for x in s.finished] == [[a, b], [c, d]]
    s.stop()


def test_reopen_a_stored_curve(mesh):
    V, F, lw = mesh
    s = drawing(mesh)
    a, b, c = far_apart(V, 3)
    s.open([a, b, c], True)
    assert s.wait()
    assert np.allclose(s.curve_points(s.curve), lw.trace([a, b, c], closed=True).points)
    s.stop()


def test_a_vertex_on_another_part_is_refused():
    V1, F1 = core.icosphere(2)
    V = np.vstack([V1, V1 + [5.0, 0, 0]])
    F = np.vstack([F1, F1 + len(V1)]).astype(np.int32)
    s = live_drawing.Drawing(core.LiveWire(V, F), V)
    s.add(0)
    s.add(1)
    # Clicked before the seed is ready: accepted, then dropped with a message.
    s.add(len(V1) + 3)
    assert s.wait()
    assert s.curve.controls == [0, 1] and s.errors
    # Clicked once the seed is ready: refused at once.
    with pytest.raises(ValueError):
        s.add(len(V1) + 4)
    assert s.curve.controls == [0, 1]
    s.stop()


def test_live_piece_never_starts_elsewhere_while_seeds_swap(mesh):
    """path_to() on the main thread while the worker seeds: each live piece the drawing hands
    out starts at the vertex it claims (the native side swaps in a finished seed)."""
    V, F, lw = mesh
    s = drawing(mesh)
    a, b, c = far_apart(V, 3)
    s.add(a)
    targets = far_apart(V, 6)
    for k in range(30):
        s.add([b, c][k % 2])
        for t in targets:
            live = s.live_piece(t)
            if live is not None:
                assert int(live.vertex[0]) == s.last_control() and int(live.vertex[-1]) == t
        s.backspace()
    assert s.wait()
    assert s.live_piece(b) is not None      # once the seed settled, the live piece is there
    s.stop()


def test_dashes_and_nearest():
    d = live_drawing.dashes([0, 0, 0], [1, 0, 0], 4)
    assert d.shape == (8, 3) and np.allclose(d[0], 0) and np.allclose(d[-1], [1, 0, 0])
    pts = [(0.0, 0.0), None, (10.0, 0.0), (3.0, 4.0)]
    assert live_drawing.nearest_within(pts, (2.0, 3.0), 10) == 3
    assert live_drawing.nearest_within(pts, (50.0, 50.0), 10) is None
    assert live_drawing.nearest_within([None], (0.0, 0.0), 10) is None
