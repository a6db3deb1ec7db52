"""Scenes as text: scene files (TOML) and the ``bumpdemo shot`` command that remakes one.

Both go through the one table of scene settings, :data:`bumpdemo.scene.FIELDS`: a
scene file holds ``FIELD = value`` lines (TOML values, or the same text ``--set``
takes), and :func:`shot_command` writes a scene back as ``--set FIELD=VALUE`` for
every field that differs from the default, so the viewer can print the command that
reproduces what it shows.
"""

from __future__ import annotations

import shlex
import sys
from pathlib import Path
from typing import Any

from .maps.assets import asset_names
from .scene import FIELDS, Scene, SceneError, field

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

#: A scene file larger than this is not a scene file.
MAX_SCENE_FILE = 1 << 20


def _value(name: str, value: Any, folder: Path) -> Any:
    """One scene-file entry, checked by its field (strings as ``--set`` spells them)."""
    f = field(name)
    if f.kind == "image" and isinstance(value, str) and value != "default" \
            and value not in asset_names() and not Path(value).is_absolute():
        value = str(folder / value)  # relative paths are relative to the scene file
    if isinstance(value, str):
        return f.parse(value)
    return f.check(value)


def read_scene_file(path: str | Path) -> dict[str, Any]:
    """The fields a TOML scene file sets, checked (one-line :class:`SceneError` if not).

    Keys are the scene's field names, at the top level or in a ``[scene]`` table.
    """
    path = Path(path)
    try:
        with path.open("rb") as stream:
            data = stream.read(MAX_SCENE_FILE + 1)
    except OSError as exc:
        raise SceneError(f"{path}: cannot read the scene file ({exc.strerror or exc})"
                         ) from None
    if len(data) > MAX_SCENE_FILE:
        raise SceneError(f"{path}: larger than {MAX_SCENE_FILE} bytes; not a scene file")
    try:
        table = tomllib.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        reason = " ".join(str(exc).split())
        raise SceneError(f"{path}: not a TOML scene file ({reason})") from None
    if set(table) == {"scene"} and isinstance(table["scene"], dict):
        table = table["scene"]
    values = {}
    for name, value in table.items():
        try:
            values[name] = _value(name, value, path.parent)
        except SceneError as exc:
            raise SceneError(f"{path}: {exc}") from None
    return values


def assignments(scene: Scene) -> tuple[list[str], list[str]]:
    """``FIELD=VALUE`` for every field that differs from the default, and the names of
    those that text cannot hold (arrays)."""
    written, skipped = [], []
    for f in FIELDS:
        value = getattr(scene, f.name)
        if f.is_default(value):
            continue
        text = f.format(value)
        if text is None:
            skipped.append(f.name)
        else:
            written.append(f"{f.name}={text}")
    return written, skipped


def shot_command(scene: Scene, technique: str, size: tuple[int, int],
                 out: str = "shot.png") -> str:
    """The ``bumpdemo shot`` command line that renders ``scene`` exactly (shell-quoted).

    Fields held as arrays cannot be written; they are named in a trailing comment.
    """
    written, skipped = assignments(scene)
    words = ["bumpdemo", "shot", "--technique", technique, "--size", f"{size[0]}x{size[1]}"]
    for item in written:
        words += ["--set", item]
    words += ["--out", out]
    line = " ".join(shlex.quote(w) for w in words)
    if skipped:
        line += f"  # not expressible as text: {', '.join(skipped)}"
    return line


__all__ = ["MAX_SCENE_FILE", "assignments", "read_scene_file", "shot_command"]
