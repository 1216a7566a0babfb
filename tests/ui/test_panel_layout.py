"""The sidebar panel in a real window, at the sidebar's default width, in Object Mode and in Edit
Mode: its tab opened the way a user does (the wheel over the sidebar's tabs), a screenshot of it, and
checks that can fail:
- the panel is drawn where the sidebar is: its panels' background covers most of the sidebar's
  width, and the "Show" toggle (on) is a block of the theme's selected-toggle colour that goes
  when the toggle is turned off;
- no text is cut: every label and button text of the panels, measured with blf in the UI font,
  fits the width Blender's row layout gives it at the measured panel width.
The Object Mode sidebar is saved as panel.png in the output folder (docs/panel.png is a copy).

    xvfb-run -a -s "-screen 0 1600x1000x24" blender --factory-startup --enable-event-simulate \
        --python tests/ui/test_panel_layout.py -- --out build/ui
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import bpy  # noqa: E402
import numpy as np  # noqa: E402

import ui_harness as H  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "addon"))
import panel_text  # noqa: E402
from livewire_remesh import ui  # noqa: E402

OUT = H.args().out
PANELS = [cls for cls in (getattr(ui, name) for name in dir(ui))
          if isinstance(cls, type) and issubclass(cls, bpy.types.Panel)
          and getattr(cls, "bl_region_type", None) == 'UI']


# -- which panels Blender drew ----------------------------------------------------------------

drawn = set()


def record_draws():
    """Note each of the add-on's panels when Blender draws it (Blender looks ``draw`` up on the
    class at each redraw)."""
    def recording(original, name):
        # Exactly (self, context): Blender passes as many arguments as the function names.
        def draw(self, context):
            drawn.add(name)
            return original(self, context)
        return draw

    for cls in PANELS:
        cls.draw = recording(cls.draw, cls.__name__)


def sidebar(view):
    return next(r for r in view.area.regions if r.type == 'UI')


def open_tab(view):
    """The wheel over the sidebar's tabs (its right edge, at the top where they start) steps
    through them until the add-on's panel is drawn."""
    region = sidebar(view)
    x, y = region.x + region.width - int(0.4 * unit()), region.y + region.height - 2 * int(unit())
    for _ in range(12):
        drawn.clear()
        view.area.tag_redraw()
        yield from H.frames(3)
        if "LIVEWIRE_REMESH_PT_main" in drawn:
            return
        view.window.event_simulate(type='MOUSEMOVE', value='NOTHING', x=x, y=y)
        view.window.event_simulate(type='WHEELDOWNMOUSE', value='PRESS', x=x, y=y, ctrl=True)
        yield from H.frames(2)
    raise AssertionError("the sidebar never showed the Live-wire Remesh tab")


# -- text widths: tests/addon/panel_text.py's row-layout model, at the width measured here -----

def scale():
    """Blender's interface scale: UI scale, pixel size and the display's DPI together (4.x names
    it ``system.ui_scale``; 3.x has the DPI it draws at, 72 at scale 1)."""
    system = bpy.context.preferences.system
    if "ui_scale" in system.bl_rna.properties:
        return system.ui_scale
    return system.pixel_size * system.dpi / 72.0


def unit():
    return 20 * scale()       # UI_UNIT_X


# -- pixels -----------------------------------------------------------------------------------

def panel_extent(px):
    """Columns of the sidebar covered by panel background: the colour most of the sidebar's
    pixels have is the region's own, the second most common spans the panels."""
    rgb = np.round(px[..., :3] * 255).astype(np.int32)
    codes = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
    values, counts = np.unique(codes, return_counts=True)
    top = values[np.argsort(counts)[::-1][:2]]
    return codes, top


def toggle_blocks(px):
    """Pixels of the theme's selected-toggle colour (a toggle that is on)."""
    theme = bpy.context.preferences.themes[0].user_interface
    return H.color_mask(px, theme.wcol_toggle.inner_sel[:3], 0.03)


def check_panel(view, name):
    region = sidebar(view)
    context = bpy.context
    settings = context.scene.livewire_remesh
    settings.show_curves = True
    yield from open_tab(view)
    shot = view.screenshot(os.path.join(OUT, name + ".png"))
    px = shot[region.y:region.y + region.height, region.x:region.x + region.width]
    H._save_png(os.path.join(OUT, name + "_sidebar.png"), px)
    assert {"LIVEWIRE_REMESH_PT_main", "LIVEWIRE_REMESH_PT_segment",
            "LIVEWIRE_REMESH_PT_remesh"} <= drawn, sorted(drawn)

    # The panels' background: a colour covering a long run of most rows' pixels.
    codes, (first, second) = panel_extent(px)
    panel_rows = [(codes[y] == c).sum() for y in range(px.shape[0]) for c in (first, second)]
    assert max(panel_rows) > 0.6 * region.width, "no panel across the sidebar"
    columns = np.flatnonzero(((codes == first) | (codes == second)).sum(axis=0)
                             > 0.3 * px.shape[0])
    panel_width = float(columns.max() - columns.min() + 1)
    assert panel_width > 0.6 * region.width, (panel_width, region.width)

    # The "Show" toggle, on: a block of the selected-toggle colour; off: it is gone.
    on = toggle_blocks(px).sum()
    settings.show_curves = False
    view.area.tag_redraw()
    yield from H.frames(4)
    shot_off = view.screenshot(os.path.join(OUT, name + "_show_off.png"))
    off = toggle_blocks(shot_off[region.y:region.y + region.height,
                                 region.x:region.x + region.width]).sum()
    settings.show_curves = True
    view.area.tag_redraw()
    yield from H.frames(3)
    toggle_area = 3 * unit() * unit()     # a button at least 3 units wide, 1 unit high
    assert on - off > 0.5 * toggle_area, "the Show toggle is not drawn (%d -> %d px)" % (on, off)

    # Every text fits. The content is the panel less its inner margins.
    content = panel_width - 2 * 0.4 * unit()
    cut = []
    for cls in PANELS:
        if getattr(cls, "poll", None) is None or cls.poll(context):
            cut += panel_text.too_wide(panel_text.layout_of(cls, context), content, cls.bl_label)
    assert not cut, "texts cut at the default sidebar width (%.0f px): %s" % (content, cut)
    print("panel %s: sidebar %d px, panels %.0f px; texts checked" % (name, region.width,
                                                                       panel_width), flush=True)
    return px


def test():
    os.makedirs(OUT, exist_ok=True)
    record_draws()
    view = H.View()
    obj = H.subdivided_suzanne()
    view.front()
    yield from view.key('ESC', (5, 5))       # the splash screen
    view.space.show_region_ui = True
    yield from H.frames(4)
    # A stored curve, so the curve list, Edit Active and the Results have something to show.
    V, F = H.mesh_arrays(obj)
    from livewire_remesh import core, draw_tool, live_drawing
    lw = core.LiveWire(V, F)
    part = H.reachable(lw, range(len(V)), 0)
    crv = live_drawing.LiveCurve([0, part[len(part) // 3], part[2 * len(part) // 3]], closed=True)
    draw_tool.store_curves(obj, V, [crv], [lw.trace(crv.controls, closed=True).points])

    px = yield from check_panel(view, "panel_object_mode")
    with view.override():
        bpy.ops.object.mode_set(mode='EDIT')
    yield from H.frames(4)
    yield from check_panel(view, "panel_edit_mode")
    H._save_png(os.path.join(OUT, "panel.png"), px)


H.run("test_panel_layout", test)
