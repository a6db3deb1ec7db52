"""The textures' data, in NumPy: images and shipped assets, height fields, Dot3 normal
maps and their mip chains, normalisation cube maps and the emboss bump maps.

Nothing here imports moderngl or glfw; :mod:`bumpdemo.gl.textures` uploads the arrays.
"""
