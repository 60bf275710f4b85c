"""The projects folder: the designer's saved characters, one ``NAME.chacra.json`` file each.

The server reads and writes files only here. A project name is a plain file
name (letters, digits, space, ``-``, ``_``, ``.``; no path), and every path is
checked to resolve inside the folder, so no request reaches a file elsewhere.
Saves are atomic (:func:`chacra.formats.files.write_atomic`: a new file synced
to disk, then renamed over the old one), so killing the server mid-write
leaves the previous save whole. Each save names the revision it replaces; a
save over a file changed since (by another tab, or another program) is refused
as a conflict instead of silently losing that change.

Creating and saving take the same lock, one per project name, and both look
at the file under it: a create never replaces a file, and of a create and a
save with no base racing for one name exactly one gets the name. The list of
projects keeps what it read of each file until the file's modification time
or size changes, so listing a large folder does not re-read every file.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import threading
from dataclasses import dataclass
from pathlib import Path

from chacra.errors import FormatError
from chacra.formats.files import read_bytes, write_atomic
from chacra.server.responses import Conflict, NotFound

__all__ = ["ProjectStore", "SUFFIX", "revision_of", "valid_name"]

SUFFIX = ".chacra.json"
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9 _.\-]{0,79}")
#: Most projects listed.
MAX_LISTED = 500


def revision_of(data: bytes) -> str:
    """A short fingerprint of a file's content."""
    return hashlib.sha256(data).hexdigest()[:16]


def valid_name(name: object) -> bool:
    return (isinstance(name, str) and _NAME.fullmatch(name) is not None and ".." not in name
            and not name.endswith((".", " ")))


def slug(text: str) -> str:
    """A project name made from a character's name."""
    name = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")[:60]
    return name or "untitled"


@dataclass(frozen=True)
class Saved:
    name: str
    revision: str


class ProjectStore:
    """The files of one projects folder."""

    def __init__(self, folder: str | os.PathLike) -> None:
        self.folder = Path(folder).expanduser().resolve()
        self._locks: dict[str, threading.Lock] = {}
        self._guard = threading.Lock()
        #: What the list read of each file: name -> ((modification time, size), title, parts).
        self._listed: dict[str, tuple[tuple[int, int], str, int | None]] = {}

    # ------------------------------------------------------------ paths

    def path(self, name: object) -> Path:
        """The file of project ``name``, refusing any name that is not a plain name inside the folder."""
        if not valid_name(name):
            raise FormatError("project", "name", "expected a plain name: letters, digits, spaces, '-', '_' or '.', "
                              "at most 80 characters, no path")
        path = self.folder / f"{name}{SUFFIX}"
        resolved = path.resolve()
        if resolved.parent != self.folder or resolved.name != path.name:
            raise FormatError("project", "name", "the project file is not inside the projects folder")
        return path

    def name_of(self, file: Path) -> str | None:
        """The project name of a file in the folder, or None when it is not a project file there."""
        file = Path(file).expanduser().resolve()
        if file.parent != self.folder or not file.name.endswith(SUFFIX):
            return None
        name = file.name[: -len(SUFFIX)]
        return name if valid_name(name) else None

    def _lock(self, name: str) -> threading.Lock:
        """The lock of one project name (the same for names that differ only in case, as some disks do)."""
        with self._guard:
            return self._locks.setdefault(name.casefold(), threading.Lock())

    # ------------------------------------------------------------ reading

    def list(self) -> list[dict]:
        """The projects, most recently saved first: name, title, parts, size and time."""
        if not self.folder.is_dir():
            return []
        found = []
        for path in self.folder.iterdir():
            if not path.name.endswith(SUFFIX) or path.name.startswith("."):
                continue
            name = path.name[: -len(SUFFIX)]
            try:
                if not valid_name(name) or path.resolve().parent != self.folder or not path.is_file():
                    continue
                status = path.stat()
            except OSError:  # removed meanwhile
                continue
            found.append((status.st_mtime, name, path, status))
        found.sort(key=lambda item: (item[0], item[1]), reverse=True)
        projects = []
        for modified, name, path, status in found[:MAX_LISTED]:
            title, parts = self._summary(name, path, (status.st_mtime_ns, status.st_size))
            projects.append({"name": name, "file": path.name, "modified": modified, "size": status.st_size,
                             "title": title, "parts": parts})
        with self._guard:  # forget the files that are gone
            for gone in set(self._listed) - {name for _, name, _, _ in found}:
                del self._listed[gone]
        return projects

    def _summary(self, name: str, path: Path, stamp: tuple[int, int]) -> tuple[str, int | None]:
        """The title and part count of a project file, read again only when the file changed."""
        with self._guard:
            cached = self._listed.get(name)
        if cached is not None and cached[0] == stamp:
            return cached[1], cached[2]
        title, parts = name, None
        try:
            document = json.loads(read_bytes(path))
            title = str(document.get("name", name))[:80]
            loose = (document.get("designer") or {}).get("unconnected") or {}
            parts = len(document.get("components", [])) + len(loose.get("components", []))
        except (FormatError, ValueError, AttributeError, TypeError, RecursionError):
            title = f"{name} (unreadable)"
        with self._guard:
            self._listed[name] = (stamp, title, parts)
        return title, parts

    def read(self, name: str) -> tuple[bytes, str]:
        """The content and revision of project ``name``."""
        path = self.path(name)
        if not path.is_file():
            raise NotFound(f"no project named '{name}'")
        data = read_bytes(path)
        return data, revision_of(data)

    def revision(self, name: str) -> str | None:
        path = self.path(name)
        try:
            return revision_of(read_bytes(path)) if path.is_file() else None
        except FormatError:
            return None

    # ------------------------------------------------------------ writing

    def write(self, name: str, data: bytes, base: str | None, force: bool = False) -> Saved:
        """Save ``data`` as project ``name`` over revision ``base`` (None: a new project).

        Raises
        ------
        Conflict
            When the file's revision is not ``base`` (changed elsewhere, or created meanwhile), unless ``force``.
        FormatError
            When something other than a file (a folder) has the project's name.
        """
        path = self.path(name)
        with self._lock(name):
            self._refuse_non_file(name, path)
            current = self.revision(name)
            if not force and current != base:
                if current is None:
                    raise Conflict(f"the project '{name}' was deleted elsewhere since this page opened it", None)
                if base is None:
                    raise Conflict(f"a project named '{name}' already exists", current)
                raise Conflict(f"the project '{name}' was changed elsewhere (another tab or program) "
                               "since this page opened it", current)
            self.folder.mkdir(parents=True, exist_ok=True)
            write_atomic(path, data)
        return Saved(name, revision_of(data))

    def _refuse_non_file(self, name: str, path: Path) -> None:
        if path.exists() and not path.is_file():
            raise FormatError("project", "name", f"'{path.name}' in the projects folder is a folder or another "
                                                 f"kind of file, not a project: rename or remove it, or save as "
                                                 f"another name than '{name}'")

    def create(self, wanted: str, data: bytes) -> Saved:
        """Save ``data`` as a new project named ``wanted``, or ``wanted-2``, ``wanted-3``... when taken.

        Each name is tried under its own lock (the one :meth:`write` takes), so a create never replaces a file.
        """
        stem = wanted if valid_name(wanted) else slug(wanted)
        for number in range(1, 10000):
            name = stem if number == 1 else f"{stem[:74]}-{number}"
            path = self.path(name)
            with self._lock(name):
                if os.path.lexists(path):
                    continue
                self.folder.mkdir(parents=True, exist_ok=True)
                write_atomic(path, data)
                return Saved(name, revision_of(data))
        raise FormatError("project", "name", f"too many projects named '{stem}'")

    def delete(self, name: str) -> None:
        path = self.path(name)
        with self._lock(name):
            if not path.is_file():
                raise NotFound(f"no project named '{name}'")
            path.unlink()
