"""A native call in a worker thread, with progress and cancel (no bpy: the UI timer polls it)."""

import queue
import threading


class Stages:
    """Progress of a job made of several steps, each given its share of 0..1 and a name:
    ``stages.step(name, end)`` starts a step that ends at fraction ``end`` and returns the
    progress callback for a native call inside it (its 0..1 mapped onto the step). Without a
    progress (``execute()``), every call is a no-op. A cancel (``progress`` answering False) at
    a step boundary raises ``cancelled()``, the core's Cancelled."""

    def __init__(self, progress, cancelled):
        self._progress, self._cancelled = progress, cancelled
        self._start = 0.0

    def step(self, name, end):
        start, self._start = self._start, end
        if self._progress is None:
            return None
        if self._progress(start, name) is False:
            raise self._cancelled()

        def progress(fraction):
            return self._progress(start + (end - start) * float(fraction), name)
        return progress


class BackgroundJob:
    """Runs ``run(progress)`` in a daemon thread. ``progress(fraction, text=None)`` (called by
    the native side or by Stages, from the worker) queues the fraction and the step's name and
    returns False once ``cancel()`` was called, which makes the native call stop (it raises).
    The main thread calls ``poll()``; ``text`` is the name of the step last reported."""

    def __init__(self, run, name="livewire_remesh job"):
        self._run = run
        self._queue = queue.Queue()
        self._cancel = threading.Event()
        self.result = None
        self.error = None
        self.text = None
        self._thread = threading.Thread(target=self._work, name=name, daemon=True)

    def _progress(self, fraction, text=None):
        self._queue.put((float(fraction), text))
        return not self._cancel.is_set()

    def _work(self):
        try:
            self.result = self._run(self._progress)
        except BaseException as exc:  # handed to the main thread
            self.error = exc

    def start(self):
        self._thread.start()
        return self

    def cancel(self):
        """Ask the native side to stop; whatever it returns afterwards is ignored."""
        self._cancel.set()

    @property
    def cancelled(self):
        return self._cancel.is_set()

    def poll(self):
        """(latest progress fraction or None, finished?)."""
        fraction = None
        done = not self._thread.is_alive()   # before draining: no report is left behind
        while True:
            try:
                fraction, text = self._queue.get_nowait()
            except queue.Empty:
                break
            if text is not None:
                self.text = text
        return fraction, done

    def wait(self, timeout=None):
        self._thread.join(timeout)
        return not self._thread.is_alive()
