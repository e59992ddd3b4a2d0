"""The session's builds shared by the test processes of one pytest-xdist run (``-n 2``).

Each worker collects every test and computes the same builds from them
(wfhelp.start_session_builds); the first worker to take the builder's lock builds them all,
in the background as a run without workers does, and publishes each build's value (or its
error) as a file; every other worker waits for those files (:class:`Remote`).  So the tiny
build, the absorber study, the rebuild elsewhere and the modules' early builds are each
built once per run, and the kernels are compiled once: the other workers start their tests
after the builder compiled them (:func:`wait_compiled`).  Without workers nothing here
applies (:data:`WORKER` is None)."""
import fcntl
import os
import pickle
import time
from pathlib import Path

#: the pytest-xdist worker this process is ("gw0", "gw1", ...), None in a run without workers
WORKER = os.environ.get("PYTEST_XDIST_WORKER")
_lock = None  # the builder's lock file, held open by the worker that builds


def shared_dir(tmp_path_factory) -> Path:
    """Where one run's workers meet: under the run's base temporary directory, whose
    subdirectories are the workers' own (``popen-gw0``, ...)."""
    d = tmp_path_factory.getbasetemp().parent / "session-builds"
    d.mkdir(exist_ok=True)
    return d


def _try_lock(path: Path):
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        os.close(fd)
        return None
    return fd


def become_builder(tmp_path_factory) -> bool:
    """True in the one worker of the run that builds its session builds (the first to ask;
    it holds the lock until it exits)."""
    global _lock
    if _lock is None:
        _lock = _try_lock(shared_dir(tmp_path_factory) / "builder.lock")
    return _lock is not None


def builder_gone(tmp_path_factory) -> bool:
    """True once the builder has exited (its lock is free)."""
    fd = _try_lock(shared_dir(tmp_path_factory) / "builder.lock")
    if fd is None:
        return False
    os.close(fd)
    return True


def publish(path: Path, value, error) -> None:
    """A build's value or error, written for the other workers (whole, or not at all)."""
    try:
        data = pickle.dumps((value, error))
    except Exception as exc:  # an error that does not pickle: its text
        data = pickle.dumps((None, RuntimeError(f"{type(error).__name__}: {error} ({exc})")))
    part = path.with_suffix(".part")
    part.write_bytes(data)
    part.replace(path)


def _wait_for(path: Path, tmp_path_factory, what: str) -> None:
    while not path.exists():
        if builder_gone(tmp_path_factory) and not path.exists():
            raise RuntimeError(f"the worker that builds {what} exited before it was built")
        time.sleep(0.2)


def published(name: str, tmp_path_factory) -> Path:
    """The file in which the builder publishes the session build ``name``."""
    return shared_dir(tmp_path_factory) / f"{name}.pickle"


class Remote:
    """A session build another worker runs: :meth:`result` waits for its published value."""

    def __init__(self, name: str, tmp_path_factory):
        self.name, self._factory = name, tmp_path_factory
        self.path = published(name, tmp_path_factory)

    def result(self):
        _wait_for(self.path, self._factory, self.name)
        value, error = pickle.loads(self.path.read_bytes())
        if error is not None:
            raise error
        return value

    def stop(self) -> None:
        pass


def mark_compiled(tmp_path_factory) -> None:
    """The builder has compiled every kernel into the checkout's cache (wfhelp.compile_here)."""
    (shared_dir(tmp_path_factory) / "compiled").touch()


def wait_compiled(tmp_path_factory) -> None:
    """Wait until the builder compiled the kernels, so that no worker compiles them too."""
    _wait_for(shared_dir(tmp_path_factory) / "compiled", tmp_path_factory, "the kernels")
