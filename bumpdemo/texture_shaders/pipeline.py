"""A GeForce3 pixel pipeline, GL-free: the texture-shader state, the register-combiner
setup it feeds, and which texture each unit binds. This one object is what
``bumpdemo combiners`` draws and what the NumPy twin runs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..combiners.config import CombinerConfig
from .state import NUM_UNITS, TextureShaderState, initial_state
from .texture import Texture

#: What a unit binds: a :class:`Texture`, the name of one of the project's maps (the
#: drawer resolves it, e.g. "normal-signed"), or nothing.
Binding = Texture | str | None


@dataclass(frozen=True)
class Pipeline:
    """Both halves of the pixel pipeline and the units' textures.

    ``combiners`` is None when no combiner setup was given (the drawer then uses GL's
    initial register-combiner state); ``textures[i]`` is unit i's binding.
    """

    texture_shaders: TextureShaderState = field(default_factory=initial_state)
    combiners: CombinerConfig | None = None
    textures: tuple[Binding, ...] = (None,) * NUM_UNITS

    def __post_init__(self) -> None:
        if len(self.textures) != NUM_UNITS:
            raise ValueError(f"a pipeline binds {NUM_UNITS} units' textures, "
                             f"not {len(self.textures)}")
        for binding in self.textures:
            if binding is not None and not isinstance(binding, (Texture, str)):
                raise TypeError(f"a unit binds a Texture, a map name or None, not {binding!r}")
