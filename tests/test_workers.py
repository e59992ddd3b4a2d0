"""The session builds shared by the workers of a pytest-xdist run (tests/workers.py)."""
import subprocess
import sys
from pathlib import Path

import pytest

import workers

HOLD = """import sys, time
sys.path.insert(0, {tests!r})
import workers
class F:
    def getbasetemp(self):
        from pathlib import Path
        return Path({base!r})
print(workers.become_builder(F()), flush=True)
time.sleep(float(sys.argv[1]))
"""


class Factory:
    """A worker's tmp_path_factory: its base directory under the run's (``popen-gwN``)."""

    def __init__(self, run: Path, worker: str):
        self._base = run / f"popen-{worker}"
        self._base.mkdir(parents=True, exist_ok=True)

    def getbasetemp(self) -> Path:
        return self._base


def holder(run: Path, seconds: float):
    """Another worker's process, asking to be the builder and then holding on for ``seconds``."""
    code = HOLD.format(tests=str(Path(__file__).parent), base=str(run / "popen-gw1"))
    proc = subprocess.Popen([sys.executable, "-c", code, str(seconds)], stdout=subprocess.PIPE, text=True)
    return proc, proc.stdout.readline().strip()


def test_one_worker_builds_and_the_others_read_its_values(tmp_path, monkeypatch):
    monkeypatch.setattr(workers, "_lock", None)
    proc, answer = holder(tmp_path, 30)
    try:
        assert answer == "True"  # the first to ask builds
        here = Factory(tmp_path, "gw0")
        assert not workers.become_builder(here)  # this one does not
        assert not workers.builder_gone(here)
        build = workers.Remote("tiny_build", here)
        workers.publish(build.path, (tmp_path / "tiny", 0), None)
        assert build.result() == (tmp_path / "tiny", 0)
        failed = workers.Remote("tiny_elsewhere", here)
        workers.publish(failed.path, None, AssertionError("snakemake exited with 1"))
        with pytest.raises(AssertionError, match="exited with 1"):
            failed.result()
    finally:
        proc.kill()
        proc.wait()


def test_a_build_whose_builder_exited_is_an_error_not_a_wait(tmp_path, monkeypatch):
    monkeypatch.setattr(workers, "_lock", None)
    proc, answer = holder(tmp_path, 0)
    proc.wait()
    here = Factory(tmp_path, "gw0")
    assert answer == "True" and workers.builder_gone(here)
    with pytest.raises(RuntimeError, match="exited before it was built"):
        workers.Remote("tiny_absorbers", here).result()
    with pytest.raises(RuntimeError, match="the kernels"):
        workers.wait_compiled(here)
