!!TS1.0
// lut: lookup-table lighting (bumpdemo/techniques/lut/setup.py). tex0 = the normal map
// (SIGNED_RGB8), texcoord 1 = the tangent-space unit L, texcoord 2 = the unit H (per
// vertex); unit 2 looks up the lighting table at (N.L, N.H); tex3 = the colour map.
texture_2d();
dot_product_2d_1of2(tex0);
dot_product_2d_2of2(tex0);
texture_2d();
