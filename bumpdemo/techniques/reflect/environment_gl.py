"""The scene's environment as cube-map textures: the card's 8-bit mipmapped copy
(``reflect``) and the float level-0 copy (``reference``'s mirror mode).

Built through the scene's resource slots, so a scene keeps them while its environment
(or, for the generated sky, its light) is unchanged; the NumPy maps are memoised.
"""

from __future__ import annotations

from collections.abc import Hashable

import moderngl
import numpy as np

from ...gl.scene_cache import SceneResources
from ...gl.textures import GL_TEXTURE_CUBE_MAP_SEAMLESS
from ...maps import cached
from ...maps.environment import SKY_SIZE, cube_faces_of, read_environment, sky_faces, sun_direction
from ...scene import Scene


def environment_key(resources: SceneResources, scene: Scene) -> Hashable:
    """What the environment's texels depend on: the file(s), or the generated sky's sun."""
    if scene.environment is None:
        return ("sky", tuple(sun_direction(scene.light)), scene.light_color)
    return resources.source_key("environment", scene.environment)


def environment_faces(resources: SceneResources, scene: Scene) -> np.ndarray:
    """float32 (6, n, n, 3) faces in [0, 1], GL order, rows in upload order."""
    key = environment_key(resources, scene)
    if scene.environment is None:
        return cached.memoised(("environment", key), lambda: sky_faces(
            SKY_SIZE, sun_direction(scene.light), np.asarray(scene.light_color)))
    return cached.memoised(("environment", key),
                           lambda: cube_faces_of(read_environment(scene.environment)))


def environment_cube(resources: SceneResources, scene: Scene, *, exact: bool = False
                     ) -> moderngl.TextureCube:
    """The environment cube: 8-bit RGB with mipmaps, trilinear (``exact=False``: what
    the card held), or float RGB level 0, bilinear (``exact``: the mirror mode)."""
    ctx = resources.ctx

    def build() -> moderngl.TextureCube:
        faces = environment_faces(resources, scene)
        n = faces.shape[1]
        if exact:
            tex = ctx.texture_cube((n, n), 3, np.ascontiguousarray(faces, np.float32),
                                   dtype="f4")
            tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        else:
            data = np.round(np.clip(faces, 0.0, 1.0) * 255.0).astype(np.uint8)
            tex = ctx.texture_cube((n, n), 3, np.ascontiguousarray(data))
            tex.build_mipmaps()
            tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)
        return tex

    name = "environment_float" if exact else "environment"
    return resources.slot(name, environment_key(resources, scene), build)
