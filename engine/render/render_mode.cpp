#include "render/render_mode.h"

#include "core/error.h"

namespace facsimile::render {

std::string_view renderModeName(RenderMode mode) {
  switch (mode) {
    case RenderMode::Wire:
      return "wire";
    case RenderMode::Flat:
      return "flat";
    case RenderMode::Textured:
      return "textured";
  }
  return "unknown";
}

RenderMode parseRenderMode(std::string_view name) {
  for (RenderMode mode : {RenderMode::Wire, RenderMode::Flat, RenderMode::Textured})
    if (renderModeName(mode) == name) return mode;
  throw InputError("render mode '" + std::string(name) + "': expected wire, flat or textured");
}

}  // namespace facsimile::render
