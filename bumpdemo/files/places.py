"""Whether a folder can hold new files: found or creatable, a folder, writable, with room.

One check for every folder a cache writes to (this project's, Mesa's shader cache).
Must not create anything that stays (the write probe is removed at once).
"""

from __future__ import annotations

import errno
import os
from pathlib import Path

from .atomic import folder_write_problem
from .inputs import os_reason


def _nearest_existing(folder: Path) -> tuple[Path | None, list[Path], str | None]:
    """(the deepest existing path of ``folder``'s chain, the missing ones below it, top
    first, a problem found on the way)."""
    missing: list[Path] = []
    for path in (folder, *folder.parents):
        try:
            os.stat(path)  # follows symlinks, as every writer does
        except (FileNotFoundError, NotADirectoryError):
            missing.insert(0, path)
            continue
        except OSError as exc:
            if exc.errno == errno.ENAMETOOLONG:  # said below, more precisely
                missing.insert(0, path)
                continue
            return None, missing, f"{path}: {os_reason(exc)}"
        return path, missing, None
    return None, missing, None


def _name_problem(existing: Path, missing: list[Path]) -> str | None:
    try:
        name_max = os.pathconf(existing, "PC_NAME_MAX")
        path_max = os.pathconf(existing, "PC_PATH_MAX")
    except (OSError, ValueError):
        name_max, path_max = 255, 4096
    for path in missing:
        size = len(os.fsencode(path.name))
        if size > name_max:
            return (f"the folder name {path.name[:20]}… is {size} bytes long, and this "
                    f"file system allows at most {name_max}")
    if missing:
        size = len(os.fsencode(os.path.abspath(missing[-1])))
        if size >= path_max:
            return f"the path is {size} bytes long, and at most {path_max - 1} are allowed"
    return None


def folder_problem(folder: Path, *, min_free: int, max_missing: int | None = None,
                   keep_out: Path | None = None) -> str | None:
    """Why files cannot be stored in ``folder`` (None: they can). ``folder`` may be
    missing where at most ``max_missing`` levels of it are (None: any number), none of
    them ``keep_out`` or above it; its file system must have ``min_free`` bytes free."""
    existing, missing, problem = _nearest_existing(folder)
    if problem:
        return problem
    if existing is None:
        return f"{folder}: no part of the path exists"
    if not os.path.isdir(existing):
        return f"{existing} is not a folder"
    if max_missing is not None and len(missing) > max_missing:
        return f"{missing[0]} does not exist"
    if keep_out is not None:
        kept = Path(os.path.abspath(keep_out))
        for path in missing:
            whole = Path(os.path.abspath(path))
            if whole == kept or whole in kept.parents:
                return f"the home folder {keep_out} does not exist"
    problem = _name_problem(existing, missing)
    if problem:
        return problem
    try:
        fs = os.statvfs(existing)
    except (OSError, ValueError, AttributeError):
        fs = None
    if fs is not None and fs.f_flag & getattr(os, "ST_RDONLY", 0):
        return f"{existing} is on a read-only file system"
    problem = folder_write_problem(existing, as_folder=bool(missing))
    if problem:
        return f"{existing}: {problem}"
    if fs is not None and fs.f_bavail * fs.f_frsize < min_free:
        return f"its file system has only {fs.f_bavail * fs.f_frsize // 1024} KB free"
    if fs is not None and fs.f_files > 0 and fs.f_favail == 0:  # 0 files: unknown (btrfs)
        return f"its file system has no free inodes ({os.strerror(errno.ENOSPC).lower()})"
    return None
