"""`lut`: lookup-table lighting, the GeForce3's DOT_PRODUCT + DOT_PRODUCT_TEXTURE_2D
(:mod:`.setup` builds the pipeline, :mod:`.technique` draws it, :mod:`.steps` are its
error budget's steps)."""
