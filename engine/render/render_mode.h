// The three ways the renderer draws a face, after the paper's Fig. 2 and 3: the
// wireframe of the mesh, flat-shaded polygons, and the textured face.
#pragma once

#include <string>
#include <string_view>

namespace facsimile::render {

enum class RenderMode { Wire, Flat, Textured };

// "wire", "flat", "textured".
std::string_view renderModeName(RenderMode mode);
// The mode of that name; throws InputError listing the names otherwise.
RenderMode parseRenderMode(std::string_view name);

}  // namespace facsimile::render
