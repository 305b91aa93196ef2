"""Output files of the Python package: written only onto regular files or new paths, through a
temporary in the same folder that no error path leaves behind, and JSON that is JSON."""
from __future__ import annotations

import json
import os
import stat
from pathlib import Path

from ._json import finite
from .errors import ThinwallIOError


def check_output_path(path) -> Path:
    """path, unless it exists as something other than a regular file (a symlink, a directory, a
    FIFO, a device), which writing would replace or go through: ThinwallIOError then."""
    path = Path(path)
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return path
    if not stat.S_ISREG(mode):
        kind = ("a symbolic link" if stat.S_ISLNK(mode) else "a directory" if stat.S_ISDIR(mode)
                else "a FIFO" if stat.S_ISFIFO(mode) else "a socket" if stat.S_ISSOCK(mode)
                else "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "a special file")
        raise ThinwallIOError(f"{path}: refusing to write over {kind} (output goes only onto a "
                              "regular file or a new path)")
    return path


def _link_unnamed(fd, name) -> None:
    """Gives the O_TMPFILE file fd a name (os.link would link /proc's symlink, not the file)."""
    import ctypes
    libc = ctypes.CDLL(None, use_errno=True)
    at_fdcwd, at_symlink_follow = -100, 0x400
    if libc.linkat(at_fdcwd, f"/proc/self/fd/{fd}".encode(), at_fdcwd, os.fsencode(name),
                   at_symlink_follow) != 0:
        error = ctypes.get_errno()
        raise OSError(error, f"cannot name the temporary file {name}: {os.strerror(error)}")


def write_atomically(path, write) -> None:
    """The one way the package writes a file: refuses a path that exists as anything but a
    regular file (check_output_path), calls write(binary file: readable, writable, seekable) on
    an unnamed temporary in path's folder, then renames it over path: the target is the old file
    or the whole new one, and nothing is left behind on failure."""
    path = check_output_path(path)
    folder = path.parent if str(path.parent) else Path(".")
    temporary = path.with_name(f"{path.name}.tmp.{os.getpid()}")
    try:
        fd = os.open(folder, os.O_TMPFILE | os.O_RDWR, 0o644)
        unnamed = True
    except (AttributeError, OSError):  # a file system without O_TMPFILE
        fd = os.open(temporary, os.O_CREAT | os.O_EXCL | os.O_RDWR, 0o644)
        unnamed = False
    named = not unnamed
    try:
        with os.fdopen(fd, "w+b") as out:
            write(out)
            out.flush()
            os.fsync(out.fileno())
            if unnamed:
                _link_unnamed(out.fileno(), temporary)
                named = True
        os.replace(temporary, path)
    except BaseException:
        if named:
            try:
                os.unlink(temporary)
            except FileNotFoundError:
                pass
        raise


def save_figure(fig, path, dpi) -> None:
    """A matplotlib figure written atomically to path, in the format its extension names."""
    suffix = Path(path).suffix.lstrip(".").lower() or "png"
    write_atomically(path, lambda out: fig.savefig(out, dpi=dpi, format=suffix))


def json_text(data, indent=1) -> str:
    """data as strict JSON: non-finite numbers (JSON has none) become null."""
    return json.dumps(finite(data), indent=indent, allow_nan=False)


def write_json(path, data, indent=1) -> None:
    """data as strict JSON (see json_text), written atomically to path."""
    text = json_text(data, indent) + "\n"
    write_atomically(path, lambda out: out.write(text.encode("utf-8")))
