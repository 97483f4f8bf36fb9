// What every face vertex shader shares: the push block and the clip-space position.
// Each mode has its own vertex shader that reads and hands on only what its fragment
// shader uses, so no pipeline has an unconsumed attribute or output.
#extension GL_GOOGLE_include_directive : require
#include "face_shared.h"

layout(location = kPositionLocation) in vec3 position;
layout(push_constant) uniform Push { FacePush p; };

vec4 clipPosition() { return p.viewProjection * vec4(position, 1.0); }
