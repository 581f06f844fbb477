"""Files that appear whole or not at all: every file the tool writes goes through here.

The data goes to an anonymous file in the target's folder (Linux ``O_TMPFILE``: it has no name, so
a run killed even by SIGKILL leaves nothing behind), is fsynced, then given a temporary name and
renamed over the target in one step. Where ``O_TMPFILE`` is not available, a hidden named temporary
file is used and removed on any error or interrupt. The previous target is untouched until the
rename, so readers see the old file or the whole new one.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import secrets
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from .errors import Location, SpecError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_AT_FDCWD, _AT_SYMLINK_FOLLOW = -100, 0x400


def _give_name(handle: IO, name: Path) -> None:
    """Link the anonymous file to ``name`` (os.link does not follow /proc/self/fd; linkat does)."""
    libc = ctypes.CDLL(None, use_errno=True)
    source = f"/proc/self/fd/{handle.fileno()}".encode()
    if libc.linkat(_AT_FDCWD, source, _AT_FDCWD, os.fsencode(name), _AT_SYMLINK_FOLLOW) == 0:
        return
    # Cannot link here: copy the written bytes into a named file instead.
    with open(name, "xb") as copy:
        os.lseek(handle.fileno(), 0, os.SEEK_SET)
        shutil.copyfileobj(os.fdopen(os.dup(handle.fileno()), "rb"), copy)
        copy.flush()
        os.fsync(copy.fileno())


def _cannot(path: str | Path, exc: OSError) -> SpecError:
    return SpecError(Location(str(path)), f"cannot write: {exc.strerror or exc}")


@contextlib.contextmanager
def atomic_open(path: str | Path, mode: str = "w") -> Iterator[IO]:
    """Open ``path`` for writing (``"w"`` text, UTF-8, or ``"wb"``); the file appears when the block ends."""
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    if target.is_dir():
        raise SpecError(Location(str(path)), "cannot write: is a directory")
    named = None
    try:
        try:
            fd = os.open(folder, os.O_TMPFILE | os.O_RDWR, 0o666 & ~_umask())
        except (AttributeError, OSError):  # no O_TMPFILE here (other OS, some file systems)
            named = folder / f".{target.name}.{secrets.token_hex(4)}.tmp"
            fd = os.open(named, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666 & ~_umask())
    except OSError as exc:
        raise _cannot(path, exc) from None
    kwargs = {"encoding": "utf-8", "newline": ""} if "b" not in mode else {}
    mode = mode.replace("w", "w+") if named is None else mode  # readable, for the copy fallback
    try:
        with os.fdopen(fd, mode, **kwargs) as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
            if named is None:
                named = folder / f".{target.name}.{secrets.token_hex(4)}.tmp"
                _give_name(handle, named)
        os.replace(named, target)
        named = None
    except OSError as exc:
        raise _cannot(path, exc) from None
    finally:
        if named is not None:
            with contextlib.suppress(OSError):
                os.unlink(named)


def write_atomic(path: str | Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (see the module docstring)."""
    with atomic_open(path) as handle:
        handle.write(text)
