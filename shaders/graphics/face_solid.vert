#version 450
// Solid passes (wireframe lines, hidden-line fill): the position only.
#include "face_vertex.glsl"

void main() { gl_Position = clipPosition(); }
