"""A model of Blender's row layout for the sidebar panels' texts: a UILayout stand-in that
records what the panels' draw() gives it, each text measured with blf in the UI's font size, and
the check that each row's items fit the width the row has. Used by tests/addon/test_panel_labels.py
(at the default sidebar width) and tests/ui/test_panel_layout.py (at the width measured on screen).

Widths in pixels at UI scale 1, from Blender's source and measured on a screenshot of the sidebar
(docs/panel.png): the sidebar opens UI_SIDEBAR_PANEL_WIDTH = 220 wide, its category tabs take
UI_PANEL_CATEGORY_MARGIN_WIDTH = 20, and a panel's items start 14 px in from its edges; a button's
text is inset by UI_TEXT_MARGIN_X = 0.4 units each side; an icon or a check box is one unit
(UI_UNIT_X = 20)."""

import blf
import bpy

SIDEBAR_WIDTH = 220
TABS_WIDTH = 20
PANEL_INSET = 14
UNIT = 20
BUTTON_MARGIN = 8        # UI_TEXT_MARGIN_X * UNIT, each side of a button's text
LABEL_MARGIN = 4         # a label's text is inset less than a button's
SPACE = 4                # between the items of a row that is not aligned
BOX_INSET = 6            # a box's items start this far in from its border
LIST_EXTRA = 12          # a list's border and scroll bar


def scale():
    return bpy.context.preferences.view.ui_scale


def text_width(text):
    """Width of ``text`` in the UI's widget font size (the theme's, at the UI scale)."""
    points = bpy.context.preferences.ui_styles[0].widget.points * scale()
    try:
        blf.size(0, points)
    except TypeError:            # 3.x takes a dpi too
        blf.size(0, points, 72)
    return blf.dimensions(0, text)[0]


class _Operator:
    """What layout.operator returns: accepts the properties the panel sets."""

    def __setattr__(self, name, value):
        object.__setattr__(self, name, value)


class Recorder:
    """A UILayout stand-in: ``items`` holds (kind, text, need in pixels) for the leaves and
    (kind, Recorder) for the containers, in order."""

    def __init__(self, kind="column", align=False):
        object.__setattr__(self, "kind", kind)
        object.__setattr__(self, "align", align)
        object.__setattr__(self, "items", [])
        object.__setattr__(self, "ui_units_x", 0)

    def __setattr__(self, name, value):       # enabled, active, alert, scale_y, ...
        object.__setattr__(self, name, value)

    def _child(self, kind, align=False):
        child = Recorder(kind, align)
        self.items.append((kind, child))
        return child

    def row(self, align=False, **_):
        return self._child("row", align)

    def column(self, align=False, **_):
        return self._child("column", align)

    def box(self):
        return self._child("box")

    def split(self, **_):
        return self._child("row")

    def separator(self, **_):
        pass

    def label(self, text="", icon='NONE', **_):
        if text in bpy.data.objects:
            return      # a name of the user's, cut where long as everywhere in Blender
        need = text_width(text) + 2 * LABEL_MARGIN + (UNIT if icon != 'NONE' else 0)
        self.items.append(("label", text, need))

    def operator(self, idname, text=None, icon='NONE', **_):
        if text is None:
            module, name = idname.split(".")
            text = getattr(getattr(bpy.ops, module), name).get_rna_type().name
        icon_w = UNIT if icon != 'NONE' else 0
        need = icon_w + (text_width(text) + 2 * BUTTON_MARGIN if text else (0 if icon_w else UNIT))
        self.items.append(("operator", text, need))
        return _Operator()

    def menu(self, menu, text=None, **_):
        self.items.append(("menu", text or "", text_width(text or "") + 2 * BUTTON_MARGIN + UNIT))

    def prop(self, data, name, text=None, icon='NONE', expand=False, toggle=False,
             emboss=True, **_):
        rna = data.bl_rna.properties[name]
        label = rna.name if text is None else text
        icon_w = UNIT if icon != 'NONE' else 0
        if rna.type == 'BOOLEAN':
            box = 0 if icon_w or toggle else UNIT      # a check box, unless a toggle button
            need = box + icon_w + (text_width(label) + 2 * LABEL_MARGIN if label else 0)
            self.items.append(("prop", label, max(need, UNIT)))
        elif rna.type == 'ENUM':
            names = [item.name for item in rna.enum_items]
            if expand:          # one button per item, side by side
                row = self._child("row", align=True)
                for n in names:
                    row.items.append(("prop", n, text_width(n) + 2 * BUTTON_MARGIN))
            else:               # a drop-down showing the value
                value = rna.enum_items[getattr(data, name)].name
                shown = (label + ": " if label else "") + value
                self.items.append(("prop", shown, text_width(shown) + 2 * BUTTON_MARGIN + UNIT))
        elif rna.type in {'INT', 'FLOAT'} and getattr(rna, "array_length", 0) in (0, 1):
            value = _value_text(data, name, rna)
            need = text_width(label) + text_width(value) + 2 * BUTTON_MARGIN + SPACE
            self.items.append(("prop", "%s %s" % (label, value), need))
        elif rna.type == 'FLOAT':       # a colour swatch
            self.items.append(("prop", label, max(self.ui_units_x, 1) * UNIT))
        else:                           # a name field
            self.items.append(("prop", getattr(data, name) if not emboss else label,
                               text_width(str(getattr(data, name))) + 2 * LABEL_MARGIN))

    def template_list(self, list_type, list_id, data, prop, active_data, active_prop, **_):
        cls = getattr(bpy.types, list_type)
        lst = self._child("list")
        for index, item in enumerate(getattr(data, prop)):
            row = lst._child("row")
            cls.draw_item(None, bpy.context, row, data, item, 0, active_data, active_prop, index)


def _value_text(data, name, rna):
    """The value as Blender shows it: degrees for angles, metres for distances."""
    import math
    value = getattr(data, name)
    if rna.subtype == 'ANGLE':
        return "%g°" % round(math.degrees(value), 1)
    if rna.subtype == 'DISTANCE':
        return "%g m" % round(value, 4)
    if rna.type == 'FLOAT':
        return "%.3f" % value
    return str(value)


def need(node):
    """Pixels a recorded item ((text, need) or a container) needs."""
    if not isinstance(node, Recorder):
        return node[1]
    widths = [need(n) for _, n in _children(node)]
    if not widths:
        return 0
    if node.kind == "row":
        return sum(widths) + (0 if node.align else SPACE * (len(widths) - 1))
    extra = 2 * BOX_INSET if node.kind == "box" else LIST_EXTRA if node.kind == "list" else 0
    return max(widths) + extra


def _children(node):
    for item in node.items:
        if isinstance(item[1], Recorder):
            yield item[0], item[1]
        else:
            yield item[0], (item[1], item[2])


def too_wide(node, width, where):
    """[(where, texts, need, width)] of the items that do not fit ``width``."""
    out = []
    if node.kind == "row":
        total = need(node)
        if total > width:
            texts = [n[0] if not isinstance(n, Recorder) else "(%s)" % n.kind
                     for _, n in _children(node)]
            out.append((where, texts, round(total), round(width)))
        return out
    inner = width - (2 * BOX_INSET if node.kind == "box" else
                     LIST_EXTRA if node.kind == "list" else 0)
    for kind, n in _children(node):
        if isinstance(n, Recorder):
            out += too_wide(n, inner, where)
        elif n[1] > inner:
            out.append((where, [n[0]], round(n[1]), round(inner)))
    return out


def panel_width():
    return (SIDEBAR_WIDTH - TABS_WIDTH - 2 * PANEL_INSET) * scale()



def layout_of(cls, context):
    """What panel class ``cls`` draws, recorded."""
    rec = Recorder()
    # A stand-in for the panel instance: its layout, and the panel's own drawing (ui._Sidebar.draw).
    cls.draw(type("P", (), {"layout": rec, "draw_panel": getattr(cls, "draw_panel", None)})(), context)
    return rec
