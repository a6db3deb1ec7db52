"""Mesa's shader cache, checked before a GL context starts: used where its place works.

Mesa maps an index file there (a full disk then gives SIGBUS) and prints to stderr when
the place is no folder; where it cannot work, Mesa is pointed at a private folder in the
temporary folder, else its cache is turned off. Must not move a usable cache.
"""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

from ..files.places import folder_problem

try:
    import pwd
except ImportError:  # Windows: Mesa looks elsewhere there
    pwd = None  # type: ignore[assignment]

#: Free bytes Mesa's place needs: its index file (1.25 MiB, mapped, sparse) and room
#: for this project's compiled shaders (about 5 MB for every technique).
MIN_FREE = 16 * 2**20
_LEAF = "mesa_shader_cache"
_YES, _NO = {"1", "true", "y", "yes"}, {"0", "false", "n", "no"}


def _env_boolean(name: str) -> bool | None:
    value = os.environ.get(name, "").strip().lower()
    return True if value in _YES else False if value in _NO else None


def _mesa_disabled() -> bool:
    """Whether Mesa would use no disk cache anyway (as Mesa 22's disk_cache_enabled)."""
    if hasattr(os, "geteuid") and os.geteuid() != os.getuid():
        return True
    name = ("MESA_SHADER_CACHE_DISABLE" if "MESA_SHADER_CACHE_DISABLE" in os.environ
            else "MESA_GLSL_CACHE_DISABLE")
    return bool(_env_boolean(name))


def _user_home() -> str | None:
    """The password database's home folder: Mesa's fallback, whatever $HOME says."""
    if pwd is None:
        return None
    try:
        return pwd.getpwuid(os.getuid()).pw_dir
    except KeyError:
        return None


def shader_cache_place() -> str | None:
    """The folder Mesa's shader cache would use, by Mesa's own lookup: the first of
    ``$MESA_SHADER_CACHE_DIR`` (or the older ``$MESA_GLSL_CACHE_DIR``),
    ``$XDG_CACHE_HOME`` and the user's home's ``.cache``, each with ``mesa_shader_cache``
    added ("" where the variable is empty: Mesa fails there). None: Mesa has none."""
    for name in ("MESA_SHADER_CACHE_DIR", "MESA_GLSL_CACHE_DIR", "XDG_CACHE_HOME"):
        if name in os.environ:
            base = os.environ[name]
            return os.path.join(base, _LEAF) if base else ""
    home = _user_home()
    return os.path.join(home, ".cache", _LEAF) if home else None


def shader_cache_problem() -> str | None:
    """Why Mesa's shader cache cannot work where it would be (None: it can, or it is off).
    Mesa creates only the last two folders of its place."""
    if _mesa_disabled():
        return None
    place = shader_cache_place()
    if place is None:
        return None
    if not place:
        return "its folder is set to an empty name"
    return folder_problem(Path(place), min_free=MIN_FREE, max_missing=2)


def private_temp_folder() -> Path | None:
    """``bumpdemo-mesa-UID`` in the temporary folder, made here: a folder of this user's,
    mode 0700, not a link (someone else's could feed Mesa compiled code); None if the
    temporary folder cannot hold Mesa's cache or the name is taken otherwise."""
    if not hasattr(os, "getuid"):
        return None
    folder = Path(tempfile.gettempdir()) / f"bumpdemo-mesa-{os.getuid()}"
    if folder_problem(folder / _LEAF, min_free=MIN_FREE, max_missing=2):
        return None
    try:
        os.mkdir(folder, 0o700)
    except FileExistsError:
        pass
    except OSError:
        return None
    try:
        st = os.lstat(folder)
    except OSError:
        return None
    if (not stat.S_ISDIR(st.st_mode) or st.st_uid != os.getuid()
            or stat.S_IMODE(st.st_mode) & 0o077):
        return None
    return folder


def use_usable_shader_cache() -> str | None:
    """Where Mesa's shader cache cannot work (a full disk, no folder, read-only), point
    it at :func:`private_temp_folder` (``MESA_SHADER_CACHE_DIR``), else turn it off
    (``MESA_SHADER_CACHE_DISABLE``), before Mesa reads its settings; why, or None."""
    problem = shader_cache_problem()
    if problem:
        elsewhere = private_temp_folder()
        if elsewhere is None:
            os.environ["MESA_SHADER_CACHE_DISABLE"] = "true"
        else:
            os.environ["MESA_SHADER_CACHE_DIR"] = str(elsewhere)
    return problem
