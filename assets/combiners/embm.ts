!!TS1.0
// embm for the default scene (bumpdemo.techniques.embm.setup): the matrix follows the view
// GL_TEXTURE_SHADER_NV is enabled by the program (nvparse never sets it)
texture_2d();
offset_2d(tex0, -0.6077270966106094, -0.19746250362322532, 0.1965534254266237, -0.6049292416109238);
