"""The thin OpenGL layer: contexts (:mod:`.context`), the renderer and its offscreen
target (:mod:`.renderer`, :mod:`.target`), program loading (:mod:`.programs`), texture
uploads (:mod:`.textures`) and the per-scene cache of GL objects (:mod:`.scene_cache`).
"""
