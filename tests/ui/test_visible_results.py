"""In a real window: the curves overlay is drawn (the pixels where a traced curve's points
project take the curve's colour, and lose it when the overlay is toggled off); after Segment
the segment colours show in Solid shading, and after Remesh the faces outside the angle bounds
show red. Screenshots go to the output folder (docs/ shows copies)."""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import ui_harness as H  # noqa: E402
from livewire_remesh import constants as C  # noqa: E402

OUT = H.args().out


def srgb(linear):
    """Display value of a linear colour under the Standard view transform."""
    c = np.asarray(linear, dtype=np.float64)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)


def curve_pixels(view, obj, shot, rgb, tolerance=0.15):
    """Share of a curve's projected path points whose pixel (or a neighbour within 1 px) has
    the colour ``rgb``, over the path points inside the region."""
    path = np.array([p.co[:] for p in obj.livewire_remesh.curves[0].path])
    xy = [q for q in view.project(path, obj.matrix_world) if q is not None]
    mask = H.color_mask(shot, rgb, tolerance)
    h, w = mask.shape
    hits = total = 0
    for x, y in xy:
        x, y = int(round(x)), int(round(y))
        if 1 <= x < w - 1 and 1 <= y < h - 1:
            total += 1
            hits += bool(mask[y - 1:y + 2, x - 1:x + 2].any())
    assert total > 20, "too few path points in view: %d" % total
    return hits / total


def test():
    view = H.View()
    scene = bpy.context.scene
    scene.view_settings.view_transform = 'Standard'   # colours on screen as stored
    obj = H.subdivided_suzanne()
    view.front()
    view.space.overlay.show_floor = False
    view.space.overlay.show_axis_x = view.space.overlay.show_axis_y = False
    yield from view.key('ESC', (5, 5))       # closes the splash screen, which covers the view
    yield from H.frames(4)
    V, F = H.mesh_arrays(obj)
    candidates, xy = H.pickable_vertices(view, obj, V, F)
    loop = H.choose([(0.42, 0.45), (0.5, 0.62), (0.58, 0.45), (0.5, 0.32)], candidates, xy,
                    view.region)
    with view.override():
        bpy.ops.object.mode_set(mode='EDIT')
    H.select_in_order(obj, loop)
    with view.override():
        assert bpy.ops.livewire_remesh.add_curve(closed=True) == {'FINISHED'}
        bpy.ops.mesh.select_all(action='DESELECT')
        bpy.ops.object.mode_set(mode='OBJECT')
    assert len(obj.livewire_remesh.curves[0].path) > 10
    yield from H.frames(6)

    # The overlay: the active curve's colour where its path projects, gone when toggled off.
    # The gpu module draws display values: no view transform applies to the overlay.
    color = C.ACTIVE_CURVE_COLOR[:3]
    shot = view.region_pixels(view.screenshot(os.path.join(OUT, "curve_overlay.png")))
    on = curve_pixels(view, obj, shot, color)
    scene.livewire_remesh.show_curves = False
    view.area.tag_redraw()
    yield from H.frames(4)
    shot_off = view.region_pixels(view.screenshot(os.path.join(OUT, "curve_overlay_off.png")))
    off = curve_pixels(view, obj, shot_off, color)
    print("curve colour at %.0f %% of its path points (%.0f %% with the overlay off)"
          % (100 * on, 100 * off))
    assert on > 0.75 and off < 0.1, (on, off)    # parts behind the nose are faint
    scene.livewire_remesh.show_curves = True

    # Segment: the result active, its segments coloured in Solid shading.
    with view.override():
        assert bpy.ops.livewire_remesh.segment() == {'FINISHED'}
        seg = bpy.context.view_layer.objects.active
        assert seg.name == obj.name + C.SEGMENTED_SUFFIX and obj.hide_get()
        assert bpy.ops.livewire_remesh.show_segments() == {'FINISHED'}
    view.space.shading.light = 'FLAT'     # the colours themselves, unlit
    yield from H.frames(6)
    shot = view.region_pixels(view.screenshot(os.path.join(OUT, "segments.png")))
    shares = [H.color_mask(shot, srgb(s.color), 0.03).mean() for s in seg.livewire_remesh.segments]
    print("segment colours cover", ["%.2f %%" % (100 * s) for s in shares], "of the view")
    assert len(shares) >= 2 and sum(s > 0.002 for s in shares) >= 2, shares

    # Remesh at a minimum angle a cube cannot reach: its bad faces red on screen.
    with view.override():
        bpy.ops.mesh.primitive_cube_add(location=(0.0, 0.0, 0.0), size=1.2,
                                        rotation=(0.5, 0.4, 0.0))
        cube = bpy.context.active_object
        seg.hide_set(True)
        assert bpy.ops.livewire_remesh.remesh(min_angle=math.radians(50.0)) == {'FINISHED'}
        rem = bpy.context.active_object
    assert rem.name == cube.name + C.REMESHED_SUFFIX and rem.livewire_remesh.bad_faces > 0
    yield from H.frames(6)
    shot = view.region_pixels(view.screenshot(os.path.join(OUT, "remeshed_bad_faces.png")))
    red = H.color_mask(shot, C.BAD_FACE_COLOR, 0.03).mean()
    print("%d bad faces, red on %.2f %% of the view" % (rem.livewire_remesh.bad_faces, 100 * red))
    assert red > 0.001, red
    view.space.shading.light = 'STUDIO'
    yield from H.frames(2)


H.run("test_visible_results", test)
