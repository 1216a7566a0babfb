"""The mesh reads of the live-wire tool's start, run to their end in one go (the tool spreads
them over timer ticks): shared by the add-on tests and the real-window tests."""
from livewire_remesh import convert


def run(reads):
    """Steps a reads generator to its end: (what it yielded, step by step; what it returned)."""
    steps = []
    while True:
        try:
            steps.append(next(reads))
        except StopIteration as done:
            return steps, done.value


def object_mode(obj):
    """(V, F) as the tool reads an Object Mode mesh."""
    V = convert.mesh_vertices(obj)
    _, parts = run(convert.face_reads(obj.data))
    return V, convert.triangles_from_reads(parts)


def edit_mode(obj, size=None):
    """(V, F, [(what, count)]) as the tool reads an Edit Mode mesh, slice by slice."""
    slices, parts = run(convert.edit_mesh_reads(obj.data, *([] if size is None else [size])))
    return parts["V"], convert.triangles_from_reads(parts), slices
