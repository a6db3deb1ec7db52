"""``reflect``: bumpy shiny reflection, the GeForce3's DOT_PRODUCT_REFLECT_CUBE_MAP."""
