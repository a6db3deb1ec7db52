"""The notes ``shot`` and ``turntable`` print about fields the user set that the chosen
techniques leave out (:func:`bumpdemo.techniques.unused.unused_settings` decides), and
their ``--quiet``. Reads the parsed arguments; renders nothing."""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from ..models import model_notes
from ..scene import Scene, field
from ..surfaces import height_source, normal_source
from ..techniques import technique_info
from ..techniques.unused import unused_settings
from .common import PROG, SCENE_ARGUMENTS, tell


def add_quiet_argument(parser: argparse.ArgumentParser) -> None:
    """``-q/--quiet``: no ``bumpdemo: note:`` lines (warnings and errors still come)."""
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="print no notes (such as a field set that the chosen "
                             "techniques do not read, or draw otherwise)")


def fields_set(args: argparse.Namespace) -> tuple[str, ...]:
    """The scene fields the user set: by the ``--scene`` file, the scene options
    (``--light``, ``--heightfield``, ``--texture``) or ``--set``."""
    source = getattr(args, "scene", None)
    names = list(source.values) if source is not None else []
    names += [name for name in SCENE_ARGUMENTS if getattr(args, name, None) is not None]
    names += [name for name, _ in getattr(args, "assignments", None) or []]
    return tuple(dict.fromkeys(names))


def note(args: argparse.Namespace, line: str) -> None:
    """``bumpdemo: note: line`` on stderr, unless ``--quiet``."""
    if not getattr(args, "quiet", False):
        tell(f"{PROG}: note: {line}")


def note_left_out(args: argparse.Namespace, scene: Scene, techniques: Sequence[str]) -> None:
    """A note per field the user set that ``techniques`` leave out or draw otherwise."""
    if getattr(args, "quiet", False):
        return
    for line in unused_settings(scene, fields_set(args), techniques):
        note(args, line)


def note_model(args: argparse.Namespace, scene: Scene, techniques: Sequence[str]) -> None:
    """The notes of reading the scene's model (normals computed, triangles skipped, …)
    and where its tangents come from, for ``techniques`` that read them."""
    mesh = scene.mesh
    if mesh is None or getattr(args, "quiet", False):
        return
    for line in model_notes(mesh):
        note(args, line)
    bumped = [name for name in techniques if "tangents" in technique_info(name).surface]
    if mesh.uvs is None or not bumped:
        return
    if normal_source(scene) is None and height_source(scene) is scene.heightfield \
            and field("heightfield").is_default(scene.heightfield):
        note(args, f"{mesh.name}: has no normal or height map; {', '.join(bumped)} "
                   f"{'bumps' if len(bumped) == 1 else 'bump'} it with the default height "
                   f"field {scene.heightfield} (--heightfield or --normalmap names another)")
    if scene.tangents == "mikktspace":
        note(args, f"{mesh.name}: tangents regenerated with MikkTSpace")
    elif mesh.tangents is None:
        note(args, f"{mesh.name}: has no tangents; made with MikkTSpace")
