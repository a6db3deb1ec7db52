"""The files one model is made of: the model itself and what it names (buffers, material
libraries, images), read bounded and only from inside the model's folder.

A name that is absolute, has a URI scheme, or climbs out of the folder (``..`` or a
symbolic link) is refused before anything is opened; every byte read joins the digest.
"""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path
from urllib.parse import unquote

from ..files.inputs import is_stdin, read_input
from .limits import MAX_MESH_FILE_BYTES
from .mesh import MeshError

_SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")


class ModelFiles:
    """The model file at ``path`` and the folder its names are confined to."""

    def __init__(self, path: str | os.PathLike[str], limit: int = MAX_MESH_FILE_BYTES) -> None:
        if is_stdin(path):
            raise MeshError("a mesh is read from a file, not stdin (its buffers and maps "
                            "lie beside it); give the model's path")
        self.path = Path(path)
        self.name = str(self.path)
        self.limit = limit
        self.folder = self.path.resolve().parent
        self._digest = hashlib.sha256()
        self._seen: dict[Path, bytes] = {}
        self._resolved: dict[str, Path] = {}

    def read_model(self) -> bytes:
        """The model file's bytes (refused at once above the size bound)."""
        return self._read(self.path, self.name)

    def _read(self, path: Path, name: str) -> bytes:
        data = read_input(path, limit=self.limit)
        self._digest.update(f"{len(data)}:".encode())
        self._digest.update(data)
        return data

    def resolve(self, reference: str, what: str) -> Path:
        """The file that ``reference`` (a URI or an OBJ file name) names, inside the folder."""
        if isinstance(reference, str) and reference in self._resolved:
            return self._resolved[reference]
        target = self._resolve(reference, what)
        self._resolved[reference] = target
        return target

    def _resolve(self, reference: str, what: str) -> Path:
        if not isinstance(reference, str) or not reference.strip():
            raise MeshError(f"{self.name}: {what} has an empty or non-text file name")
        text = unquote(reference.strip()) if _SCHEME.match(reference) is None else reference
        if _SCHEME.match(text) or text.startswith(("/", "\\")) or re.match(r"^[A-Za-z]:", text):
            raise MeshError(f"{self.name}: {what} names {reference[:80]!r}, an absolute "
                            "path or URI; only files beside the model are read (give a "
                            "relative name)")
        if "\0" in text:
            raise MeshError(f"{self.name}: {what} names a file with a NUL byte")
        try:
            target = (self.folder / text.replace("\\", "/")).resolve()
        except (OSError, RuntimeError) as exc:  # a name too long, a symlink loop
            raise MeshError(f"{self.name}: {what} names {reference[:80]!r}, which cannot "
                            f"be opened ({exc.__class__.__name__}); fix the name") from None
        if not target.is_relative_to(self.folder):
            raise MeshError(f"{self.name}: {what} names {reference[:80]!r}, outside the "
                            "model's folder; only files beside the model are read (copy "
                            "it there)")
        return target

    def is_file(self, reference: str, what: str) -> bool:
        """Whether ``reference`` names a regular file inside the folder."""
        target = self.resolve(reference, what)
        try:
            return target.is_file()
        except OSError:
            return False

    def read(self, reference: str, what: str) -> bytes:
        """The bytes of the file ``reference`` names (confined, bounded)."""
        target = self.resolve(reference, what)
        if target not in self._seen:  # each file read (and digested) once
            self._seen[target] = self._read(target, f"{self.name}: {what} {reference[:80]!r}")
        return self._seen[target]

    def add_to_digest(self, text: str) -> None:
        self._digest.update(text.encode())

    def digest(self) -> str:
        return self._digest.copy().hexdigest()


#: The first bytes of files a model is often confused with, and what they are.
SIGNATURES = ((b"glTF", "a binary glTF (.glb)"), (b"\x89PNG", "a PNG image"),
              (b"\xff\xd8\xff", "a JPEG image"), (b"PK\x03\x04", "a ZIP archive"),
              (b"\x1f\x8b", "a gzip file"))


def sniff(data: bytes) -> str | None:
    """What ``data`` is by its first bytes, if it is one of :data:`SIGNATURES`, or JSON."""
    for magic, what in SIGNATURES:
        if data.startswith(magic):
            return what
    if data.lstrip()[:1] == b"{":
        return "a JSON glTF (.gltf)"
    return None
