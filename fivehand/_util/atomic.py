"""Atomic file output: a file appears whole or not at all, and only where a file may go.

Every file fivehand writes (URDFs, reports, figures, results) goes through a
temporary file in the same folder and ``os.replace``, so a failure or an
interrupt never leaves a half-written output behind; a full disk (ENOSPC), a
read-only or unwritable folder, or a quota raise :class:`OutputError` naming
the path and the reason, with nothing written.

Only a regular file is ever replaced: a target that is a directory, a device
(``/dev/null``), a FIFO or a socket is refused (write to stdout and redirect
instead), and so is a symbolic link unless ``force=True`` (``--force`` on the
command line), which replaces the link itself by the new file and leaves
what it pointed to untouched.
"""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

from .errors import FivehandError, brief

#: What a non-regular file is called in messages.
_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISSOCK, "a socket"),
)


def file_kind(mode: int) -> str:
    """What a file that is not regular is called in messages.

    Args:
        mode: Its ``st_mode`` (from ``os.stat``).

    Returns:
        E.g. ``"a directory"`` or ``"a FIFO"``; ``"not a regular file"`` for any other kind.
    """
    return next((k for test, k in _KINDS if test(mode)), "not a regular file")


class OutputError(FivehandError):
    """An output path cannot be written."""


def check_target(path: str | os.PathLike, force: bool = False) -> Path:
    """``path`` as a Path, if a regular file may be written there (see the module doc).

    Raises:
        OutputError: an empty path, a NUL in it, a target that is not a regular file
            (a symbolic link without ``force``), or a parent folder that does not exist.
    """
    if not str(path):
        raise OutputError("cannot write '': the output path is empty")
    if "\0" in str(path):
        raise OutputError(f"cannot write {brief(str(path), 120)}: the path contains a NUL byte")
    path = Path(path)
    name = brief(str(path), 120)
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise OutputError(f"cannot write {name}: {exc.strerror or exc}") from None
    if st is not None and not stat.S_ISREG(st.st_mode):
        if stat.S_ISLNK(st.st_mode):
            if not force:
                raise OutputError(
                    f"{name} is a symbolic link: not replaced (pass --force to replace the link itself by the file)"
                )
        else:
            kind = file_kind(st.st_mode)
            hint = "give a file name inside it" if kind == "a directory" else "write to stdout and redirect instead"
            raise OutputError(f"{name} is {kind}, not a regular file: not replaced ({hint})")
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"cannot write {name}: directory {brief(str(parent), 120)} does not exist")
    return path


def write_bytes_atomic(path: str | os.PathLike, data: bytes, force: bool = False) -> None:
    """Write ``data`` to ``path`` atomically, with the usual mode (0666 less umask).

    ``force``: also replace a symbolic link (the link, not its target).

    Raises:
        OutputError: the target may not be replaced (:func:`check_target`), or the
            write failed (full disk, read-only folder, permissions); nothing was written.
    """
    path = check_target(path, force)
    parent = path.parent if str(path.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=parent)
    except OSError as exc:
        raise OutputError(f"cannot write {brief(str(path), 120)}: {exc.strerror or exc}") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600 files
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError):
            raise OutputError(
                f"cannot write {brief(str(path), 120)}: {exc.strerror or exc} (nothing written)"
            ) from None
        raise


def write_text_atomic(path: str | os.PathLike, text: str, force: bool = False) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically; see :func:`write_bytes_atomic`."""
    write_bytes_atomic(path, text.encode("utf-8"), force)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
