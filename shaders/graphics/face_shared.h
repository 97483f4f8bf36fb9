// Shared by the C++ renderer (engine/render) and the face shaders: vertex attribute
// locations, the push-constant block and the Part codes, so both sides see the same
// bytes (std430 push constants: a mat4 and vec4s, no padding to get wrong).
#ifndef FACSIMILE_FACE_SHARED_H
#define FACSIMILE_FACE_SHARED_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
namespace facsimile::render::shader {
using uint = uint32_t;
using mat4 = glm::mat4;
using vec4 = glm::vec4;
#define FACE_CONST constexpr
#else
#define FACE_CONST const
#endif

// Vertex inputs. Binding 0 changes every frame (deformed positions and their smooth
// normals); binding 1 is fixed per mesh topology (texture coordinates, Part).
FACE_CONST uint kPositionLocation = 0;
FACE_CONST uint kNormalLocation = 1;
FACE_CONST uint kUvLocation = 2;
FACE_CONST uint kPartLocation = 3;

// face::Part as stored in the vertex buffer (face/face_mesh.h, same order).
FACE_CONST uint kPartSkin = 0;
FACE_CONST uint kPartBrow = 1;
FACE_CONST uint kPartUpperLid = 2;
FACE_CONST uint kPartLowerLid = 3;
FACE_CONST uint kPartEyeball = 4;
FACE_CONST uint kPartUpperLip = 5;
FACE_CONST uint kPartLowerLip = 6;
FACE_CONST uint kPartMouthInterior = 7;
FACE_CONST uint kPartNose = 8;

struct FacePush {
  mat4 viewProjection;  // world (face units) to clip space
  vec4 light;           // xyz: unit direction towards the light, world space; w: ambient share
  vec4 colour;          // rgb: the colour of solid passes (wireframe lines and hidden-line fill)
};

#ifdef __cplusplus
static_assert(sizeof(FacePush) == 96, "push block layout must match std430");
}  // namespace facsimile::render::shader
#endif

#endif  // FACSIMILE_FACE_SHARED_H
