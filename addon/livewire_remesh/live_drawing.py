"""The curves the live-wire tool is drawing, and the thread that seeds their LiveWire.

No bpy here: the tool (draw_tool.py) feeds vertex indices in and draws what this holds. Paths
come from the native LiveWire only: a piece between two consecutive control vertices is
``path_to`` from a seed at its start; the stored path is those pieces joined.
"""

import queue
import threading

import numpy as np


class SeedWorker:
    """One daemon thread that runs ``LiveWire.seed()`` (the binding releases the GIL) and the
    ``path_to()`` of pieces whose start was not the seed when they were asked for. Jobs run in
    order; the main thread collects what they produced with ``results()``."""

    def __init__(self, lw):
        self._lw = lw
        self._jobs = queue.Queue()
        self._results = queue.Queue()
        self._pending = 0
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._work, name="livewire_remesh seed",
                                        daemon=True)
        self._thread.start()

    def seed(self, v):
        """Make v the seed (for the live path from v)."""
        self._put(("seed", v, None))

    def piece(self, a, b):
        """The path from a to b (seeds a first when it is not the seed)."""
        self._put(("piece", a, b))

    def _put(self, job):
        with self._lock:
            self._pending += 1
        self._jobs.put(job)

    def _work(self):
        while True:
            job = self._jobs.get()
            if job is None:
                return
            kind, a, b = job
            try:
                # A seed with more work queued behind it is stale: the last job is always the
                # seed the live path needs, and a piece seeds its own start.
                if kind == "seed" and not self._jobs.empty():
                    continue
                if self._lw.seed_vertex != a:
                    self._lw.seed(a)
                curve = self._lw.path_to(b) if kind == "piece" else None
                self._results.put((kind, a, b, curve, None))
            except Exception as exc:  # handed to the main thread (ValueError: not connected)
                self._results.put((kind, a, b, None, exc))
            finally:
                with self._lock:
                    self._pending -= 1

    @property
    def idle(self):
        with self._lock:
            return self._pending == 0

    def results(self):
        """What finished since the last call: (kind, a, b, curve or None, error or None)."""
        out = []
        while True:
            try:
                out.append(self._results.get_nowait())
            except queue.Empty:
                return out

    def stop(self):
        """No more jobs; a seed under way finishes in the background and is dropped."""
        self._jobs.put(None)

    def wait_idle(self, timeout):
        """For scripts and tests: block until every job ran (True) or the timeout passed."""
        import time
        end = time.monotonic() + timeout
        while not self.idle:
            if time.monotonic() > end:
                return False
            time.sleep(0.002)
        return True


class LiveCurve:
    """One curve being drawn: control vertices in click order and whether it is closed."""

    def __init__(self, controls=(), closed=False):
        self.controls = [int(v) for v in controls]
        self.closed = bool(closed)

    def pairs(self):
        """(start, end) of every piece, in order (a closed curve ends with last -> first)."""
        c = self.controls
        out = list(zip(c[:-1], c[1:]))
        if self.closed and len(c) >= 3:
            out.append((c[-1], c[0]))
        return out

    def can_close(self):
        return not self.closed and len(set(self.controls)) >= 3

    def complete(self):
        """Whether it may be stored: two different vertices, three for a closed one."""
        distinct = len(set(self.controls))
        return distinct >= (3 if self.closed else 2)


class Drawing:
    """The tool's state: the curve being drawn, curves finished with Shift+click, and the pieces
    traced so far (by their end vertices, so an edit only traces what changed)."""

    def __init__(self, lw, V):
        self.lw = lw
        self.V = np.asarray(V, dtype=np.float64)
        self.worker = SeedWorker(lw)
        self.curve = LiveCurve()
        self.finished = []        # LiveCurve, in the order they were finished
        self.pieces = {}          # (a, b) -> native Curve
        self._asked = set()       # pieces handed to the worker
        self._seed_asked = None
        self.errors = []          # messages for the tool to report

    # -- tracing ------------------------------------------------------------------------------

    def _path_from(self, a, b):
        """lw.path_to(b) when a is the seed right now, else None (the seed may be swapped by the
        worker at any moment: the curve's first vertex says which seed answered)."""
        if self.lw.seed_vertex != a:
            return None
        try:
            # Never waits: while the seed runs, paths near it are final first, the rest None.
            curve = self.lw.path_to(b, wait=False)
        except ValueError:
            if self.lw.seed_vertex != a:
                return None
            raise
        return curve if curve is not None and len(curve) and int(curve.vertex[0]) == a else None

    def _request(self):
        """Ask for every missing piece of every curve, and the seed at the last control."""
        queued = False
        for crv in [self.curve] + self.finished:
            for pair in crv.pairs():
                if pair in self.pieces or pair in self._asked:
                    continue
                curve = self._path_from(*pair) if self.worker.idle else None
                if curve is not None:
                    self.pieces[pair] = curve
                else:
                    self._asked.add(pair)
                    self.worker.piece(*pair)
                    queued = True
        last = self.last_control()
        # A queued piece moves the seed to its own start: the live path needs it back.
        if last is not None and (queued or last != self._seed_asked):
            self._seed_asked = last
            self.worker.seed(last)

    def poll(self):
        """Collect the worker's results; True when something new can be drawn (always while the
        worker runs)."""
        changed = False
        for kind, a, b, curve, error in self.worker.results():
            if kind == "seed":
                changed = True
                if error is not None:
                    self.errors.append(str(error))
                continue
            self._asked.discard((a, b))
            if error is None:
                self.pieces[(a, b)] = curve
            else:
                self.errors.append(str(error))
                self._drop_unreachable(a, b)
            changed = True
        # While a seed runs its paths become final from the seed outwards: draw them as they do.
        return changed or not self.worker.idle

    def _drop_unreachable(self, a, b):
        """b cannot be reached from a (another part of the mesh): undo the click that asked."""
        c = self.curve.controls
        for i in range(len(c) - 1):
            if (c[i], c[i + 1]) == (a, b):
                del c[i + 1]
                self.curve.closed = self.curve.closed and len(c) >= 3
                self._request()
                return
        if self.curve.closed and c and (c[-1], c[0]) == (a, b):
            self.curve.closed = False

    def wait(self, timeout=30.0):
        """Scripts and tests: let the worker finish, then collect."""
        ok = self.worker.wait_idle(timeout)
        self.poll()
        self._request()
        ok = self.worker.wait_idle(timeout) and ok
        self.poll()
        return ok

    def stop(self):
        self.worker.stop()

    # -- editing ------------------------------------------------------------------------------

    def last_control(self):
        return self.curve.controls[-1] if self.curve.controls else None

    def add(self, v):
        """Left click on vertex v: a new control vertex at the end (on the first one: closes).
        Returns what happened: 'added', 'closed' or None (refused)."""
        c = self.curve
        if c.closed or (c.controls and v == c.controls[-1]):
            return None
        if c.controls and v == c.controls[0]:
            if not c.can_close():
                return None
            c.closed = True
            self._request()
            return 'closed'
        if c.controls and self.worker.idle:
            # The seed is ready: the piece is known now, and a vertex it cannot reach is refused
            # (ValueError) before it becomes a control vertex.
            piece = self._path_from(c.controls[-1], v)
            if piece is not None:
                self.pieces[(c.controls[-1], int(v))] = piece
        c.controls.append(int(v))
        self._request()
        return 'added'

    def backspace(self):
        """Opens a closed curve, else removes the last control vertex."""
        c = self.curve
        if c.closed:
            c.closed = False
        elif c.controls:
            c.controls.pop()
        else:
            return False
        self._request()
        return True

    def toggle_closed(self):
        c = self.curve
        if c.closed:
            c.closed = False
        elif c.can_close():
            c.closed = True
        else:
            return False
        self._request()
        return True

    def move(self, i, v):
        """Control vertex i moves to vertex v (refused next to an equal neighbour)."""
        c = self.curve.controls
        if not 0 <= i < len(c) or c[i] == v:
            return False
        n = len(c)
        neighbours = {c[i - 1] if i > 0 else None, c[i + 1] if i + 1 < n else None}
        if self.curve.closed:
            neighbours |= {c[(i - 1) % n], c[(i + 1) % n]}
        if v in neighbours:
            return False
        c[i] = int(v)
        self._request()
        return True

    def insert(self, v):
        """Vertex v becomes a control vertex inside the piece that passes closest to it.
        Returns its index in the controls, or None."""
        pairs = self.curve.pairs()
        if v in self.curve.controls or not pairs:
            return None
        p = self.V[v]
        best, best_d = None, np.inf
        for k, pair in enumerate(pairs):
            piece = self.pieces.get(pair)
            pts = piece.points if piece is not None else self.V[list(pair)]
            d = float(np.min(np.einsum("ij,ij->i", pts - p, pts - p)))
            if d < best_d:
                best, best_d = k, d
        self.curve.controls.insert(best + 1, int(v))
        self._request()
        return best + 1

    def new_curve(self, v=None):
        """Shift+click: the current curve is finished (when complete) and a new one starts at v."""
        if self.curve.complete():
            self.finished.append(self.curve)
        self.curve = LiveCurve()
        if v is not None:
            self.add(v)

    def open(self, controls, closed):
        """Reopen a stored curve for editing."""
        self.curve = LiveCurve(controls, closed)
        self._request()

    # -- results ------------------------------------------------------------------------------

    def curve_points(self, crv):
        """The joined polyline of a curve (closed: without repeating its first point), or None
        while a piece is missing."""
        pairs = crv.pairs()
        if not pairs or any(p not in self.pieces for p in pairs):
            return None
        parts = [self.pieces[pairs[0]].points]
        for pair in pairs[1:]:
            parts.append(self.pieces[pair].points[1:])
        pts = np.concatenate(parts)
        return pts[:-1] if crv.closed else pts

    def live_piece(self, hover):
        """The live path from the last control vertex to the hovered vertex: a native Curve, or
        None while the seed is still being computed (or hover is not reachable)."""
        last = self.last_control()
        if last is None or hover is None or hover == last:
            return None
        try:
            return self._path_from(last, hover)
        except ValueError:
            return None

    def all_curves(self):
        """Finished curves, then the current one if it is complete."""
        return self.finished + ([self.curve] if self.curve.complete() else [])


def dashes(a, b, count):
    """Endpoints of ``count`` dashes along the straight segment a-b, as (2 * count, 3): the stand-in
    drawn for a piece whose seed is not ready."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    count = max(int(count), 1)
    t = np.linspace(0.0, 1.0, 2 * count)
    return a + t[:, None] * (b - a)


def nearest_within(points_2d, cursor, radius):
    """Index of the 2D point nearest to ``cursor`` if it lies within ``radius``, else None.
    None entries (points behind the view) are skipped."""
    best, best_d = None, radius * radius
    for i, p in enumerate(points_2d):
        if p is None:
            continue
        d = (p[0] - cursor[0]) ** 2 + (p[1] - cursor[1]) ** 2
        if d <= best_d:
            best, best_d = i, d
    return best
