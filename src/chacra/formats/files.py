"""Files: read chacra documents from disk, write them atomically.

This is the only module of :mod:`chacra.formats` that touches the file system.
Reading problems (no such file, a directory, no permission, too large) become
:class:`chacra.errors.FormatError` with an empty JSON path, so that the command
line prints one line and no traceback.
"""

from __future__ import annotations

import contextlib
import os
import re
import secrets
import stat
import time
from pathlib import Path

from chacra.errors import FormatError
from chacra.formats.reading import (
    parse_any_document,
    parse_character,
    parse_document,
    parse_mechanism,
    parse_motion,
)
from chacra.formats.writing import to_json
from chacra.model import Character, Mechanism, Motion
from chacra.tolerances import MAX_FILE_BYTES

__all__ = ["read_bytes", "load", "load_any", "load_character", "load_mechanism", "load_motion", "save",
           "write_atomic", "STALE_TEMPORARY_SECONDS"]

#: A temporary file of :func:`write_atomic` older than this (seconds) was left by a killed save: the next save
#: in its folder removes it. A save in progress is far younger (it writes at most a few MB, then renames).
STALE_TEMPORARY_SECONDS = 15 * 60
#: The names of :func:`write_atomic`'s temporary files: ``.NAME.XXXXXXXXXXXX.tmp`` (12 hexadecimal digits).
_TEMPORARY = re.compile(r"\..+\.[0-9a-f]{12}\.tmp", re.DOTALL)

#: The size limit as people read it, e.g. ``"20 MB"``.
_LIMIT_TEXT = f"{MAX_FILE_BYTES // (1024 * 1024)} MB"


def read_bytes(path: str | os.PathLike) -> bytes:
    """Read a whole file, refusing one larger than ``MAX_FILE_BYTES``.

    The size is checked before reading, so a huge file is refused at once.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    bytes

    Raises
    ------
    FormatError
        With source ``str(path)`` and an empty JSON path: ``"no such file"``,
        ``"is a directory, not a file"``, ``"permission denied"``,
        ``"is a named pipe, not a regular file"`` (or a device, a socket: such
        files are refused before anything is read, so a pipe never hangs),
        ``"file is larger than 20 MB"`` or ``"cannot read the file (...)"``.
    """
    source = str(path)
    try:
        # not blocking: a named pipe with no writer must be refused, not waited on
        descriptor = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
        with os.fdopen(descriptor, "rb") as stream:
            status = os.fstat(stream.fileno())
            if stat.S_ISDIR(status.st_mode):
                raise IsADirectoryError
            if not stat.S_ISREG(status.st_mode):
                raise FormatError(source, "", f"is {_kind_of(status.st_mode)}, not a regular file")
            if status.st_size > MAX_FILE_BYTES:
                raise FormatError(source, "", f"file is larger than {_LIMIT_TEXT}")
            data = stream.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise FormatError(source, "", "no such file") from None
    except IsADirectoryError:
        raise FormatError(source, "", "is a directory, not a file") from None
    except PermissionError:
        raise FormatError(source, "", "permission denied") from None
    except OSError as error:
        reason = (error.strerror or str(error)).lower()
        raise FormatError(source, "", f"cannot read the file ({reason})") from None
    except ValueError:  # a path with a NUL character
        raise FormatError(source, "", "not a valid file name") from None
    if len(data) > MAX_FILE_BYTES:
        raise FormatError(source, "", f"file is larger than {_LIMIT_TEXT}")
    return data


def _kind_of(mode: int) -> str:
    """What a file that is not a regular file is, for a message."""
    if stat.S_ISFIFO(mode):
        return "a named pipe"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "a special file"


def load(path: str | os.PathLike) -> Character | Mechanism:
    """Read a character or a mechanism file, whichever its ``format`` names.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    Character or Mechanism

    Raises
    ------
    FormatError
        When the file cannot be read or is not a valid document.
    """
    return parse_document(read_bytes(path), str(path))


def load_any(path: str | os.PathLike) -> Character | Mechanism | Motion:
    """Read a character, a mechanism or a motion file, whichever its ``format`` names.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    Character, Mechanism or Motion

    Raises
    ------
    FormatError
        When the file cannot be read or is not a valid document of any of the three formats.
    """
    return parse_any_document(read_bytes(path), str(path))


def load_character(path: str | os.PathLike) -> Character:
    """Read a character file (``*.chacra.json``).

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    Character

    Raises
    ------
    FormatError
        When the file cannot be read or is not a valid character.
    """
    return parse_character(read_bytes(path), str(path))


def load_mechanism(path: str | os.PathLike) -> Mechanism:
    """Read a mechanism file (``*.mechanism.json``).

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    Mechanism

    Raises
    ------
    FormatError
        When the file cannot be read or is not a valid mechanism.
    """
    return parse_mechanism(read_bytes(path), str(path))


def load_motion(path: str | os.PathLike) -> Motion:
    """Read a motion file (``*.motion.json``).

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    Motion

    Raises
    ------
    FormatError
        When the file cannot be read or is not a valid motion.
    """
    return parse_motion(read_bytes(path), str(path))


def save(document: Character | Mechanism | Motion, path: str | os.PathLike) -> None:
    """Write a character, mechanism or motion file atomically (see :func:`write_atomic`)."""
    write_atomic(path, to_json(document))


def write_atomic(path: str | os.PathLike, data: bytes) -> None:
    """Replace the file at ``path`` by ``data`` so that it is never half-written.

    The data goes to a new temporary file in the same directory, is flushed and
    synced to disk, then renamed over ``path`` with :func:`os.replace`. On any
    error the temporary file is removed and ``path`` is left as it was. A new
    file gets the permissions that the umask allows; a replaced file keeps its
    permissions.

    Parameters
    ----------
    path : str or path-like
        The target file; its directory must exist.
    data : bytes
        The complete new content.

    Before writing, temporary files of this pattern (``.NAME.XXXXXXXXXXXX.tmp``)
    older than :data:`STALE_TEMPORARY_SECONDS` in the same directory are removed:
    they are what a killed save leaves behind.

    Raises
    ------
    OSError
        When the directory is missing or not writable, or the disk is full; its
        ``filename`` is always ``path`` (never the temporary file).
    """
    target = Path(path)
    _remove_stale_temporaries(target.parent)
    try:
        temporary, descriptor = _create_temporary(target)
    except OSError as error:
        raise _naming(error, target) from None
    try:
        with os.fdopen(descriptor, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())
        _copy_mode(target, temporary)
        os.replace(temporary, target)
    except BaseException as error:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        if isinstance(error, OSError):
            raise _naming(error, target) from None
        raise
    _sync_directory(target.parent)


def _naming(error: OSError, target: Path) -> OSError:
    """The same error, naming ``target`` (what the person asked for) instead of the temporary file."""
    renamed = type(error)(error.errno, error.strerror or str(error), str(target))
    return renamed if isinstance(renamed, OSError) else error


def _remove_stale_temporaries(directory: Path) -> None:
    """Remove the temporary files that killed saves left in ``directory`` (ours only, old ones only)."""
    deadline = time.time() - STALE_TEMPORARY_SECONDS
    with contextlib.suppress(OSError):
        with os.scandir(directory) as entries:
            for entry in entries:
                if not entry.name.startswith(".") or _TEMPORARY.fullmatch(entry.name) is None:
                    continue
                with contextlib.suppress(OSError):
                    if entry.is_file(follow_symlinks=False) and entry.stat(follow_symlinks=False).st_mtime < deadline:
                        os.unlink(entry.path)


def _create_temporary(target: Path) -> tuple[Path, int]:
    """Create a new, empty, hidden file beside ``target``; return its path and descriptor."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
    while True:
        temporary = target.with_name(f".{target.name}.{secrets.token_hex(6)}.tmp")
        try:
            return temporary, os.open(temporary, flags, 0o666)
        except FileExistsError:
            continue


def _copy_mode(target: Path, temporary: Path) -> None:
    """Give ``temporary`` the permissions of ``target`` when it already exists."""
    try:
        mode = stat.S_IMODE(os.stat(target).st_mode)
    except FileNotFoundError:
        return
    os.chmod(temporary, mode)


def _sync_directory(directory: Path) -> None:
    """Make the rename durable where the system allows syncing a directory."""
    with contextlib.suppress(OSError, AttributeError):
        descriptor = os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        try:
            os.fsync(descriptor)
        finally:
            os.close(descriptor)
