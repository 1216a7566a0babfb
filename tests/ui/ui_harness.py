"""Drives Blender in a real window (``--enable-event-simulate``, under Xvfb): a test is a
generator stepped from a timer; ``yield`` lets Blender handle events and redraw. The test passes
only when the generator ran to its end: then this prints the pass line tests/ui/run.sh looks for
and exits 0; any exception exits 1 (so does a test that never ends: run.sh has a timeout)."""

import argparse
import math
import os
import sys
import time
import traceback

import bpy
import bmesh
import numpy as np
from bpy_extras import view3d_utils
from mathutils import Euler, Vector

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "addon"))

import livewire_remesh  # noqa: E402

PASS_LINE = "ui-test passed:"


def select_in_order(obj, indices):
    """In Edit Mode: select these vertices only, in this order (the selection history)."""
    bm = bmesh.from_edit_mesh(obj.data)
    bm.verts.ensure_lookup_table()
    for v in bm.verts:
        v.select = False
    bm.select_history.clear()
    for i in indices:
        bm.verts[i].select = True
        bm.select_history.add(bm.verts[i])
    bmesh.update_edit_mesh(obj.data)


def args():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default=os.path.join(REPO, "build", "ui"))
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    return parser.parse_args(argv)


def run(name, test):
    """Register the add-on and step ``test()`` (a generator) from a timer."""
    livewire_remesh.register()

    def steps_of_test():
        # The window takes the first press it gets as its activation (seen under Xvfb): one click
        # on the status bar, where it does nothing, before the test's own.
        window = bpy.context.window_manager.windows[0]
        for value in ('NOTHING', 'PRESS', 'RELEASE'):
            window.event_simulate(type='MOUSEMOVE' if value == 'NOTHING' else 'LEFTMOUSE',
                                  value=value, x=window.width // 2, y=3)
        yield from frames(3)
        yield from test()

    steps = iter(steps_of_test())

    def step():
        try:
            wait = next(steps)
        except StopIteration:
            print(PASS_LINE, name, flush=True)
            os._exit(0)
        except BaseException:
            traceback.print_exc()
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(1)
        return 0.05 if wait is None else float(wait)

    bpy.app.timers.register(step, first_interval=0.5)


def frames(n=4):
    """Yield n timer steps (events get handled, the view redraws)."""
    for _ in range(n):
        yield 0.05


def until(condition, timeout=60.0, what="condition"):
    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise AssertionError("timed out waiting for " + what)
        yield 0.05


class View:
    """The 3D viewport of the first window, and events at region coordinates."""

    def __init__(self):
        self.window = bpy.context.window_manager.windows[0]
        self.area = max((a for a in self.window.screen.areas if a.type == 'VIEW_3D'),
                        key=lambda a: a.width * a.height)
        self.region = next(r for r in self.area.regions if r.type == 'WINDOW')
        self.space = self.area.spaces.active
        self.rv3d = self.space.region_3d

    def override(self, region=None):
        return bpy.context.temp_override(window=self.window, area=self.area,
                                         region=region or self.region,
                                         screen=self.window.screen)

    def front(self, distance=3.2):
        """Front view (looking along +Y), perspective, at the origin."""
        self.rv3d.view_perspective = 'PERSP'
        self.rv3d.view_rotation = Euler((math.pi / 2, 0.0, 0.0)).to_quaternion()
        self.rv3d.view_location = (0.0, 0.0, 0.0)
        self.rv3d.view_distance = distance
        self.area.tag_redraw()

    def project(self, points, matrix):
        """Region coordinates of object-space points (None behind the view)."""
        out = []
        for p in points:
            q = view3d_utils.location_3d_to_region_2d(self.region, self.rv3d,
                                                      matrix @ Vector(p))
            out.append(None if q is None else (q.x, q.y))
        return out

    def _event(self, type, value, x, y, **mods):
        self.window.event_simulate(type=type, value=value, x=int(self.region.x + x),
                                   y=int(self.region.y + y), **mods)

    def move(self, xy):
        self._event('MOUSEMOVE', 'NOTHING', *xy)

    # A move, the press and the release in one step: otherwise the press may never reach the
    # region's keymaps (seen under Xvfb, where modal operators still get every event).
    def click(self, xy, button='LEFTMOUSE', **mods):
        self.move(xy)
        self._event(button, 'PRESS', *xy, **mods)
        self._event(button, 'RELEASE', *xy, **mods)
        yield from frames(2)

    def key(self, type, xy=(10, 10), **mods):
        yield from self.click(xy, button=type, **mods)

    def drag(self, start, end, **mods):
        self.move(start)
        self._event('LEFTMOUSE', 'PRESS', *start, **mods)
        yield from frames(2)
        self.move(end)
        yield from frames(3)
        self.move(end)
        self._event('LEFTMOUSE', 'RELEASE', *end, **mods)
        yield from frames(2)

    def screenshot(self, path):
        """The window as the user sees it: float RGBA (height, width, 4), bottom row first
        (window coordinates), also saved as a PNG at ``path``."""
        with self.override():
            bpy.ops.screen.screenshot(filepath=path)
        px = _load_png(path)
        if not px[..., :3].any():
            # Blender 4.x reads back a black front buffer under Xvfb's software GL: the X
            # server's own copy of the screen is what the user sees.
            px = _x_screen(self.window.width, self.window.height)
            _save_png(path, px)
        return px

    def region_pixels(self, shot):
        r = self.region
        return shot[r.y:r.y + r.height, r.x:r.x + r.width]


def _load_png(path):
    img = bpy.data.images.load(path, check_existing=False)
    w, h = img.size
    px = np.empty(w * h * 4, dtype=np.float32)
    img.pixels.foreach_get(px)
    bpy.data.images.remove(img)
    return px.reshape(h, w, 4)


def _save_png(path, px):
    h, w = px.shape[:2]
    img = bpy.data.images.new("ui-test screenshot", w, h, alpha=True)
    img.pixels.foreach_set(np.ascontiguousarray(px, dtype=np.float32).ravel())
    img.filepath_raw = path
    img.file_format = 'PNG'
    img.save()
    bpy.data.images.remove(img)


def _x_screen(width, height):
    """The X display's root window (xwd), as float RGBA bottom row first, cropped to the
    window (placed at the screen's top left by --window-geometry 0 0)."""
    import subprocess
    data = subprocess.run(["xwd", "-root", "-silent"], check=True, capture_output=True).stdout
    head = np.frombuffer(data[:100], dtype=">u4")
    header_size, bpp, bytes_per_line, ncolors = head[0], head[11], head[12], head[19]
    sw, sh, byte_order = int(head[4]), int(head[5]), int(head[7])
    masks = head[14:17]
    if bpp != 32:
        raise RuntimeError("xwd: %d bits per pixel, expected 32" % bpp)
    start = int(header_size) + 12 * int(ncolors)
    rows = np.frombuffer(data[start:start + sh * int(bytes_per_line)], dtype=np.uint8)
    words = rows.reshape(sh, int(bytes_per_line))[:, :4 * sw].copy().view(
        "<u4" if byte_order == 0 else ">u4")
    out = np.ones((sh, sw, 4), dtype=np.float32)
    for c, mask in enumerate(masks):
        shift = (int(mask) & -int(mask)).bit_length() - 1
        out[..., c] = ((words & mask) >> shift) / float(int(mask) >> shift)
    return out[:height, :width][::-1]


def bmesh_object(name, fill):
    """A mesh object made by ``fill(bm)``, alone in the scene, active, in Object Mode."""
    for obj in list(bpy.data.objects):
        bpy.data.objects.remove(obj)
    mesh = bpy.data.meshes.new(name)
    bm = bmesh.new()
    fill(bm)
    bm.to_mesh(mesh)
    bm.free()
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    obj.select_set(True)
    return obj


def subdivided_suzanne(name="Suzanne"):
    """Suzanne with one level of subdivision, alone in the scene, active, in Object Mode."""
    def fill(bm):
        bmesh.ops.create_monkey(bm)
        bmesh.ops.subdivide_edges(bm, edges=bm.edges[:], cuts=1, use_grid_fill=True)
    return bmesh_object(name, fill)


def mesh_arrays(obj):
    from livewire_remesh import convert
    V, F, _ = convert.mesh_to_arrays(obj)
    return V, F


def pickable_vertices(view, obj, V, F, min_gap=6.0):
    """Vertices the tool will pick when the cursor sits on their projection: the first ray hit
    there is a triangle of theirs, and no other vertex projects within min_gap pixels."""
    from livewire_remesh import core
    caster = core.RayCaster(V, F)
    M = obj.matrix_world
    inv = M.inverted()
    screen = view.project(V, M)
    xy = np.array([s if s is not None else (np.nan, np.nan) for s in screen])
    ok = []
    for v, p in enumerate(screen):
        if p is None or not (20 < p[0] < view.region.width - 20 and
                             20 < p[1] < view.region.height - 20):
            continue
        q = (round(p[0]), round(p[1]))
        o = view3d_utils.region_2d_to_origin_3d(view.region, view.rv3d, q)
        d = view3d_utils.region_2d_to_vector_3d(view.region, view.rv3d, q)
        hit = caster.cast(inv @ o, inv.to_3x3() @ d)
        if hit is None or v not in F[hit[0]]:
            continue
        gap = np.hypot(*(xy - p).T)
        gap[v] = np.inf
        if np.nanmin(gap) >= min_gap:
            ok.append(v)
    return ok, xy


def reachable(lw, candidates, start):
    """The candidates a live-wire path from ``start`` reaches (its part of the mesh)."""
    lw.seed(start)
    out = []
    for v in candidates:
        try:
            lw.path_to(v)
        except ValueError:
            continue
        out.append(v)
    return out


def choose(targets, candidates, xy, region):
    """For each target (fractions of the region), the candidate vertex projecting nearest."""
    out = []
    for fx, fy in targets:
        t = np.array([fx * region.width, fy * region.height])
        d = [np.hypot(*(xy[v] - t)) if v not in out else np.inf for v in candidates]
        out.append(candidates[int(np.argmin(d))])
    return out


def color_mask(pixels, rgb, tolerance=0.15):
    """Pixels within ``tolerance`` (per channel) of the colour ``rgb``."""
    return np.all(np.abs(pixels[..., :3] - np.asarray(rgb, dtype=np.float32)) <= tolerance,
                  axis=-1)


def polyline_distance(points_2d, pixels_xy):
    """Distance of each pixel centre to the nearest segment of a 2D polyline."""
    P = np.asarray(points_2d, dtype=np.float64)
    X = np.asarray(pixels_xy, dtype=np.float64)
    best = np.full(len(X), np.inf)
    for a, b in zip(P[:-1], P[1:]):
        ab = b - a
        t = np.clip(((X - a) @ ab) / max(ab @ ab, 1e-12), 0.0, 1.0)
        best = np.minimum(best, np.hypot(*(X - (a + t[:, None] * ab)).T))
    return best


def sample_polyline(points_2d, step=2.0):
    P = np.asarray(points_2d, dtype=np.float64)
    out = []
    for a, b in zip(P[:-1], P[1:]):
        n = max(int(np.hypot(*(b - a)) / step), 1)
        out += [a + (b - a) * k / n for k in range(n)]
    out.append(P[-1])
    return np.array(out)


# -- the live-wire tool's state -------------------------------------------------------------

def stored(obj):
    """(control vertices, closed, path points) of each stored curve of obj."""
    return [(c.indices(), c.closed, np.array([p.co[:] for p in c.path]))
            for c in obj.livewire_remesh.curves]


def tool_state():
    """The running live-wire tool, or None."""
    from livewire_remesh import draw_tool
    return draw_tool._active[0] if draw_tool._active else None


def wait_idle():
    """Until the running tool is ready and its seed worker idle."""
    def idle():
        t = tool_state()
        return t is not None and t.drawing is not None and t.drawing.worker.idle
    yield from until(idle, 60, "the live-wire tool to be ready")
    yield from frames(3)


def vertex_on_piece(lw, controls, candidates):
    """(k, v): a pickable vertex v that the traced piece from controls[k] to the next control
    (closed: the last piece returns to the first) passes through, away from both ends."""
    pairs = list(zip(controls, controls[1:] + controls[:1]))
    for k, (a, b) in enumerate(pairs):
        lw.seed(a)
        on = [int(v) for v in lw.path_to(b).vertex if v >= 0]
        picks = [v for v in on[2:-2] if v in set(candidates) and v not in controls]
        if picks:
            return k, picks[len(picks) // 2]
    raise AssertionError("no pickable vertex inside any piece of %s" % controls)


def suzanne_head(view, targets):
    """(obj, V, F, lw, candidates, at, chosen): a subdivided Suzanne seen from the front (splash
    screen closed), its pickable vertices on the head (not the eyes), their screen positions
    ``at``, and the candidates nearest to ``targets`` (fractions of the region)."""
    obj = subdivided_suzanne()
    view.front()
    yield from view.key('ESC', (5, 5))       # the splash screen
    yield from frames(4)
    V, F = mesh_arrays(obj)
    candidates, xy = pickable_vertices(view, obj, V, F)
    from livewire_remesh import core
    lw = core.LiveWire(V, F)
    forehead = choose([(0.5, 0.7)], candidates, xy, view.region)[0]
    candidates = reachable(lw, candidates, forehead)
    chosen = choose(targets, candidates, xy, view.region)
    at = {v: (round(xy[v][0]), round(xy[v][1])) for v in candidates}
    return obj, V, F, lw, candidates, at, chosen


def ctrl_click_into_piece(view, lw, controls, candidates, at):
    """Ctrl+clicks a vertex a piece of the running tool's curve passes through and checks that it
    became a control vertex in that piece; returns (u, the control vertices expected now)."""
    k, u = vertex_on_piece(lw, controls, candidates)
    expected = list(controls)
    expected.insert(k + 1, u)
    view.move(at[u])
    yield from frames(2)
    yield from view.click(at[u], ctrl=True)
    yield from wait_idle()
    got = tool_state().drawing.curve.controls
    assert got == expected, (got, expected)
    return u, expected
