"""Atomic output files: written under a temporary name in the target's folder, flushed to disk,
then renamed over the target, so a killed process leaves the old file or the new one."""
from __future__ import annotations

import contextlib
import os
import tempfile


@contextlib.contextmanager
def atomic_output(path):
    """Yield a temporary path beside ``path`` (same suffix); on success fsync it and rename it
    to ``path``; on an exception remove it."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    base = os.path.basename(path)
    stem, dot, suffix = base.rpartition(".")
    handle, temporary = tempfile.mkstemp(prefix=f".{stem or base}.", suffix=f".tmp{dot}{suffix}"
                                         if stem else ".tmp", dir=folder)
    os.close(handle)
    try:
        yield temporary
        with open(temporary, "rb+") as stream:
            os.fsync(stream.fileno())
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise
