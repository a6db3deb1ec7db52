"""The scene's environment as a float cube-map texture, level 0 and bilinear: what the
``reference``'s mirror mode looks up (reflect's 8-bit copy is a texture-shader Texture,
:func:`.setup.environment_texture`). Kept in the scene's resource slots while the
environment (or, for the generated sky, the light) is unchanged.
"""

from __future__ import annotations

from collections.abc import Hashable

import moderngl
import numpy as np

from ...gl.scene_cache import SceneResources
from ...gl.textures import GL_TEXTURE_CUBE_MAP_SEAMLESS
from ...maps.environment import sun_direction
from ...scene import Scene
from .setup import environment_faces


def environment_key(resources: SceneResources, scene: Scene) -> Hashable:
    """What the environment's texels depend on: the file(s), or the generated sky's sun."""
    if scene.environment is None:
        return ("sky", tuple(sun_direction(scene.light)), scene.light_color)
    return resources.source_key("environment", scene.environment)


def environment_cube(resources: SceneResources, scene: Scene) -> moderngl.TextureCube:
    """The environment cube in float RGB, level 0, bilinear, seamless."""
    ctx = resources.ctx

    def build() -> moderngl.TextureCube:
        faces = np.ascontiguousarray(environment_faces(scene, key), np.float32)
        tex = ctx.texture_cube(faces.shape[1:3][::-1], 3, faces, dtype="f4")
        tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
        ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)
        return tex

    key = environment_key(resources, scene)
    return resources.slot("environment_float", key, build)
