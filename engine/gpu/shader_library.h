// The SPIR-V of every shader, compiled by glslc at build time and embedded in the
// binary (cmake/Shaders.cmake), looked up by source file name.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "gpu/handles.h"

namespace facsimile::gpu {

class Context;

// Empty span if no shader of that name was built. Defined in the generated registry.
std::span<const uint32_t> findEmbeddedShader(std::string_view name);

// A shader module for the named shader; throws if the shader is unknown.
ShaderModule loadShader(const Context& context, std::string_view name);

}  // namespace facsimile::gpu
