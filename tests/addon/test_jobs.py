"""The worker-thread job behind the UI's invoke() (UI itself cannot run under -b), with the
real core.remesh on a small sphere."""

from livewire_remesh import core, operators, pipeline
from livewire_remesh.jobs import BackgroundJob


def _sphere():
    return pipeline.as_arrays(*core.icosphere(2))


def _remesh_job():
    V, F = _sphere()
    return lambda progress: pipeline.remesh(V, F, progress=progress)


def test_result_and_progress():
    job = BackgroundJob(_remesh_job()).start()
    assert job.wait(60)
    fraction, done = job.poll()
    assert done and job.error is None
    assert fraction is not None and 0.0 < fraction <= 1.0
    V2, F2, labels, report = job.result
    assert len(F2) == len(labels) > 0
    assert pipeline.bad_angles(report) == 0


def test_cancel_stops_native_side_and_is_a_clean_cancel():
    job = BackgroundJob(_remesh_job())
    job.cancel()            # the first progress call answers False
    job.start()
    assert job.wait(60)
    assert job.cancelled and job.result is None
    assert isinstance(job.error, core.Cancelled)
    assert pipeline.failure_report("remesh", job.error) == (
        'INFO', "remesh cancelled: nothing was changed")


def test_error_is_handed_over():
    V, F = _sphere()
    job = BackgroundJob(lambda progress: pipeline.remesh(V, F, params=pipeline.RemeshParams(mode="nope"))).start()
    assert job.wait(10)
    assert isinstance(job.error, ValueError) and "mode" in str(job.error)
    level, message = pipeline.failure_report("remesh", job.error)
    assert level == 'ERROR' and message.startswith("remesh failed:")
