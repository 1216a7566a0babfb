"""Checks run before any native call. They raise ValidationError with a message for the user."""

import numpy as np

from . import constants as C
from . import pipeline


class ValidationError(ValueError):
    pass


def mesh_object(obj):
    """The object must be a mesh object."""
    if obj is None:
        raise ValidationError("No active object: select a mesh object")
    if obj.type != 'MESH':
        raise ValidationError("'%s' is not a mesh (it is a %s object)" % (obj.name, obj.type.lower()))
    return obj


def mesh_arrays(V, F, name):
    """(V, F, notes): the mesh repaired where the repair has one meaning and passed by the
    core's own check (non-manifold edge, bad index, degenerate face, ...); ``notes`` tell the user
    what was repaired. ValidationError naming the problem otherwise. The repairs:
    - loose vertices (used by no face) stay, so that vertex indices stay valid; the remesh leaves
      them out (pipeline.without_loose_vertices);
    - parts touching at a vertex get a copy of it per fan (core.split_nonmanifold_vertices; the
      copies are appended, so vertex indices stay valid);
    - faces pointing the other way than their neighbours are turned (pipeline.orient)."""
    if len(V) == 0 or len(F) == 0:
        raise ValidationError("'%s' is empty (%d vertices, %d faces)" % (name, len(V), len(F)))
    notes = []
    if F.min() >= 0 and F.max() < len(V):
        loose = int(np.count_nonzero(np.bincount(F.ravel(), minlength=len(V)) == 0))
        if loose:
            notes.append("'%s': %d loose vertices (used by no face) are left out of the result "
                         "(Mesh > Clean Up > Delete Loose removes them from the source)"
                         % (name, loose))
    try:
        pipeline.check(V, F)
        return V, F, notes
    except ValueError:
        pass    # the repairs below may help; anything else is named after them
    try:
        V, F, copies = pipeline.split_nonmanifold_vertices(V, F)
        if copies:
            notes.append("'%s': %d vertices where parts touch were split (one copy per fan of "
                         "faces); the result has them apart" % (name, copies))
        F, flipped = pipeline.orient(V, F)
        if flipped:
            notes.append("'%s': %d faces pointed the other way than their neighbours; the result "
                         "has them turned (Mesh > Normals > Recalculate Outside fixes the source)"
                         % (name, flipped))
        pipeline.check(V, F)
    except ValueError as exc:
        raise ValidationError("'%s' cannot be processed: %s" % (name, exc)) from exc
    return V, F, notes


def curve(crv, V, name):
    """Control vertices of ``crv`` must exist and still be where they were when it was drawn."""
    idx = np.array(crv.indices(), dtype=np.int64)
    if len(idx) < 2:
        raise ValidationError("Curve '%s' has fewer than two control vertices" % crv.name)
    bad = idx[(idx < 0) | (idx >= len(V))]
    if len(bad):
        raise ValidationError(
            "Curve '%s' refers to vertex %d but '%s' has %d vertices: the mesh was edited, "
            "redraw the curve" % (crv.name, int(bad[0]), name, len(V)))
    stored = np.array([tuple(cv.co) for cv in crv.control_vertices], dtype=np.float64)
    diag = float(np.linalg.norm(V.max(axis=0) - V.min(axis=0))) if len(V) else 0.0
    tol = C.POSITION_TOLERANCE * max(diag, 1.0)
    moved = np.linalg.norm(V[idx] - stored, axis=1) > tol
    if moved.any():
        k = int(np.argmax(moved))
        raise ValidationError(
            "Curve '%s': vertex %d is no longer where it was when the curve was drawn (vertices "
            "were renumbered or moved): redraw the curve" % (crv.name, int(idx[k])))


def curves(obj, V):
    crvs = list(obj.livewire_remesh.curves)
    for crv in crvs:
        curve(crv, V, obj.name)
    return [(crv.indices(), crv.closed) for crv in crvs]
