"""Scenes as text: scene files (TOML) and the ``bumpdemo shot`` command that remakes one.

Both go through :data:`bumpdemo.scene.FIELDS`: a scene file holds ``FIELD = value``
lines, and :func:`shot_command` writes ``--set FIELD=VALUE`` for every field that
differs from the default. No field is named here.
"""

from __future__ import annotations

import shlex
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

from .errors import BumpdemoError
from .files.inputs import display_name, is_stdin, read_input
from .maps.assets import asset_names
from .maps.environment import check_environment_path
from .maps.images import open_image
from .scene import FIELDS, Scene, SceneError, field

if TYPE_CHECKING:
    from collections.abc import Callable

#: A scene file larger than this is not a scene file.
MAX_SCENE_FILE = 1 << 20


#: What a scene file may start with and is skipped: the UTF-8 byte-order mark.
BOM = "\ufeff"


def _value(name: str, value: Any, folder: Path) -> Any:
    """One scene-file entry, checked by its field (strings as ``--set`` spells them);
    an image path is checked as ``--set`` checks it (an image file, read up to its
    header), whether or not the technique drawn will read it."""
    f = field(name)
    if f.kind == "image" and isinstance(value, str) and value != "default" \
            and value not in asset_names():
        if not Path(value).is_absolute():
            value = str(folder / value)  # relative paths are relative to the scene file
        if f.folder:
            check_environment_path(value)
        else:
            open_image(value).close()
    if isinstance(value, str):
        return f.parse(value)
    return f.check(value)


def read_scene_file(path: str | Path) -> dict[str, Any]:
    """The fields a TOML scene file sets, checked (one-line :class:`SceneError` if not).

    Keys are the scene's field names, at the top level or in a ``[scene]`` table.
    ``-`` reads the file from stdin (relative image paths are then relative to the
    current folder). Read like every input (:func:`bumpdemo.files.inputs.read_input`):
    a regular file or stdin only, never blocking on a FIFO, at most
    :data:`MAX_SCENE_FILE` bytes. A leading UTF-8 byte-order mark is skipped.
    """
    name = display_name(path)
    try:
        data = read_input(path, MAX_SCENE_FILE)
    except SceneError:
        raise
    except BumpdemoError as exc:
        raise SceneError(f"cannot read the scene file: {exc}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SceneError(f"{name}: not a TOML scene file (not UTF-8 text: byte {exc.start})"
                         ) from None
    try:
        table = tomllib.loads(text.removeprefix(BOM))
    except tomllib.TOMLDecodeError as exc:
        reason = " ".join(str(exc).split())
        raise SceneError(f"{name}: not a TOML scene file ({reason})") from None
    except RecursionError:  # tomllib recurses once per nested array or table
        raise SceneError(f"{name}: not a scene file (values nested too deeply for the TOML "
                         "reader)") from None
    if set(table) == {"scene"} and isinstance(table["scene"], dict):
        table = table["scene"]
    folder = Path.cwd() if is_stdin(path) else Path(path).parent
    values = {}
    for key, value in table.items():
        try:
            values[key] = _value(key, value, folder)
        except BumpdemoError as exc:
            raise SceneError(f"{name}: {exc}") from None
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


def shortest_decimals(values: tuple[float, ...],
                      same: Callable[[tuple[float, ...]], bool]) -> tuple[float, ...]:
    """``values`` with each number, in turn, cut to the fewest significant digits for
    which ``same`` still holds of the whole tuple (17 digits: the number itself). With
    ``same`` comparing what the renderer receives, the text of the result remakes the
    frame byte for byte: float32 uniforms need about 8 digits where repr writes 17."""
    chosen = [float(v) for v in values]
    for i, value in enumerate(chosen):
        for digits in range(1, 18):
            candidate = float(f"{value:.{digits}g}")
            if candidate == value or same((*chosen[:i], candidate, *chosen[i + 1:])):
                chosen[i] = candidate
                break
    return tuple(chosen)


__all__ = ["MAX_SCENE_FILE", "assignments", "read_scene_file", "shortest_decimals",
           "shot_command"]
