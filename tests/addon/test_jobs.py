"""The worker-thread job behind the UI's invoke() (UI itself cannot run under -b)."""

import threading

from livewire_remesh.jobs import BackgroundJob


class Cancelled(Exception):
    pass


def fake_native(steps, gate=None):
    """Stands in for a native call honouring the progress contract (test double only)."""
    def run(progress):
        for k in range(steps):
            if gate is not None:
                gate.wait()
            if progress((k + 1) / steps) is False:
                raise Cancelled("cancelled at step %d" % k)
        return "done"
    return run


def test_result_and_progress():
    job = BackgroundJob(fake_native(4)).start()
    assert job.wait(10)
    fraction, done = job.poll()
    assert done and fraction == 1.0
    assert job.result == "done" and job.error is None


def test_cancel_stops_native_side():
    gate = threading.Event()
    job = BackgroundJob(fake_native(1000, gate)).start()
    job.cancel()
    gate.set()
    assert job.wait(10)
    assert job.cancelled
    assert isinstance(job.error, Cancelled) and job.result is None


def test_error_is_handed_over():
    def run(progress):
        raise ValueError("bad mesh")
    job = BackgroundJob(run).start()
    assert job.wait(10)
    assert isinstance(job.error, ValueError) and str(job.error) == "bad mesh"
