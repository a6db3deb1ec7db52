"""The lighting formulas in NumPy, the independent twins of what the shaders compute:
:mod:`.per_pixel` (the bump-mapping formula with the self-shadowing ramp),
:mod:`.per_vertex` (fixed-function vertex lighting, tangent space, the emboss shift)
and :mod:`.blending` (the multipass framebuffer arithmetic).

Nothing here imports moderngl or glfw.
"""
