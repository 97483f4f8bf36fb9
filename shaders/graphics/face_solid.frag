#version 450
// One colour from the push block: the wireframe's lines, and the hidden-line pass that
// fills the triangles with the background colour so that lines behind the face vanish.
#extension GL_GOOGLE_include_directive : require
#include "face_shared.h"

layout(push_constant) uniform Push { FacePush p; };
layout(location = 0) out vec4 colour;

void main() { colour = vec4(p.colour.rgb, 1.0); }
