"""Live-wire Remesh: draw live-wire curves on a mesh, segment along them, remesh each segment
without angles below 30 degrees.

This module imports without bpy (``from livewire_remesh import core`` works in plain Python);
the Blender parts are imported inside ``register()``.
"""

bl_info = {
    "name": "Live-wire Remesh",
    "author": "Live-wire Remesh developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > Live-wire Remesh",
    "description": "Live-wire segmentation curves, segmentation and remeshing without small angles",
    "category": "Mesh",
}

_modules = []


def register():
    from . import properties, operators, draw_tool, ui, overlay
    _modules[:] = [properties, operators, draw_tool, ui, overlay]
    for module in _modules:
        module.register()


def unregister():
    for module in reversed(_modules):
        module.unregister()
    _modules.clear()
