"""A native call in a worker thread, with progress and cancel (no bpy: the UI timer polls it)."""

import queue
import threading


class BackgroundJob:
    """Runs ``run(progress)`` in a daemon thread. ``progress(fraction)`` (called by the native
    side, from the worker) queues the fraction and returns False once ``cancel()`` was called,
    which makes the native call stop (it raises). The main thread calls ``poll()``."""

    def __init__(self, run, name="livewire_remesh job"):
        self._run = run
        self._queue = queue.Queue()
        self._cancel = threading.Event()
        self.result = None
        self.error = None
        self._thread = threading.Thread(target=self._work, name=name, daemon=True)

    def _progress(self, fraction):
        self._queue.put(float(fraction))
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
        while True:
            try:
                fraction = self._queue.get_nowait()
            except queue.Empty:
                break
        return fraction, not self._thread.is_alive()

    def wait(self, timeout=None):
        self._thread.join(timeout)
        return not self._thread.is_alive()
